// One flight of a rigid multirotor (plugin/rigid_multirotor.h) through a scenario file: the
// counterpart of runner::Simulation for issue 8's comparison vehicles. The scenario gives the
// reference, initial state, pushes (xfrc_applied on the airframe, at its centre of mass),
// duration, timestep and the body gains; the model is the rigid vehicle's scene.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/plugin/rigid_multirotor.h"
#include "runner/flight_core.h"
#include "runner/scenario.h"

namespace dualhex::efficiency {

class RigidSimulation {
 public:
  // model_path overrides the scenario's model. nullptr and *error on bad input.
  static std::unique_ptr<RigidSimulation> create(const runner::Scenario& sc, const std::string& model_path,
                                                 std::string* error);
  ~RigidSimulation();

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }
  const plugin::RigidMultirotor& plugin() const { return *plugin_; }
  const control::RigidController& controller() const { return *controller_; }
  double time() const { return d_->time; }
  long total_steps() const;

  bool step();  // pushes first; false once diverged
  const std::optional<std::string>& divergence() const { return divergence_; }

  // Thrusts applied in the last step (N; C_L w^2 of the lagged speed), rotors 0..n-1.
  std::array<double, 6> applied_thrust_N() const;
  // The propulsion state after the last step: motor currents and voltages, the battery's
  // voltage, current, terminal power v_bat i_bat and its integral (rotor_set.h).
  plugin::PropulsionState propulsion() const { return plugin_->propulsion_state(m_, d_); }
  // The truth at the current state (runs mj_forward; harmless, the controller is time-scheduled).
  control::Measurement measure();

 private:
  RigidSimulation() = default;
  void set_initial_state();
  runner::FreeRoot root() const;
  runner::Scenario sc_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  plugin::RigidMultirotor* plugin_ = nullptr;  // owned by d_ (its plugin_data)
  std::shared_ptr<const control::RigidController> controller_;
  std::optional<std::string> divergence_;
};

}  // namespace dualhex::efficiency
