// The controller of a rigid multirotor with fixed rotors (issue 8's comparison vehicles):
// the dual-frame vehicle's body controller (body_controller.h: position_loop,
// attitude_loop, desired_force_B, desired_torque_B, the same gains) followed by the general
// allocation (general_allocation.h) and the rotor speed map u = sqrt(f / C_L) / w_max.
//
// Fully actuated (rank of B = 6, the fixed-tilt hexarotor): the attitude reference is the
// scenario's, and the force f_B = m R^T (a + g e3) is allocated whole, lateral part included.
// Underactuated (rank < 6, the coplanar hexacopter): thrust only along z_B, so the attitude
// reference is made from the thrust direction (z_ref = (a + g e3)/|a + g e3|, heading from
// the reference yaw), the scenario's roll and pitch are ignored, and only the thrust along the
// current z_B is allocated (the standard geometric construction, e.g. Lee et al. 2010).
//
// Same contract as Controller: immutable, state in a trivially copyable struct of doubles,
// loops scheduled by time, no allocation in step().
#pragma once

#include <type_traits>

#include "dualhex/controller/body_controller.h"
#include "dualhex/controller/controller.h"
#include "dualhex/controller/general_allocation.h"

namespace dualhex::control {

struct RigidVehicleParams {
  double mass_kg = 0.8;
  Mat3 J_B = Mat3::Zero();               // kg m^2 about the centre of mass
  double gravity_m_s2 = 9.8;
  std::array<RotorGeometry, kMaxRotors> rotors{};
  int rotor_count = 6;
  double C_L = 3.846153846e-7;           // N s^2
  double omega_max_rad_s = 2600.0;

  double thrust_max_N() const { return C_L * omega_max_rad_s * omega_max_rad_s; }
  // As VehicleParams for the body controller's functions (no tilting frames: J_F = 0).
  VehicleParams body_params() const;
};

struct RigidControllerSettings {
  BodyGains body;
  GeneralAllocationSettings allocation;  // thrust_max_N is set from the params
  double position_rate_hz = 200.0;
  double attitude_rate_hz = 500.0;       // attitude loop, allocation and rotor commands
  double max_tilt_underactuated_rad = 0.6;  // thrust-direction reference limit (about 34 deg)
};

struct RigidControllerState {
  double last_tick[2] = {-1.0, -1.0};   // position, attitude
  BodyState body;
  double a_cmd_W[3] = {0, 0, 0};
  double alpha_cmd_B[3] = {0, 0, 0};
  double force_B[3] = {0, 0, 0};
  double torque_B[3] = {0, 0, 0};
  double ref_euler_rad[3] = {0, 0, 0};  // the attitude reference actually used
  double unallocated[6] = {0, 0, 0, 0, 0, 0};
  double saturated = 0.0;
  double attitude_ref_clamped = 0.0;
  double thrust_cmd_N[6] = {0, 0, 0, 0, 0, 0};
  double u[6] = {0, 0, 0, 0, 0, 0};
};
static_assert(std::is_trivially_copyable_v<RigidControllerState>, "RigidControllerState must be memcpy-able");
constexpr int kRigidControllerStateDoubles = sizeof(RigidControllerState) / sizeof(double);
static_assert(sizeof(RigidControllerState) % sizeof(double) == 0, "RigidControllerState must be whole doubles");

class RigidController {
 public:
  RigidController(const RigidVehicleParams& params, const RigidControllerSettings& settings);

  const RigidVehicleParams& params() const { return params_; }
  const RigidControllerSettings& settings() const { return settings_; }
  const GeneralAllocator& allocator() const { return allocator_; }
  bool fully_actuated() const { return allocator_.rank() == 6; }

  // Runs the loops due at t_s (m.top / m.bottom are not used). True if any ran.
  bool step(double t_s, const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const;

 private:
  void position_tick(const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const;
  void attitude_tick(const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const;

  RigidVehicleParams params_;
  RigidControllerSettings settings_;
  VehicleParams body_params_;
  GeneralAllocator allocator_;
};

}  // namespace dualhex::control
