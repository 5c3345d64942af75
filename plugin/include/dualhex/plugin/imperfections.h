// Imperfections of the simulated vehicle, applied to the compiled model (the controller keeps
// the nominal values it read before). They exist so that tests do not only ever fly a perfectly
// symmetric vehicle, which hides most errors.
#pragma once

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/geometry.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

struct Imperfections {
  control::Vec3 fuselage_com_offset_m = control::Vec3::Zero();  // shift of the fuselage's centre of mass, in B
  std::array<double, 6> C_L_scale{1, 1, 1, 1, 1, 1};            // per rotor, multiplies C_L
  std::array<double, 6> C_T_scale{1, 1, 1, 1, 1, 1};            // per rotor, multiplies C_T (so kappa = C_T/C_L)
  std::array<double, 6> motor_tau_scale{1, 1, 1, 1, 1, 1};      // per rotor, multiplies every motor time constant
  double mass_scale = 1.0;     // multiplies every vehicle body's mass (a payload spread like the vehicle)
  double inertia_scale = 1.0;  // multiplies every vehicle body's rotational inertia (after mass_scale)
  // Issue 15: what the gyroscopic feedforward and the frame loops rely on, also off nominal.
  std::array<double, 6> rotor_inertia_scale{1, 1, 1, 1, 1, 1};  // per rotor, multiplies bell + prop inertia
  // top, bottom; per axis of the frame, the scale of its mass's spread along that axis (the
  // second moment sum m x^2 of x, y, z): the principal moments are sums of two of them, so any
  // positive scales give a body that exists (A + B >= C for every order; issue 25).
  std::array<control::Vec3, 2> frame_inertia_scale{control::Vec3::Ones(), control::Vec3::Ones()};
  std::array<control::Vec3, 2> frame_com_offset_m{control::Vec3::Zero(), control::Vec3::Zero()};   // top, bottom; from the pivot, in the frame
  double hinge_friction_Nm = 0.0;  // dry friction (MuJoCo frictionloss) of each of the four hinges
};

// The named, documented "imperfect" vehicle of the regression scenarios (plugin/README.md):
// fuselage centre of mass 5 mm off in x and y, C_L and C_T spread over +-3 %, motor time
// constants over +-10 %, rotor inertias over +-20 %, frame inertias over +-20 % per axis, each
// frame's centre of mass 3.6 / 4.1 mm off its pivot, 2 mN m of dry friction in every hinge; in
// fixed patterns so that every run is the same.
Imperfections imperfect_vehicle();

// The principal moments of a body whose mass spreads along its principal axes by `spread_scale`
// (x, y, z) of what gives `inertia` (kg m^2): the second moments S_x = (I_y + I_z - I_x) / 2 and
// so on, scaled, then summed back (I_x = S_y + S_z, ...). Satisfies the triangle inequalities
// whenever `inertia` does and the scales are positive.
control::Vec3 spread_scaled_inertia(const control::Vec3& inertia, const control::Vec3& spread_scale);
// Whether principal moments are those of a body that exists: positive, and each at most the sum
// of the other two (MuJoCo's compiler rule for diaginertia, with its relative tolerance).
bool physical_inertia(const control::Vec3& inertia);

// Checks every field; false with a message naming the field and the allowed range.
bool check_imperfections(const Imperfections& imp, std::string* error);

// The model's part, applied to m before its mjData are made: body_ipos, body_mass,
// body_inertia (the frames' too), the hinges' dof_frictionloss, and each rotor's gear (kappa scaled by C_T_scale / C_L_scale, so that the drag
// torque, gear[5] times the scaled thrust, scales with C_T_scale).
bool apply_model_imperfections(mjModel* m, const VehicleModel& v, const Imperfections& imp, std::string* error);

// The rotors' part, per mjData: C_L, motor time-constant and inertia scales into the per-run state.
void apply_rotor_imperfections(const Imperfections& imp, RotorRunState* run);

}  // namespace dualhex::plugin
