// The vehicle as the plugin finds it in a compiled mjModel: ids and addresses of the bodies,
// joints, sites and actuators it relies on, each rotor's parameters, and the plugin's options.
// Physical parameters are read from the model (MuJoCo-native places where there is one),
// never from a second copy; plugin/README.md lists every field with its unit and range.
#pragma once

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/geometry.h"
#include "dualhex/plugin/rotor_model.h"

namespace dualhex::plugin {

struct FrameIds {
  int body = -1;
  int roll_joint = -1, pitch_joint = -1;
  int roll_qpos = -1, pitch_qpos = -1;
  int roll_dof = -1, pitch_dof = -1;
};

struct RotorIds {
  int actuator = -1;
  int site = -1;
  int act_adr = -1;  // index of the rotor speed in d->act
};

struct VehicleModel {
  int fuselage_body = -1;
  int root_qpos = -1, root_dof = -1;
  FrameIds top, bottom;
  std::array<RotorIds, 6> rotor_ids{};
  std::array<RotorParams, 6> rotors{};
  double rotor_inertia_kgm2 = 4e-6;  // custom numeric dualhex_rotor_inertia
  bool gyroscopic = true;            // custom numeric dualhex_gyroscopic (reaction torques of the spinning rotors)
  int mocap_reference = -1;          // mocap id of body "reference", or -1
  int userdata_needed = 0;           // doubles of d->userdata the plugin uses

  const FrameIds& frame(int i) const { return i == 0 ? top : bottom; }
  static int frame_of_rotor(int rotor) { return rotor < 3 ? 0 : 1; }
};

// Reads and validates. On failure returns false and writes a message that names the MJCF
// element and attribute and the allowed range; never calls mju_error.
bool read_vehicle_model(const mjModel* m, int userdata_needed, VehicleModel* out, std::string* error);

// The rotor parameters as they are in m now (after any perturbation of m).
RotorParams rotor_params_from_model(const mjModel* m, const RotorIds& ids);

// Nominal parameters for the controller, computed from the compiled model at zero tilt:
// total mass, composite inertia about the composite centre of mass, pivots and rotor
// positions, frame inertias, and the mean rotor coefficients.
control::VehicleParams controller_params_from_model(const mjModel* m, const VehicleModel& v);

}  // namespace dualhex::plugin
