#include "dualhex/physics/propulsion_data.h"

#include <cmath>

namespace dualhex::physics {

PropConstants apc_4_2x4_prop() {
  PropConstants p;
  p.diameter_m = 4.20 * 0.0254;
  double ct = 0.0, cp = 0.0;
  for (const PropTestRow& r : kApc42x4StaticPlateau) {
    ct += r.C_T;
    cp += r.C_P;
  }
  p.C_T = ct / kApc42x4StaticPlateau.size();
  p.C_P = cp / kApc42x4StaticPlateau.size();
  p.air_density_kg_m3 = 1.225;
  return p;
}

MotorConstants f40_iii_2400kv_motor() {
  MotorConstants m;
  m.kv_rpm_per_V = 2400.0;
  m.resistance_ohm = 0.042;
  m.no_load_current_A = 1.0;  // assumed (models/README.md)
  m.no_load_voltage_V = 10.0;
  m.current_limit_A = 45.0;  // the ESC's (propulsion_data.h)
  return m;
}

BatteryConstants lipo_3s_1300mah() {
  BatteryConstants b;
  b.cells = 3;
  b.capacity_Ah = 1.3;
  b.resistance_ohm = 3 * 0.00334;
  // Chen & Rincon-Mora (2006): v = -1.031 e^(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3.
  for (int k = 0; k <= 10; ++k) {
    const double s = k / 10.0;
    b.cell_ocv_V[k] = -1.031 * std::exp(-35.0 * s) + 3.685 + 0.2156 * s - 0.1178 * s * s + 0.3201 * s * s * s;
  }
  return b;
}

double PropulsionDataSet::omega_max_rad_s() const { return std::sqrt(kFullScaleThrustN / C_L()); }

const PropulsionDataSet& propulsion_data() {
  static const PropulsionDataSet data = [] {
    PropulsionDataSet d;
    d.prop = apc_4_2x4_prop();
    d.motor = f40_iii_2400kv_motor();
    d.battery = lipo_3s_1300mah();
    return d;
  }();
  return data;
}

}  // namespace dualhex::physics
