// The controller's own prediction of the top rotors' slipstreams on the bottom rotors (issue
// 14), so that the bottom mixer asks an immersed rotor for the thrust it will actually make:
// T_cmd / f. The same model the plant uses (physics/aerodynamics.h: wake crossing, disc overlap,
// interference factor), fed with what the controller knows: the measured tilts, the top rotors'
// commanded thrusts, and its velocity through the air taken as its ground velocity (it does
// not know the wind). No allocation, no state.
#pragma once

#include <array>

#include "dualhex/physics/aerodynamics.h"
#include "dualhex/controller/geometry.h"

namespace dualhex::control {

// Thrust and torque factors of each rotor (1 for the top rotors, which no slipstream reaches)
// for frame rotations R_BT, R_BBf, top thrusts top_thrust_N[0..2] and the vehicle's velocity
// v_B through the air (body axes).
std::array<physics::InterferenceFactor, 6> predicted_interference(const VehicleParams& p, const Mat3& R_BT, const Mat3& R_BBf,
                                                      const double* top_thrust_N, const Vec3& v_B);

}  // namespace dualhex::control
