// A scenario: what to fly, on which vehicle, with which controller settings, and what
// counts as a pass. Read from an XML file (scenarios/README.md documents the format).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualhex/controller/settings_fields.h"
#include "dualhex/controller/controller.h"
#include "dualhex/controller/reference.h"
#include "dualhex/controller/estimator.h"
#include "dualhex/plugin/imperfections.h"
#include "dualhex/plugin/rotor_set.h"
#include "dualhex/physics/wind.h"
#include "dualhex/plugin/sensors.h"

namespace dualhex::runner {

// An external push, applied through xfrc_applied on the fuselage at its centre of mass.
struct Push {
  double t_start_s = 0.0;
  double duration_s = 0.0;
  control::Vec3 force_W_N = control::Vec3::Zero();
  control::Vec3 torque_W_Nm = control::Vec3::Zero();
};

// A rotor fault, from t_start_s on (plugin::RotorFaultKind, plugin/rotor_set.h):
//   kThrust    the rotor makes thrust_scale of its thrust and drag (a damaged prop; 0 leaves
//              the bare motor spinning with its prop's inertia);
//   kPropLoss  the prop is gone: no thrust, no drag, and the prop's share of the inertia
//              (and of the gyroscopic term) goes with it;
//   kStall     the motor is locked: the rotor stops and stays at w = 0.
struct RotorFault {
  int rotor = 1;             // 1..6, the paper's numbering
  double t_start_s = 0.0;
  plugin::RotorFaultKind kind = plugin::RotorFaultKind::kThrust;
  double thrust_scale = 0.0;  // kThrust only
};

// The file names of the fault kinds, indexed by RotorFaultKind.
inline constexpr const char* kFaultTypeNames[] = {"thrust", "prop_loss", "stall"};

// <battery>: the pack's state of charge at the start and the one that ends the flight (the
// usable fraction is initial_soc - end_soc). Without initial_soc the plugin's config value
// (battery_soc, 1 by default) stands.
struct BatterySettings {
  std::optional<double> initial_soc;  // (0, 1]
  double end_soc = 0.0;               // [0, initial_soc): 0 flies the pack empty
};

// <wind>, <gust> and <aerodynamics>: what the file says of the air; what it leaves out stays
// the plugin's config (models/dualhex.xml: every effect on, calm air).
struct AirSettings {
  std::optional<bool> interference, rotor_drag, inflow, ground_effect, airframe_drag;
  std::optional<physics::WindSettings> wind;  // <wind>, with every <gust> (calm if only gusts)
};

// One pass/fail criterion: metric <= max (or >= min), with a separate limit for the
// imperfect vehicle where the file gives one.
struct Expectation {
  std::string metric;            // a key of the summary's "metrics"
  std::optional<double> max;     // nominal vehicle
  std::optional<double> min;
  std::optional<double> max_imperfect;  // imperfect vehicle; falls back to max
  std::optional<double> min_imperfect;
  int line = 0;                  // line in the scenario file (for messages)
};

// kSwept: a sweep sample; its imperfections are the sample's parameters.
enum class VehicleVariant { kNominal, kImperfect, kSwept };

struct Scenario {
  std::string name;               // <scenario name="...">
  std::string file;               // path of the scenario file as given
  std::string model_path;         // resolved: relative paths are relative to the scenario file
  double duration_s = 10.0;
  double timestep_s = 0.001;      // overrides the model's option timestep
  double trace_rate_hz = 100.0;   // rows of trace.csv per simulated second
  double settle_time_s = 0.0;     // metrics start after this time
  std::string description;

  // Initial state: composite centre of mass position (m) and fuselage attitude (deg in the
  // file, rad here); on_ground places the feet on the floor below that x, y.
  control::Vec3 initial_position_W = control::Vec3(0.0, 0.0, 1.0);
  control::Vec3 initial_euler_rad = control::Vec3::Zero();
  control::Vec3 initial_velocity_W = control::Vec3::Zero();
  bool start_on_ground = false;
  bool start_rotors_at_hover = true;  // rotor speeds at hover for an airborne start

  control::ReferenceSpec reference;
  control::ControllerSettings controller;  // defaults, then the file's overrides
  std::map<std::string, double> gain_overrides;  // as written, for the summary
  // Config keys of the model's dualhex.vehicle instance set before it is compiled
  // (dualhex-sim run --config KEY=VALUE; plugin/README.md lists the keys). The plugin checks
  // them when the model compiles, with its own message and allowed range.
  std::map<std::string, std::string> plugin_config;

  VehicleVariant variant = VehicleVariant::kNominal;  // the command line may override
  plugin::Imperfections imperfections;                // used when variant is kImperfect

  // <sensors>: ideal (truth) or modelled sensors and the estimator (plugin/sensors.h,
  // controller/estimator.h); the sensors' parameters default to the datasheets'.
  plugin::SensorConfig sensors;
  control::EstimatorSettings estimator;

  std::vector<Push> pushes;
  std::vector<RotorFault> faults;
  BatterySettings battery;
  AirSettings air;
  std::vector<Expectation> expectations;
};

// Reads a scenario file. On any error (missing or unreadable file, malformed XML, unknown
// element or attribute, wrong type, NaN/inf, out-of-range value) returns false and sets
// *error to "FILE:LINE: FIELD: what is wrong; allowed: RANGE".
bool load_scenario(const std::string& path, Scenario* out, std::string* error);

// The same for a scenario held in memory (load_scenario reads the file and calls this):
// name stands for the file in messages, and relative model paths are resolved from its
// directory. Same checks, same messages. Used by the fuzzer (tests/fuzz/).
bool load_scenario_text(const std::string& text, const std::string& name, Scenario* out, std::string* error);

// The names load_scenario accepts as controller gain overrides (e.g. "body.kp_position.x"),
// each with its allowed range: the controller's table (controller/settings_fields.h).
using control::GainField;
using control::gain_fields;
// "NAME=VALUE" (dualhex-sim run --gain): sets that gain in sc after the file's, checked as a
// <gain> is (the name, a finite number in the gain's range, whole where it must be). False and
// *error saying what is allowed otherwise.
bool override_gain(const std::string& name_eq_value, Scenario* sc, std::string* error);
using control::set_gain;
// "KEY=VALUE" (dualhex-sim run --config): a plugin config key for sc's model. Only the form is
// checked here (a non-empty key of letters, digits, '.' and '_'); the key and value are the
// plugin's to check when Simulation::create compiles the model.
bool override_plugin_config(const std::string& key_eq_value, Scenario* sc, std::string* error);

}  // namespace dualhex::runner
