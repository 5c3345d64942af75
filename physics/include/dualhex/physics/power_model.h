// Rotor power and battery endurance (issues 8 and 13): what a set of rotor thrusts costs in
// electrical power, and how long the battery lasts at that power. Pure functions, no state.
//
// The model is the simulation's own propulsion (propulsion.h, data set propulsion_data.h), in
// its steady state: per rotor at thrust T,
//   w = sqrt(T / C_L),  Q = kappa T                 the prop (UIUC static C_T, C_P)
//   P_shaft = Q w                                   into the air
//   i = (Q + tau_loss(w)) / K_t,  v = w / K_v + R i  the motor
//   P_elec = v i = Q w + tau_loss(w) w + i^2 R      what the ESC delivers to the motor
// and P = sum_i P_elec,i + P_avionics. The ESC is lossless (propulsion_data.h), so P is also
// the battery's terminal power v_bat i_bat, the quantity the plugin integrates
// (PropulsionState::battery_power_W, battery_energy_J).
//
// The figure of merit and the motor efficiency are no longer inputs: they follow from the data
// (figure_of_merit(), motor_efficiency()).
//
// Endurance: the battery runs from soc_full (1.0) to soc_empty (0.2); the open-circuit energy
// of that charge, battery_energy_J(battery, 1.0, 0.2), less the pack's internal-resistance
// loss R_b I^2 over the flight, divided by the mean power. Approximation: I = P / v_mean with
// v_mean the terminal voltage at the mean open-circuit voltage of the window (constant current
// over the discharge); equivalently endurance = usable charge / I. Every constant, its source
// and its reason: docs/efficiency.md.
#pragma once

#include "dualhex/physics/propulsion.h"
#include "dualhex/physics/propulsion_data.h"

namespace dualhex::physics {

struct PowerModel {
  PropConstants prop = propulsion_data().prop;          // APC 4.2x4, UIUC static data
  MotorConstants motor = propulsion_data().motor;       // T-Motor F40-III 2400KV
  BatteryConstants battery = propulsion_data().battery; // 3S 1300 mAh LiPo
  double avionics_W = 0.0;  // constant load; 0: the same on every vehicle, left out
  // The usable window of the battery: 80 % of its charge (issue 8's choice, kept). Stopping
  // at soc 0.2 (3.725 V per cell at rest, 3.66 V under hover load, above the curve's knee)
  // keeps the pack's cycle life.
  double soc_full = 1.0;
  double soc_empty = 0.2;

  double air_density_kg_m3() const { return prop.air_density_kg_m3; }
  double prop_diameter_m() const { return prop.diameter_m; }
  double disc_area_m2() const;       // pi D^2 / 4
  double usable_fraction() const { return soc_full - soc_empty; }
  double usable_charge_C() const;    // capacity x usable fraction
  // Open-circuit energy (J) from soc_full to soc_empty: C integral v_oc dsoc.
  double open_circuit_energy_J() const;
  // Mean open-circuit voltage (V) over the window: open_circuit_energy_J / usable_charge_C.
  double mean_open_circuit_V() const;
  // Mean terminal voltage (V) at battery power P: the root of v = v_oc,mean - R_b P / v.
  double mean_terminal_V(double power_W) const;
  // The pack's internal loss (W) at battery power P: R_b I^2, I = P / mean_terminal_V(P).
  double internal_loss_W(double power_W) const;
  // Usable energy (J) delivered at the terminals at power P: open-circuit energy less the
  // internal loss over the flight, E_oc P / (P + R_b I^2).
  double usable_energy_J(double power_W) const;
};

// The steady operating point of one rotor at thrust T (speed, torque, current, voltage, power).
RotorOperatingPoint rotor_operating_point(const PowerModel& pm, double thrust_N);
// Shaft power (W) of one rotor at thrust T (N, negative treated as 0): Q w.
double rotor_shaft_power_W(const PowerModel& pm, double thrust_N);
// Electrical power (W) the ESC delivers to one rotor's motor at thrust T: Q w + copper + no-load.
double rotor_electrical_power_W(const PowerModel& pm, double thrust_N);
// Electrical power (W) of n rotors plus the avionics (the battery's terminal power).
double electrical_power_W(const PowerModel& pm, const double* thrust_N, int n);
// Figure of merit at thrust T (derived): ideal induced power T^1.5 / sqrt(2 rho A) over Q w.
double figure_of_merit(const PowerModel& pm, double thrust_N);
// Motor efficiency at thrust T (derived): shaft power over electrical power.
double motor_efficiency(const PowerModel& pm, double thrust_N);
// Endurance (s) at a mean battery power (W), soc_full to soc_empty; 0 for a non-positive power.
double endurance_s(const PowerModel& pm, double mean_power_W);

}  // namespace dualhex::physics
