#include "dualhex/controller/power_model.h"

#include <cmath>

namespace dualhex::control {

double PowerModel::disc_area_m2() const { return M_PI * 0.25 * prop_diameter_m * prop_diameter_m; }

double PowerModel::usable_energy_J() const {
  return battery_capacity_Ah * 3600.0 * battery_voltage_V * usable_fraction;
}

double rotor_shaft_power_W(const PowerModel& pm, double thrust_N) {
  const double T = std::fmax(thrust_N, 0.0);
  return T * std::sqrt(T) / (pm.figure_of_merit * std::sqrt(2.0 * pm.air_density_kg_m3 * pm.disc_area_m2()));
}

double rotor_electrical_power_W(const PowerModel& pm, double thrust_N) {
  return rotor_shaft_power_W(pm, thrust_N) / (pm.eta_motor * pm.eta_esc);
}

double electrical_power_W(const PowerModel& pm, const double* thrust_N, int n) {
  double p = pm.avionics_W;
  for (int i = 0; i < n; ++i) p += rotor_electrical_power_W(pm, thrust_N[i]);
  return p;
}

double endurance_s(const PowerModel& pm, double mean_power_W) {
  return mean_power_W > 0.0 ? pm.usable_energy_J() / mean_power_W : 0.0;
}

}  // namespace dualhex::control
