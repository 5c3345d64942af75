// Small helpers shared by the dualhex tests: source-tree paths, model loading with the
// compiler's message in the failure, MuJoCo error/warning handlers that never reach the
// default handler (which waits on stdin), and a warning check on mjData.
#pragma once

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef DUALHEX_SOURCE_DIR
#error "DUALHEX_SOURCE_DIR must be defined (absolute path of the source tree)"
#endif

namespace dualhex::test {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Absolute path of a file in the source tree, e.g. SourcePath("models/scene.xml").
inline std::string SourcePath(const std::string& relative) {
  return std::string(DUALHEX_SOURCE_DIR) + "/" + relative;
}

// Messages MuJoCo passed to mju_user_warning (cleared by the test that reads them).
inline std::vector<std::string>& MujocoWarnings() {
  static std::vector<std::string> warnings;
  return warnings;
}

// mju_error: throw, so the test fails with the message instead of the default handler
// printing "press Enter" and blocking. mju_warning: record and fail the current test.
inline void ThrowingMujocoError(const char* msg) {
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}
inline void RecordingMujocoWarning(const char* msg) {
  MujocoWarnings().emplace_back(msg);
  ADD_FAILURE() << "MuJoCo warning: " << msg;
}

// Installed before main() runs by any test that includes this header.
struct MujocoHandlerInstaller {
  MujocoHandlerInstaller() {
    mju_user_error = &ThrowingMujocoError;
    mju_user_warning = &RecordingMujocoWarning;
  }
};
inline const MujocoHandlerInstaller kMujocoHandlerInstaller{};

// Load an MJCF (or .mjb) file. On failure adds a test failure with the compiler's
// message and returns nullptr: use as  auto m = LoadModel(p); ASSERT_NE(m, nullptr);
inline ModelPtr LoadModel(const std::string& path) {
  char error[1000] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "loading " << path << ": " << e.what();
    return nullptr;
  }
  if (!m) ADD_FAILURE() << "loading " << path << ": " << error;
  return ModelPtr(m);
}

// Load MJCF text through a virtual file system under the name `name`. `extra` holds
// further (name, text) files it may <include>.
inline ModelPtr LoadModelFromString(
    const std::string& xml, const std::string& name = "model.xml",
    const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  auto add = [&](const std::string& file, const std::string& text) {
    return mj_addBufferVFS(vfs.get(), file.c_str(), text.data(), static_cast<int>(text.size())) == 0;
  };
  bool ok = add(name, xml);
  for (const auto& [file, text] : extra) ok = ok && add(file, text);
  if (!ok) {
    mj_deleteVFS(vfs.get());
    ADD_FAILURE() << "could not build the VFS for " << name;
    return nullptr;
  }
  char error[1000] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(name.c_str(), vfs.get(), error, sizeof(error));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "loading " << name << " from string: " << e.what();
  }
  if (!m && error[0]) ADD_FAILURE() << "loading " << name << " from string: " << error;
  mj_deleteVFS(vfs.get());
  return ModelPtr(m);
}

// Read a text file of the source tree (empty string and a failure if unreadable).
inline std::string ReadSourceFile(const std::string& relative) {
  std::string path = SourcePath(relative), text;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) text.append(buf, n);
    std::fclose(f);
  } else {
    ADD_FAILURE() << "cannot read " << path;
  }
  return text;
}

inline DataPtr MakeData(const mjModel* m) { return DataPtr(mj_makeData(m)); }

// Fails the current test if mjData recorded any MuJoCo warning.
inline void ExpectNoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) {
    EXPECT_EQ(d->warning[i].number, 0)
        << "MuJoCo warning number " << i << " (mjtWarning) at time " << d->time
        << " (info " << d->warning[i].lastinfo << ")";
  }
}

}  // namespace dualhex::test
