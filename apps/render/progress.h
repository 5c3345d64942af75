// Progress of a long render on stderr: frames done/total, frames per second of wall time,
// time left. On a terminal one line is rewritten in place (\r); otherwise (logs, CI) a
// line is printed at every 10 %. The wall clock is used only for this report, never for
// choosing frames (those are paced by simulated time).
#pragma once

#include <chrono>
#include <cstdio>

namespace dualhex::render {

class Progress {
 public:
  Progress(long total, std::FILE* out);
  void update(long done);
  void finish();  // ends the \r line
  double frames_per_second() const;

 private:
  long total_;
  std::FILE* out_;
  bool tty_;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
  long done_ = 0;
};

}  // namespace dualhex::render
