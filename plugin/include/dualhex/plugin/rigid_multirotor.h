// A rigid multirotor as a MuJoCo engine plugin, "dualhex.rigid" (issue 8's comparison
// vehicles: the fixed-tilt hexarotor and the coplanar hexacopter). The rotors are the
// dual-frame vehicle's (rotor_set.h: the same motor, thrust, drag and reaction models, the
// same config keys), and the controller is control::RigidController (the dual-frame body
// controller + general allocation).
//
// The model needs: a body "airframe" whose only joint is a freejoint; N = 1..6 plugin
// actuators "rotor1".."rotorN" of the instance on sites of that body (as in dualhex.xml).
// Optional: a mocap body "reference" that shows the reference pose. The rotor geometry the
// controller gets (positions from the centre of mass, axes, spins, kappa) is read from the
// compiled model, never from a second copy.
//
// Same rules as VehiclePlugin: one object per mjData, holding nothing that evolves (the
// controller state and the per-run rotor settings are in d->plugin_state, rotor speeds in
// d->act); never writes xfrc_applied, qfrc_applied or ctrl.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/reference.h"
#include "dualhex/controller/rigid_controller.h"
#include "dualhex/plugin/rotor_set.h"
#include "dualhex/plugin/step_clock.h"

namespace dualhex::plugin {

inline constexpr char kRigidPluginName[] = "dualhex.rigid";

class RigidMultirotor {
 public:
  // Reads and validates instance `instance` of m; null and *error on a bad model.
  static std::unique_ptr<RigidMultirotor> create(const mjModel* m, mjData* scratch, int instance, std::string* error);
  // The plugin object of the first dualhex.rigid instance in d, or null.
  static RigidMultirotor* of(const mjModel* m, mjData* d);
  static const RigidMultirotor* of(const mjModel* m, const mjData* d);

  // Mass, inertia about the centre of mass and rotor geometry, from the compiled model.
  const control::RigidVehicleParams& params() const { return params_; }

  void set_controller(std::shared_ptr<const control::RigidController> controller, control::ReferenceSpec reference);
  const control::RigidController* controller() const { return controller_.get(); }
  const control::ReferenceSpec& reference() const { return reference_; }

  control::RigidControllerState controller_state(const mjModel* m, const mjData* d) const;
  // The truth (needs the position and velocity stages, true inside the callbacks).
  control::Measurement measurement(const mjModel* m, const mjData* d) const;

  int body() const { return body_; }
  int root_qpos() const { return root_qpos_; }
  int root_dof() const { return root_dof_; }
  int rotor_count() const { return rotors_.count(); }
  const RotorIds& rotor_ids(int i) const { return rotors_.ids(i); }
  const RotorParams& rotor(int i) const { return rotors_.nominal(i); }
  const RotorSet& rotors() const { return rotors_; }

  // --- engine callbacks (engine_plugin.cc) -------------------------------------------------
  // The mjDSBL_SPRING / mjDSBL_DAMPER flags already warned about for this mjData (engine_plugin.cc).
  mutable int passive_flags_warned = 0;
  static constexpr bool kHasSensors = false;
  static constexpr int kPropulsionOffset = kRotorRunStateDoubles;
  static constexpr int kControllerOffset = kPropulsionOffset + kPropulsionCoreDoubles;
  static constexpr int kDelayLines = kControllerOffset + control::kRigidControllerStateDoubles;  // then the rows
  static int state_size(const mjModel* m, int instance) { return kDelayLines + delay_lines(m, instance).doubles(); }
  // The state of a fresh or reset mjData (the per-run rotor settings of the config).
  void reset_state(mjtNum* state) const;
  PropulsionState propulsion_state(const mjModel* m, const mjData* d) const;
  void set_propulsion_state(const mjModel* m, mjData* d, const PropulsionState& ps) const;
  const PropulsionNow& propulsion_now() const { return now_; }
  RotorRunState rotor_run(const mjModel* m, const mjData* d) const;
  // The commands the rotors follow now (the controller's, or d->ctrl without one).
  void commands(const mjModel* m, const mjData* d, double* u) const;
  // The stages (engine_plugin.cc).
  void compute_passive(const mjModel* m, mjData* d) const;
  void compute_act_dot(const mjModel* m, mjData* d) const;
  void compute_actuator(const mjModel* m, mjData* d) const;
  void advance(const mjModel* m, mjData* d) const;

 private:
  RigidMultirotor() = default;
  mjtNum* state(const mjModel* m, mjData* d) const { return d->plugin_state + m->plugin_stateadr[instance_]; }
  const mjtNum* state(const mjModel* m, const mjData* d) const { return d->plugin_state + m->plugin_stateadr[instance_]; }

  int instance_ = -1;
  // The controller's tick at the step's first evaluation (derived; advance commits it).
  void tick(const mjModel* m, const mjData* d) const;
  int body_ = -1, root_qpos_ = -1, root_dof_ = -1;
  RotorSet rotors_;
  control::RigidVehicleParams params_;
  std::shared_ptr<const control::RigidController> controller_;
  control::ReferenceSpec reference_;
  // This evaluation (derived, per mjData, copied by mj_copyData).
  mutable StepClock clock_;
  mutable bool tick_valid_ = false;
  mutable control::RigidControllerState tick_{};
  mutable PropulsionState ps_{};
  mutable PropulsionNow now_ = free_air_propulsion_now(), start_now_ = free_air_propulsion_now();
};

}  // namespace dualhex::plugin
