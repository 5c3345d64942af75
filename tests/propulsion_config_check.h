// Checks that a plugin instance's propulsion config keys are the data set's values
// (physics/propulsion_data.h), so that no MJCF drifts from the cited source.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dualhex/physics/propulsion_data.h"

namespace dualhex::test {

inline void ExpectPropulsionConfigIsTheDataSet(const mjModel* m, int instance) {
  const physics::PropulsionDataSet& data = physics::propulsion_data();
  auto text = [&](const char* key) {
    const char* v = mj_getPluginConfig(m, instance, key);
    EXPECT_TRUE(v && *v) << "config key " << key << " is not written out";
    return std::string(v ? v : "");
  };
  auto number = [&](const char* key) { return std::strtod(text(key).c_str(), nullptr); };
  // 1e-15 relative: values written with 16-17 digits; 1e-6 V for the OCV table (6 decimals).
  auto near = [&](const char* key, double want) { EXPECT_NEAR(number(key), want, 1e-15 * std::fabs(want)) << key; };
  near("thrust_coefficient", data.C_L());
  near("omega_max", data.omega_max_rad_s());
  near("rotor_inertia", data.rotor_inertia_kgm2());
  near("prop_inertia", data.prop_inertia_kgm2);
  near("motor_kv", data.motor.kv_rpm_per_V);
  near("motor_resistance", data.motor.resistance_ohm);
  near("motor_no_load_current", data.motor.no_load_current_A);
  near("motor_no_load_voltage", data.motor.no_load_voltage_V);
  near("current_limit", data.esc_current_limit_A);
  near("motor_pole_pairs", data.motor_pole_pairs);
  near("battery_cells", data.battery.cells);
  near("battery_capacity", data.battery.capacity_Ah);
  near("battery_resistance", data.battery.resistance_ohm);
  EXPECT_EQ(text("active_braking"), data.esc_active_braking ? "true" : "false");
  std::istringstream ocv(text("battery_cell_ocv"));
  for (double want : data.battery.cell_ocv_V) {
    double v = -1.0;
    ocv >> v;
    EXPECT_NEAR(v, want, 1e-6) << "battery_cell_ocv";
  }
  EXPECT_DOUBLE_EQ(number("tau_esc"), 0.006);
  EXPECT_EQ(text("gyroscopic"), "true");
}

}  // namespace dualhex::test
