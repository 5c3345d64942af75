#include "render/image_output.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

// Debian's libstb-dev: header-only; the implementation is compiled here, once in the program.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace dualhex::render {
namespace {

// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

}  // namespace

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = (std::filesystem::path(dir) / name).string();
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

bool can_create_file(const std::string& path, std::string* error) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) {
    *error = path + ": folder " + dir.string() + " does not exist";
    return false;
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    *error = path + ": " + dir.string() + " is not a folder";
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a folder";
    return false;
  }
  // access(W_OK) is not enough: it says yes to root for folders where nothing can be created
  // (/proc, a read-only mount). So a hidden probe file is created and removed at once.
  std::string probe = (dir / ".dualhex-render.probe.XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    *error = path + ": cannot create a file in folder " + dir.string() + ": " + std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

VideoEncoder::~VideoEncoder() { abort(); }

void VideoEncoder::abort() {
  if (pipe_) {
    pclose(pipe_);  // ffmpeg sees end of input and exits; its output is discarded below
    pipe_ = nullptr;
  }
  if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
  tmp_path_.clear();
}

bool VideoEncoder::open(const std::string& ffmpeg, const std::string& path, int width, int height, double fps,
                        std::string* error) {
  if (width % 2 != 0 || height % 2 != 0) {
    *error = "video width and height must be even (H.264 yuv420p); got " + std::to_string(width) + "x" +
             std::to_string(height);
    return false;
  }
  path_ = path;
  const std::filesystem::path p(path);
  // Same extension as the output, so ffmpeg picks the same container.
  tmp_path_ = (p.parent_path() / ("." + p.stem().string() + ".tmp." + std::to_string(::getpid()) +
                                  (p.has_extension() ? p.extension().string() : std::string(".mp4"))))
                  .string();
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << shell_quote(ffmpeg) << " -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " << width << "x" << height
      << " -r " << fps << " -i - -c:v libx264 -pix_fmt yuv420p -preset veryfast -crf 20 -movflags +faststart "
      << shell_quote(tmp_path_);
  pipe_ = popen(cmd.str().c_str(), "w");
  if (!pipe_) {
    *error = "cannot start ffmpeg: " + std::string(std::strerror(errno));
    tmp_path_.clear();
    return false;
  }
  frame_bytes_ = static_cast<size_t>(width) * height * 3;
  return true;
}

bool VideoEncoder::write(const std::vector<unsigned char>& rgb, std::string* error) {
  if (!pipe_ || rgb.size() != frame_bytes_) {
    *error = "video encoder not open or wrong frame size";
    return false;
  }
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    *error = "ffmpeg stopped accepting frames (" + std::string(std::strerror(errno)) + "); see its message above";
    return false;
  }
  return true;
}

bool VideoEncoder::finish(std::string* error) {
  if (!pipe_) {
    *error = "video encoder not open";
    return false;
  }
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *error = "ffmpeg failed (" +
             (status == -1 ? std::string(std::strerror(errno))
                           : WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                               : std::string("killed by a signal")) +
             ")";
    abort();
    return false;
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    *error = path_ + ": cannot rename the finished video into place: " + std::strerror(errno);
    abort();
    return false;
  }
  tmp_path_.clear();
  return true;
}

bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb,
               std::string* error) {
  // Written under a temporary name and renamed, like every other output.
  const std::filesystem::path p(path);
  const std::string tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  if (!stbi_write_png(tmp.c_str(), width, height, 3, rgb.data(), width * 3)) {
    std::remove(tmp.c_str());
    *error = path + ": cannot write PNG";
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = path + ": cannot write PNG: " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace dualhex::render
