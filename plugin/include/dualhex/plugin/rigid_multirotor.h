// A rigid multirotor inside MuJoCo's step (issue 8's comparison vehicles: the fixed-tilt
// hexarotor and the coplanar hexacopter). The rotors are the dual-frame vehicle's
// (rotor_model.h: rotor speed as activation, thrust C_L w^2 as the user gain along the site
// z, drag from the gear), with their gyroscopic and spin-up reactions, and the controller is
// control::RigidController (the dual-frame body controller + general allocation).
//
// The model needs: a body "airframe" whose only joint is a freejoint; N = 1..6 actuators
// "rotor1".."rotorN" with dyntype/gaintype user on sites of that body (as in dualhex.xml);
// <size nuserdata> >= kRigidControllerStateDoubles. Optional: custom numerics
// dualhex_rotor_inertia (kg m^2, default 4e-6) and dualhex_gyroscopic (0/1, default 1); a
// mocap body "reference" that shows the reference pose. The rotor geometry the controller
// gets (positions from the centre of mass, axes, spins, kappa) is read from the compiled
// model, never from a second copy.
//
// Same rules as VehiclePlugin: no evolving state in the object (controller state in
// d->userdata, rotor speeds in d->act), never writes xfrc_applied or qfrc_applied.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/reference.h"
#include "dualhex/controller/rigid_controller.h"
#include "dualhex/plugin/model_callbacks.h"
#include "dualhex/plugin/rotor_model.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

class RigidMultirotor : public ModelCallbacks {
 public:
  // Reads and validates the vehicle in m; null and *error on a bad model.
  static std::unique_ptr<RigidMultirotor> create(const mjModel* m, std::string* error);

  // Mass, inertia about the centre of mass and rotor geometry, from the compiled model.
  const control::RigidVehicleParams& params() const { return params_; }

  void set_controller(std::shared_ptr<const control::RigidController> controller, control::ReferenceSpec reference);
  const control::RigidController* controller() const { return controller_.get(); }
  const control::ReferenceSpec& reference() const { return reference_; }

  void init_data(mjData* d) const;  // after mj_makeData / mj_resetData
  control::RigidControllerState controller_state(const mjData* d) const;
  // The truth (needs the position and velocity stages, true inside the callbacks).
  control::Measurement measurement(const mjModel* m, const mjData* d) const;

  int body() const { return body_; }
  int root_qpos() const { return root_qpos_; }
  int root_dof() const { return root_dof_; }
  int rotor_count() const { return n_; }
  const RotorIds& rotor_ids(int i) const { return ids_[i]; }
  const RotorParams& rotor(int i) const { return rotors_[i]; }

  mjtNum act_dyn(const mjModel* m, const mjData* d, int actuator) const override;
  mjtNum act_gain(const mjModel* m, const mjData* d, int actuator) const override;
  void passive(const mjModel* m, mjData* d) const override;
  void control(const mjModel* m, mjData* d) const override;

 private:
  static constexpr int kMaxActuators = 64;
  RigidMultirotor() = default;
  int rotor_of_actuator(int a) const { return a >= 0 && a < kMaxActuators ? rotor_of_actuator_[a] : -1; }

  int body_ = -1, root_qpos_ = -1, root_dof_ = -1, mocap_reference_ = -1, n_ = 0;
  std::array<RotorIds, control::kMaxRotors> ids_{};
  std::array<RotorParams, control::kMaxRotors> rotors_{};
  int rotor_of_actuator_[kMaxActuators];
  double rotor_inertia_kgm2_ = 4e-6;
  bool gyroscopic_ = true;
  control::RigidVehicleParams params_;
  std::shared_ptr<const control::RigidController> controller_;
  control::ReferenceSpec reference_;
};

}  // namespace dualhex::plugin
