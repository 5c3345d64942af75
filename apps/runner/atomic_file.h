// Files that appear only when complete: written under a temporary name in the same
// folder and renamed at commit(), so an interrupted run never leaves a truncated output.
#pragma once

#include <cstdio>
#include <string>

namespace dualhex::runner {

class AtomicFile {
 public:
  AtomicFile() = default;
  ~AtomicFile();  // an uncommitted file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Opens PATH's temporary sibling for writing; false with *error naming the path.
  bool open(const std::string& path, std::string* error);
  std::FILE* get() { return file_; }
  // Flushes, closes and renames onto the final path; false with *error on any failure.
  bool commit(std::string* error);
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_path_;
  std::FILE* file_ = nullptr;
};

// Writes text to path atomically.
bool write_file_atomically(const std::string& path, const std::string& text, std::string* error);

// Creates DIR (and parents) and checks that a file can be written in it.
bool prepare_output_dir(const std::string& dir, std::string* error);

}  // namespace dualhex::runner
