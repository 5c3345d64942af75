// The four MuJoCo callbacks of one model, as an interface, for vehicles other than the
// dual-frame VehiclePlugin (which the registry knows directly). mujoco222_callbacks.cc
// dispatches to whichever is registered for a model; a MuJoCo 3 front end would do the same.
#pragma once

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

class ModelCallbacks {
 public:
  virtual ~ModelCallbacks() = default;
  virtual mjtNum act_dyn(const mjModel* m, const mjData* d, int actuator) const = 0;
  virtual mjtNum act_gain(const mjModel* m, const mjData* d, int actuator) const = 0;
  virtual void passive(const mjModel* m, mjData* d) const = 0;
  virtual void control(const mjModel* m, mjData* d) const = 0;
};

// Registers c for m in the same per-model registry as plugin::Registration (and installs the
// process-wide callbacks once). Ends when destroyed; c and m must outlive it.
class CallbacksRegistration {
 public:
  CallbacksRegistration(const mjModel* m, const ModelCallbacks* c);
  ~CallbacksRegistration();
  CallbacksRegistration(const CallbacksRegistration&) = delete;
  CallbacksRegistration& operator=(const CallbacksRegistration&) = delete;

 private:
  const mjModel* model_;
};

}  // namespace dualhex::plugin
