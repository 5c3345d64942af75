#include "runner/model_loader.h"

#include <cstdio>
#include <mutex>
#include <sstream>
#include <vector>

#include "runner/mujoco_errors.h"
#include "runner/plugin_config_edit.h"

namespace dualhex::runner {
namespace {
// The compiler's message on one line, each line once, joined by "; " (the plugin raises its
// reason as the error itself; other plugins' warnings MuJoCo may append more than once).
std::string one_line(const char* text) {
  std::istringstream in(text);
  std::vector<std::string> seen;
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    bool dup = false;
    for (const std::string& s : seen) dup |= s == line;
    if (dup) continue;
    seen.push_back(line);
    out += (out.empty() ? "" : "; ") + line;
  }
  return out;
}

// Parses and compiles `path` at `timestep_s`: the timestep is set in the spec before compiling,
// because the plugin sizes its delay lines from it (rotor_set.h DelayLines). Null and the
// compiler's message in buf on failure.
mjModel* compile_at(const std::string& path, const mjVFS* vfs, double timestep_s, char* buf, int size) {
  mjSpec* spec = mj_parseXML(path.c_str(), vfs, buf, size);
  if (!spec) return nullptr;
  struct Free {  // also when MuJoCo's error handler throws
    mjSpec* s;
    ~Free() { mj_deleteSpec(s); }
  } free_spec{spec};
  spec->option.timestep = timestep_s;
  mjModel* m = mj_compile(spec, vfs);
  if (!m) std::snprintf(buf, size, "%s", mjs_getError(spec));
  return m;
}

}  // namespace

mjModel* load_model(const std::string& path, double timestep_s, std::string* error,
                    const std::map<std::string, std::string>& plugin_config) {
  runner::install_error_handlers();
  static std::mutex load_mutex;
  char buf[1000] = "";
  mjModel* m = nullptr;
  try {
    std::lock_guard<std::mutex> lock(load_mutex);
    if (plugin_config.empty()) {
      m = compile_at(path, nullptr, timestep_s, buf, sizeof(buf));
    } else {
      struct Vfs {  // freed also when MuJoCo's error handler throws
        mjVFS v;
        Vfs() { mj_defaultVFS(&v); }
        ~Vfs() { mj_deleteVFS(&v); }
      } vfs;
      std::string edit_error;
      if (add_plugin_config_to_vfs(path, plugin_config, &vfs.v, &edit_error))
        m = compile_at(path, &vfs.v, timestep_s, buf, sizeof(buf));
      if (!edit_error.empty()) {
        *error = edit_error;
        return nullptr;
      }
    }
  } catch (const runner::MujocoError& e) {
    *error = path + ": " + e.what();
    return nullptr;
  }
  if (!m) {
    *error = path + ": cannot load model: " + one_line(buf);
    return nullptr;
  }
  return m;  // at timestep_s: compile_at set it in the spec
}

mjModel* ModelCache::load(const std::string& path, double timestep_s, std::string* error,
                          const std::map<std::string, std::string>& plugin_config) {
  std::lock_guard<std::mutex> lock(mutex_);
  const mjModel* compiled = nullptr;
  for (const Entry& e : entries_)
    if (e.path == path && e.plugin_config == plugin_config && e.timestep_s == timestep_s) compiled = e.model.get();
  if (!compiled) {
    mjModel* m = load_model(path, timestep_s, error, plugin_config);
    if (!m) return nullptr;
    Entry e;
    e.path = path;
    e.plugin_config = plugin_config;
    e.timestep_s = timestep_s;
    e.model.reset(m);
    entries_.push_back(std::move(e));
    compiled = m;
  }
  mjModel* copy = mj_copyModel(nullptr, compiled);
  if (!copy) {
    *error = path + ": mj_copyModel failed";
    return nullptr;
  }
  return copy;
}

}  // namespace dualhex::runner
