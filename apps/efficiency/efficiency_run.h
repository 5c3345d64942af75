// Issues 8 and 13: one task flown on one vehicle, with its electrical power and energy. Two
// powers, both integrated at every physics step over the same window:
//   simulated  the battery's terminal power v_bat i_bat that the plugin's ESCs draw
//              (plugin::PropulsionState::battery_power_W; its integral battery_energy_J):
//              the motors' copper and no-load losses, the prop's Q w, and the ESC speed
//              loops' transients (rotor spin-up and braking) included; the pack's internal
//              loss R_b i_bat^2 is not in it (it is reported apart, and the endurance counts it);
//   model      physics/power_model.h from the thrusts applied at that step: the same motor
//              and prop in their steady state, rotor by rotor.
// The dual-frame vehicle flies through runner::Simulation (exactly what dualhex-sim flies),
// the rigid comparison vehicles through RigidSimulation; both read the same scenario file.
#pragma once

#include <string>
#include <vector>

#include "dualhex/physics/power_model.h"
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
  // Simulated: battery terminal power v_bat i_bat (what the ESCs draw), the reported power.
  double mean_power_W = 0.0;          // mean over the window
  double energy_J = 0.0;              // over the window (difference of battery_energy_J)
  double energy_total_J = 0.0;        // whole run (take-off included)
  double endurance_min = 0.0;         // power_model.h's endurance at mean_power_W (soc 1 to 0.2)
  double battery_loss_W = 0.0;        // mean R_b i_bat^2 over the window (inside the pack, not in mean_power_W)
  double battery_soc_end = 0.0;       // state of charge at the end of the run
  double battery_min_V = 0.0;         // lowest terminal voltage over the window
  double peak_motor_current_A = 0.0;  // over the window, any rotor
  // Model: power_model.h from the applied thrusts, over the same window.
  double model_power_W = 0.0;
  double model_energy_J = 0.0;
  double model_endurance_min = 0.0;
  double power_agreement_pct = 0.0;   // 100 (simulated - model) / model
  double thrust_ratio = 0.0;          // mean (sum of thrusts) / (m g) over the window
  double position_rms_m = 0.0, position_max_m = 0.0;   // after settle, against the reference
  double attitude_max_deg = 0.0;      // after settle, against the scenario's attitude reference
  double rotor_saturation_fraction = 0.0;  // fraction of steps with a rotor at a limit
};

// Flies sc on v (model: v.scene under source_dir, or the scenario's for the dual-frame).
// False and *error on bad input; a diverged flight is a result with diverged = true.
bool fly(const runner::Scenario& sc, const VehicleSpec& v, const physics::PowerModel& pm,
         const std::string& source_dir, FlightEnergy* out, std::string* error);

}  // namespace dualhex::efficiency
