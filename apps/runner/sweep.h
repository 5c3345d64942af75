// Sweeps: one base scenario flown many times with parameters varied over a grid or by
// seeded random sampling (format: scenarios/README.md, "Sweeps"). A sample is reproducible
// on its own: its values depend only on the sweep's seed and the sample's index.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "runner/scenario.h"

namespace dualhex::runner {

struct SweepParam {
  std::string name;            // e.g. "vehicle.mass_scale", "gain.body.kp_position.x"
  std::vector<double> values;  // grid mode
  double min = 0.0, max = 0.0; // random mode: uniform in [min, max]
};

struct Sweep {
  std::string name;
  std::string file;
  Scenario base;               // the scenario it varies (with its expectations)
  bool random = false;         // random sampling; otherwise the full grid
  unsigned long long seed = 1;
  int samples = 0;             // random mode
  bool base_imperfect = false; // start from the named imperfect vehicle instead of the nominal one
  std::vector<SweepParam> params;
};

// One run of a batch: a scenario (possibly a sweep sample) on a vehicle variant.
struct RunSpec {
  std::string name;       // unique in the batch; the output folder
  Scenario scenario;
  VehicleVariant variant = VehicleVariant::kNominal;
  unsigned long long seed = 0;           // sample seed (0: not a sweep sample)
  std::map<std::string, double> params;  // the sample's parameter values
};

bool load_sweep(const std::string& path, Sweep* out, std::string* error);

// The runs of a sweep, in a fixed order (grid: last parameter fastest).
bool expand_sweep(const Sweep& sweep, std::vector<RunSpec>* runs, std::string* error);

// Applies one parameter to a scenario (the names scenarios/README.md lists); false with
// *error naming the parameter and its range when unknown or out of range.
bool apply_sweep_param(Scenario& sc, const std::string& name, double value, std::string* error);

// The parameter names a sweep may vary, with their ranges.
std::vector<std::string> sweep_param_names();

// Deterministic sample values: splitmix64 of (seed, index, parameter) -> [0, 1).
double sweep_uniform(unsigned long long seed, int sample, int param);

}  // namespace dualhex::runner
