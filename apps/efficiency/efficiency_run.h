// Issue 8: one task flown on one vehicle, with its electrical power and energy integrated
// from the thrusts applied at every physics step (control/power_model.h). The dual-frame
// vehicle flies through runner::Simulation (exactly what dualhex-sim flies), the rigid
// comparison vehicles through RigidSimulation; both read the same scenario file.
#pragma once

#include <string>
#include <vector>

#include "dualhex/controller/power_model.h"
#include "runner/scenario.h"

namespace dualhex::efficiency {

struct VehicleSpec {
  std::string id;          // dual_frame, fixed_tilt_20, fixed_tilt_30, coplanar
  std::string label;       // for tables and plots
  std::string scene;       // path relative to the source tree; empty: the scenario's model (dual-frame)
  double cant_deg = 0.0;
  bool dual_frame = false;
  bool fully_actuated = true;
};
const std::vector<VehicleSpec>& vehicles();

struct TaskSpec {
  std::string id;             // hover, circle, pitched_hover, level_translation, side_force
  std::string label;
  std::string scenario;       // path relative to the source tree
  bool needs_full_actuation;  // attitude held independently of the force (N/A for the coplanar hexacopter)
};
const std::vector<TaskSpec>& tasks();

struct FlightEnergy {
  std::string task, vehicle;
  bool diverged = false;
  std::string divergence;
  double window_s = 0.0;              // the measured window: settle time to end
  double mean_power_W = 0.0;          // electrical, mean over the window
  double energy_J = 0.0;              // electrical, over the window
  double energy_total_J = 0.0;        // electrical, whole run (take-off included)
  double endurance_min = 0.0;         // usable battery energy / mean power
  double thrust_ratio = 0.0;          // mean (sum of thrusts) / (m g) over the window
  double position_rms_m = 0.0, position_max_m = 0.0;   // after settle, against the reference
  double attitude_max_deg = 0.0;      // after settle, against the scenario's attitude reference
  double rotor_saturation_fraction = 0.0;  // fraction of steps with a rotor at a limit
};

// Flies sc on v (model: v.scene under source_dir, or the scenario's for the dual-frame).
// False and *error on bad input; a diverged flight is a result with diverged = true.
bool fly(const runner::Scenario& sc, const VehicleSpec& v, const control::PowerModel& pm,
         const std::string& source_dir, FlightEnergy* out, std::string* error);

}  // namespace dualhex::efficiency
