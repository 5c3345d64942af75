// The vehicle as the plugin finds it in a compiled mjModel: ids and addresses of the bodies,
// joints, sites and actuators it relies on, each rotor's parameters, and the plugin's options.
// The rotors' constants come from the plugin instance's <config> and each rotor's gear
// (rotor_set.h); plugin/README.md lists every field with its unit and range.
#pragma once

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/geometry.h"
#include "dualhex/plugin/rotor_set.h"

namespace dualhex::plugin {

struct FrameIds {
  int body = -1;
  int roll_joint = -1, pitch_joint = -1;
  int roll_qpos = -1, pitch_qpos = -1;
  int roll_dof = -1, pitch_dof = -1;
};

struct VehicleModel {
  int fuselage_body = -1;
  int root_qpos = -1, root_dof = -1;
  FrameIds top, bottom;
  std::array<RotorIds, 6> rotor_ids{};
  std::array<RotorParams, 6> rotors{};  // nominal (before per-run scales)
  double rotor_inertia_kgm2 = 0.0;      // config key rotor_inertia
  int mocap_reference = -1;             // mocap id of body "reference" (prefixed), or -1

  const FrameIds& frame(int i) const { return i == 0 ? top : bottom; }
  static int frame_of_rotor(int rotor) { return rotor < 3 ? 0 : 1; }
};

// Reads and validates the bodies and hinges, and places the bound rotors (1-3 on the top
// frame, 4-6 on the bottom). On failure returns false and writes a message that names the
// MJCF element and attribute and the allowed range; never calls mju_error. The elements are
// those of plugin instance `instance`'s vehicle, under its attach prefix (instance_names.h;
// -1: unprefixed names).
bool read_vehicle_model(const mjModel* m, const RotorSet& rotors, VehicleModel* out, std::string* error,
                        int instance = -1);

// Nominal parameters for the controller, computed from the compiled model at zero tilt:
// total mass, composite inertia about the composite centre of mass, pivots and rotor
// positions, frame inertias, and the mean rotor coefficients. `scratch` is any mjData of m
// whose kinematics may be overwritten (the plugin passes the mjData it is initialising, so
// that init needs no second mjData); the overload without it makes and frees one.
control::VehicleParams controller_params_from_model(const mjModel* m, mjData* scratch, const VehicleModel& v);
control::VehicleParams controller_params_from_model(const mjModel* m, const VehicleModel& v);

}  // namespace dualhex::plugin
