#include "dualhex/physics/propulsion.h"

#include <algorithm>
#include <cmath>

namespace dualhex::physics {
namespace {
constexpr double kTwoPi = 2.0 * M_PI;
}

double prop_thrust_coefficient_Ns2(const PropConstants& p) {
  const double D2 = p.diameter_m * p.diameter_m;
  return p.C_T * p.air_density_kg_m3 * D2 * D2 / (kTwoPi * kTwoPi);
}

double prop_drag_ratio_m(const PropConstants& p) { return p.diameter_m * p.C_P / (kTwoPi * p.C_T); }

double MotorConstants::kv_rad_s_per_V() const { return kv_rpm_per_V * kTwoPi / 60.0; }
double MotorConstants::torque_constant_Nm_A() const { return 1.0 / kv_rad_s_per_V(); }
double MotorConstants::no_load_speed_rad_s() const {
  return kv_rad_s_per_V() * (no_load_voltage_V - resistance_ohm * no_load_current_A);
}

double motor_back_emf_V(const MotorConstants& m, double w) { return w / m.kv_rad_s_per_V(); }

double motor_loss_torque_Nm(const MotorConstants& m, double w) {
  return m.torque_constant_Nm_A() * m.no_load_current_A * w / m.no_load_speed_rad_s();
}

double motor_current_A(const MotorConstants& m, double v, double w) {
  return (v - motor_back_emf_V(m, w)) / m.resistance_ohm;
}

double motor_shaft_torque_Nm(const MotorConstants& m, double i, double w) {
  return m.torque_constant_Nm_A() * i - motor_loss_torque_Nm(m, w);
}

RotorOperatingPoint rotor_operating_point(const PropConstants& prop, const MotorConstants& motor, double thrust_N) {
  RotorOperatingPoint op;
  const double T = std::fmax(thrust_N, 0.0);
  op.omega_rad_s = std::sqrt(T / prop_thrust_coefficient_Ns2(prop));
  op.drag_torque_Nm = prop_drag_ratio_m(prop) * T;
  op.shaft_power_W = op.drag_torque_Nm * op.omega_rad_s;
  // Steady: K_t i = Q + tau_loss, v = e + R i.
  op.current_A = (op.drag_torque_Nm + motor_loss_torque_Nm(motor, op.omega_rad_s)) / motor.torque_constant_Nm_A();
  op.voltage_V = motor_back_emf_V(motor, op.omega_rad_s) + motor.resistance_ohm * op.current_A;
  op.electrical_power_W = op.voltage_V * op.current_A;
  return op;
}

double battery_open_circuit_V(const BatteryConstants& b, double soc) {
  const double x = std::clamp(soc, 0.0, 1.0) * 10.0;
  const int k = std::min(static_cast<int>(x), 9);
  const double f = x - k;
  return b.cells * (b.cell_ocv_V[k] + f * (b.cell_ocv_V[k + 1] - b.cell_ocv_V[k]));
}

double battery_terminal_V(const BatteryConstants& b, double soc, double power_W) {
  const double v_oc = battery_open_circuit_V(b, soc);
  const double disc = v_oc * v_oc - 4.0 * b.resistance_ohm * power_W;
  return disc > 0.0 ? 0.5 * (v_oc + std::sqrt(disc)) : 0.5 * v_oc;
}

double battery_energy_J(const BatteryConstants& b, double soc_from, double soc_to) {
  // v_oc is linear between the table's points: the trapezoid on each 10 % segment (clipped to
  // the range) is its exact integral.
  const double lo = std::clamp(std::min(soc_from, soc_to), 0.0, 1.0), hi = std::clamp(std::max(soc_from, soc_to), 0.0, 1.0);
  double sum = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double s0 = std::max(lo, k / 10.0), s1 = std::min(hi, (k + 1) / 10.0);
    if (s1 > s0) sum += 0.5 * (battery_open_circuit_V(b, s0) + battery_open_circuit_V(b, s1)) * (s1 - s0);
  }
  return (soc_from >= soc_to ? 1.0 : -1.0) * sum * b.capacity_Ah * 3600.0;
}

}  // namespace dualhex::physics
