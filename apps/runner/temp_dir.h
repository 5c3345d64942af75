// A private temporary folder (mkdtemp), removed with its contents when the object goes.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace dualhex::runner {

class TempDir {
 public:
  TempDir() = default;
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Creates TMP/dualhex-TAG.XXXXXX; false with *error when it cannot.
  bool make(const std::string& tag, std::string* error) {
    const std::filesystem::path base = std::filesystem::temp_directory_path();
    std::string tmpl = (base / ("dualhex-" + tag + ".XXXXXX")).string();
    if (!::mkdtemp(tmpl.data())) {
      *error = "cannot create a temporary folder in " + base.string();
      return false;
    }
    path_ = tmpl;
    return true;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace dualhex::runner
