#include "dualhex/physics/power_model.h"

#include <cmath>

namespace dualhex::physics {

double PowerModel::disc_area_m2() const { return M_PI * 0.25 * prop.diameter_m * prop.diameter_m; }

double PowerModel::usable_charge_C() const { return battery.capacity_Ah * 3600.0 * usable_fraction(); }

double PowerModel::open_circuit_energy_J() const { return battery_energy_J(battery, soc_full, soc_empty); }

double PowerModel::mean_open_circuit_V() const { return open_circuit_energy_J() / usable_charge_C(); }

double PowerModel::mean_terminal_V(double power_W) const {
  const double v_oc = mean_open_circuit_V();
  const double disc = v_oc * v_oc - 4.0 * battery.resistance_ohm * power_W;
  return disc > 0.0 ? 0.5 * (v_oc + std::sqrt(disc)) : 0.5 * v_oc;
}

double PowerModel::internal_loss_W(double power_W) const {
  const double I = power_W / mean_terminal_V(power_W);
  return battery.resistance_ohm * I * I;
}

double PowerModel::usable_energy_J(double power_W) const {
  if (power_W <= 0.0) return open_circuit_energy_J();
  return open_circuit_energy_J() * power_W / (power_W + internal_loss_W(power_W));
}

RotorOperatingPoint rotor_operating_point(const PowerModel& pm, double thrust_N) {
  return rotor_operating_point(pm.prop, pm.motor, thrust_N);
}

double rotor_shaft_power_W(const PowerModel& pm, double thrust_N) {
  return rotor_operating_point(pm, thrust_N).shaft_power_W;
}

double rotor_electrical_power_W(const PowerModel& pm, double thrust_N) {
  return rotor_operating_point(pm, thrust_N).electrical_power_W;
}

double electrical_power_W(const PowerModel& pm, const double* thrust_N, int n) {
  double p = pm.avionics_W;
  for (int i = 0; i < n; ++i) p += rotor_electrical_power_W(pm, thrust_N[i]);
  return p;
}

double figure_of_merit(const PowerModel& pm, double thrust_N) {
  const double T = std::fmax(thrust_N, 0.0);
  const double shaft = rotor_shaft_power_W(pm, T);
  if (shaft <= 0.0) return 0.0;
  return T * std::sqrt(T) / std::sqrt(2.0 * pm.air_density_kg_m3() * pm.disc_area_m2()) / shaft;
}

double motor_efficiency(const PowerModel& pm, double thrust_N) {
  const RotorOperatingPoint op = rotor_operating_point(pm, thrust_N);
  return op.electrical_power_W > 0.0 ? op.shaft_power_W / op.electrical_power_W : 0.0;
}

double endurance_s(const PowerModel& pm, double mean_power_W) {
  return mean_power_W > 0.0 ? pm.usable_energy_J(mean_power_W) / mean_power_W : 0.0;
}

}  // namespace dualhex::physics
