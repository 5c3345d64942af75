#include "render/progress.h"

#include <unistd.h>

namespace dualhex::render {

Progress::Progress(long total, std::FILE* out)
    : total_(total), out_(out), tty_(::isatty(fileno(out)) == 1), start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double Progress::frames_per_second() const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return s > 0.0 ? done_ / s : 0.0;
}

void Progress::update(long done) {
  done_ = done;
  if (total_ <= 1) return;
  const auto now = std::chrono::steady_clock::now();
  const int decile = static_cast<int>(10 * done / total_);
  bool print = false;
  if (tty_) {
    print = done == total_ || now - last_print_ > std::chrono::milliseconds(200);
  } else if (decile > last_decile_) {
    last_decile_ = decile;
    print = true;
  }
  if (!print) return;
  last_print_ = now;
  const double fps = frames_per_second();
  const double eta = fps > 0.0 ? (total_ - done) / fps : 0.0;
  std::fprintf(out_, "%sframe %ld/%ld (%3d%%), %.1f frames/s, ETA %.0f s%s", tty_ ? "\r" : "", done, total_,
               static_cast<int>(100 * done / total_), fps, eta, tty_ ? "   " : "\n");
  std::fflush(out_);
}

void Progress::finish() {
  if (tty_ && total_ > 1) std::fprintf(out_, "\n");
}

}  // namespace dualhex::render
