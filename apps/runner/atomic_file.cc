#include "runner/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace dualhex::runner {

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

bool AtomicFile::open(const std::string& path, std::string* error) {
  path_ = path;
  const std::filesystem::path p(path);
  tmp_path_ = (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (!file_) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool AtomicFile::commit(std::string* error) {
  if (!file_) {
    *error = path_ + ": not open";
    return false;
  }
  const bool ok = std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed || std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    *error = path_ + ": cannot finish writing: " + std::strerror(errno);
    std::remove(tmp_path_.c_str());
    return false;
  }
  return true;
}

bool write_file_atomically(const std::string& path, const std::string& text, std::string* error) {
  AtomicFile f;
  if (!f.open(path, error)) return false;
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size()) {
    *error = path + ": write failed: " + std::strerror(errno);
    return false;
  }
  return f.commit(error);
}

bool prepare_output_dir(const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = dir + ": cannot create output directory: " + ec.message();
    return false;
  }
  const std::string probe = (std::filesystem::path(dir) / (".write_probe." + std::to_string(::getpid()))).string();
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) {
    *error = dir + ": output directory is not writable: " + std::strerror(errno);
    return false;
  }
  std::fclose(f);
  std::remove(probe.c_str());
  return true;
}

}  // namespace dualhex::runner
