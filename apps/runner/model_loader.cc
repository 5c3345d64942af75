#include "runner/model_loader.h"

#include <mutex>

#include "runner/mujoco_errors.h"

namespace dualhex::runner {

mjModel* load_model(const std::string& path, double timestep_s, std::string* error) {
  runner::install_error_handlers();
  static std::mutex load_mutex;
  char buf[1000] = "";
  mjModel* m = nullptr;
  try {
    std::lock_guard<std::mutex> lock(load_mutex);
    m = mj_loadXML(path.c_str(), nullptr, buf, sizeof(buf));
  } catch (const runner::MujocoError& e) {
    *error = path + ": " + e.what();
    return nullptr;
  }
  if (!m) {
    *error = path + ": cannot load model: " + buf;
    return nullptr;
  }
  m->opt.timestep = timestep_s;
  return m;
}

}  // namespace dualhex::runner
