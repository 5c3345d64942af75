// The sensor models' parameters by name, each with the unit it is written in, its allowed
// range and its conversion to SI: the one table behind the scenarios' <sensors><uwb .../> and
// <imu .../> attributes (apps/runner/scenario.cc) and the plugin's config keys
// (uwb.NAME, imu.fuselage.NAME, imu.top.NAME, imu.bottom.NAME).
#pragma once

#include <string>
#include <vector>

#include "dualhex/plugin/sensors.h"

namespace dualhex::plugin {

struct SensorField {
  enum class Group { kUwb, kImu };
  Group group;
  const char* name;  // the attribute ("gyro_noise") and the config key's last part
  double lo, hi;     // allowed range, in `unit`
  bool lo_open;      // (lo, hi] rather than [lo, hi]
  bool integer;      // whole numbers only
  const char* unit;  // as written in files ("deg/s/sqrt(Hz)")
  double to_si;      // SI value = written value * to_si
  // Writes the SI value into the UWB's (imu < 0) or IMU imu's parameters.
  void (*set)(SensorConfig& c, int imu, double si);
};

const std::vector<SensorField>& sensor_fields();

// "[0, 10] deg/s/sqrt(Hz)" / "(0, 1000] Hz", plus ", whole numbers" for integer fields.
std::string sensor_field_range(const SensorField& f);

}  // namespace dualhex::plugin
