// Loading an MJCF for a run. MuJoCo's XML compiler is not documented as thread-safe, so
// every loader in the process (dual-frame and rigid-multirotor simulations alike) goes through
// this one function and its one lock; MuJoCo errors become a message instead of the default
// handler that waits on stdin.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace dualhex::runner {

// The compiled model with its timestep set, or nullptr and *error naming the file.
// plugin_config: config keys set on the model's dualhex.vehicle instance before it compiles
// (through mjSpec; the plugin then checks them as if the file had them). Empty: the file as is.
mjModel* load_model(const std::string& path, double timestep_s, std::string* error,
                    const std::map<std::string, std::string>& plugin_config = {});

// The compiled models of a batch (issue 17): each file (with its plugin config) is compiled
// once, at its first run, and every run gets an mj_copyModel of it: the same arrays bit for
// bit, without the XML compile (about 22 ms of wall time a run here, much of it building the
// scene's textures, against a paper circle's 0.5-1 s). The files are taken not to change
// while the batch runs. Thread-safe; a failed load is not kept (each run reports it).
class ModelCache {
 public:
  ModelCache() = default;
  ModelCache(const ModelCache&) = delete;
  ModelCache& operator=(const ModelCache&) = delete;
  // As load_model; the caller owns (mj_deleteModel) the copy it gets.
  mjModel* load(const std::string& path, double timestep_s, std::string* error,
                const std::map<std::string, std::string>& plugin_config = {});

 private:
  struct Entry {
    std::string path;
    std::map<std::string, std::string> plugin_config;
    double timestep_s = 0.0;  // compiled at it (the plugin's delay lines are sized from it)
    std::unique_ptr<mjModel, void (*)(mjModel*)> model{nullptr, mj_deleteModel};
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

}  // namespace dualhex::runner
