// The tunable numbers of ControllerSettings by name ("body.kp_position.x", ...), each with
// its unit and allowed range: the one table behind the scenarios' <gain> overrides, sweeps,
// `dualhex-sim gains` and the plugin's config keys. Building the table allocates (once, at
// first use); the controller's step never touches it.
#pragma once

#include <string>
#include <vector>

#include "dualhex/controller/controller.h"

namespace dualhex::control {

struct GainField {
  std::string name;
  double min, max;
  std::string unit;
  bool min_exclusive = false;  // the range is (min, max] rather than [min, max]
  bool integer = false;        // whole numbers only (0/1 for the on/off switches)
};

const std::vector<GainField>& gain_fields();
const GainField* find_gain_field(const std::string& name);  // null if unknown
// Sets a gain by name; false if the name is unknown. The value is not range-checked here.
bool set_gain(ControllerSettings& s, const std::string& name, double value);

}  // namespace dualhex::control
