// Rotor power and battery endurance (issue 8): what a set of rotor thrusts costs in
// electrical power, and how long a battery lasts at that power. Pure functions, no state.
//
//   P_shaft,i = T_i^1.5 / (FM sqrt(2 rho A))      momentum theory in hover, figure of merit FM
//   P_elec,i  = P_shaft,i / (eta_motor eta_esc)   motor and ESC losses
//   P_elec    = sum_i P_elec,i + P_avionics
//   endurance = usable battery energy / mean P_elec
//
// FM takes the profile (blade drag) power and the non-ideal induced power (tip losses,
// non-uniform inflow) together: FM = ideal induced power / actual shaft power. Every
// constant, its source and its reason: docs/efficiency.md.
#pragma once

namespace dualhex::control {

struct PowerModel {
  double air_density_kg_m3 = 1.225;   // ISA sea level, 15 C
  double prop_diameter_m = 0.1016;    // 4-inch prop (models/README.md)
  double figure_of_merit = 0.6;       // small (4-5 inch) props: 0.5-0.65 measured (docs/efficiency.md)
  double eta_motor = 0.80;            // brushless outrunner near its hover point (docs/efficiency.md)
  double eta_esc = 0.95;              // modern BLHeli_32 / AM32 class ESC
  double avionics_W = 0.0;            // constant load; 0: the same on every vehicle, left out
  // Battery: 3S LiPo 1300 mAh, the size a 0.8 kg 4-inch vehicle carries.
  double battery_capacity_Ah = 1.3;
  double battery_voltage_V = 11.1;    // nominal 3.7 V per cell
  double usable_fraction = 0.8;       // stop at ~3.5 V/cell under load, keep 20 % for cell life

  double disc_area_m2() const;
  double usable_energy_J() const;
};

// Shaft power (W) of one rotor at thrust T (N, negative treated as 0).
double rotor_shaft_power_W(const PowerModel& pm, double thrust_N);
// Electrical power (W) drawn from the battery by one rotor at thrust T.
double rotor_electrical_power_W(const PowerModel& pm, double thrust_N);
// Electrical power (W) of n rotors plus the avionics.
double electrical_power_W(const PowerModel& pm, const double* thrust_N, int n);
// Endurance (s) at a mean electrical power (W); 0 for a non-positive power.
double endurance_s(const PowerModel& pm, double mean_power_W);

}  // namespace dualhex::control
