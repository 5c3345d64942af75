// One simulated flight: the model with the plugin attached, the controller, the scenario's
// initial state and pushes, stepped by the caller. dualhex-sim and dualhex-render both run
// flights through this class, so they simulate exactly the same thing.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/plugin/vehicle_plugin.h"
#include "runner/flight_core.h"
#include "runner/model_loader.h"
#include "runner/scenario.h"

namespace dualhex::runner {

// What the trace and the metrics record at one instant (SI; angles in radians here).
struct Sample {
  double t_s = 0.0;
  control::Vec3 p_W, v_W, euler_rad;
  control::Vec3 ref_p_W, ref_euler_rad;
  std::array<double, 4> tilt_rad{};      // top roll, top pitch, bottom roll, bottom pitch (hinge angles)
  std::array<double, 4> tilt_ref_rad{};
  std::array<double, 6> omega_rad_s{};   // rotor speeds
  std::array<double, 6> thrust_N{};      // applied this step: C_L w^2 of the lagged speed
  std::array<double, 6> u{};             // commanded ESC input
  // Propulsion at this instant (plugin::PropulsionState): the prop's aerodynamic torque
  // magnitude kappa T, the motor's shaft torque K_t i - tau_loss and its current (negative
  // while an ESC brakes actively), and the shared battery.
  std::array<double, 6> drag_torque_Nm{};
  std::array<double, 6> motor_torque_Nm{};
  std::array<double, 6> motor_current_A{};
  double battery_V = 0.0, battery_current_A = 0.0, battery_soc = 0.0;
  std::array<double, 6> interference{};  // the top slipstreams' thrust factor on each rotor (1 = free air)
  control::Vec3 wind_W = control::Vec3::Zero();        // m/s, at the vehicle
  control::Vec3 aero_force_W = control::Vec3::Zero();  // N, H-forces and airframe drag
  std::array<double, 2> rotor_axis_tilt_rad{};  // angle of each frame's axis from world vertical
  double thrust_sum_N = 0.0;
  // What the controller sees (the estimator's output in sensors mode, the truth in ideal mode).
  control::Vec3 est_p_W, est_v_W, est_euler_rad;
  std::array<double, 4> est_tilt_rad{};
  bool uwb_dropout = false;      // a UWB dropout window is active
  double lateral_scale = 1.0, torque_scale = 1.0;
  bool attitude_ref_clamped = false, mixer_saturated = false;
};

struct Divergence {
  double t_s = 0.0;
  std::string cause;
};

class Simulation {
 public:
  // Loads the model, attaches the plugin and the controller, applies the variant's
  // imperfections, sets the initial state. nullptr and *error on bad input.
  // models: a batch's compiled models (model_loader.h); null compiles the file.
  static std::unique_ptr<Simulation> create(const Scenario& sc, VehicleVariant variant, std::string* error,
                                            ModelCache* models = nullptr);
  ~Simulation();

  const mjModel* model() const { return m_; }
  // Write access may change the state: the next step() then runs its own mj_forward.
  mjData* data() { return d_; }
  const mjData* data() const { return d_; }
  const Scenario& scenario() const { return sc_; }
  VehicleVariant variant() const { return variant_; }
  const plugin::VehiclePlugin& plugin() const { return *plugin_; }
  const control::Controller& controller() const { return *controller_; }
  // The rotors' ESCs, motors and the battery: their state, and their values at the last
  // evaluation (mj_step or mj_forward).
  plugin::PropulsionState propulsion() const { return plugin_->propulsion_state(m_, d_); }
  const plugin::PropulsionNow& propulsion_now() const { return plugin_->propulsion_now(); }
  double time() const { return d_->time; }
  long total_steps() const;

  // One physics step (pushes applied first). False once the run diverged.
  bool step();
  const std::optional<Divergence>& divergence() const { return divergence_; }

  // The state at the current time, with derived quantities refreshed (runs mj_forward, a pure
  // function of the state: the mj_step that follows computes the same).
  Sample sample();

 private:
  Simulation() = default;
  void set_initial_state();
  FreeRoot root() const;
  // The scenario's reference at the current time into the mocap body and the feedforward, as a
  // user flying a trajectory does before each step.
  void write_reference();

  Scenario sc_;
  VehicleVariant variant_ = VehicleVariant::kNominal;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  plugin::VehiclePlugin* plugin_ = nullptr;  // owned by d_ (its plugin_data)
  std::shared_ptr<const control::Controller> controller_;
  std::optional<Divergence> divergence_;
};

}  // namespace dualhex::runner
