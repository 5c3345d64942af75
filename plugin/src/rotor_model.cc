#include "dualhex/plugin/rotor_model.h"

#include <algorithm>
#include <cmath>

namespace dualhex::plugin {

EscGains esc_gains(const RotorParams& p, double tau_scale) {
  const double tau = p.tau_esc_s * tau_scale;
  EscGains g;
  if (tau <= 0.0) return g;  // open loop: no speed loop
  g.kp_A_s_per_rad = p.inertia_kgm2 / (p.motor.torque_constant_Nm_A() * tau);
  g.ki_A_per_rad = g.kp_A_s_per_rad / (10.0 * tau);
  return g;
}

RotorDrive rotor_drive(const RotorParams& p, const EscGains& g, const RotorCondition& c, double w, double w_ref,
                       double x_I, double v_bat, double thrust_N) {
  const physics::MotorConstants& m = p.motor;
  RotorDrive r;
  const double e = physics::motor_back_emf_V(m, w);
  // Speed loop: the voltage for the current it asks; open loop (tau_esc 0): duty = command.
  const double v_req = p.tau_esc_s > 0.0 ? e + m.resistance_ohm * (g.kp_A_s_per_rad * (w_ref - w) + x_I)
                                         : w_ref / p.omega_max_rad_s * v_bat;
  double v = std::clamp(v_req, 0.0, std::fmax(v_bat, 0.0));
  double i = physics::motor_current_A(m, v, w);
  if (i < 0.0 && !p.active_braking) {
    i = 0.0;  // the freewheeling diodes block reverse current: the winding floats at e
    v = e;
  } else if (std::fabs(i) > m.current_limit_A) {
    i = std::clamp(i, -m.current_limit_A, m.current_limit_A);
    v = e + m.resistance_ohm * i;  // the limiter lowers (or raises) the duty to hold the current
    r.current_limited = true;
  }
  r.saturation = v_req > v + 1e-12 ? 1 : (v_req < v - 1e-12 ? -1 : 0);
  r.voltage_V = v;
  r.current_A = i;
  r.battery_current_A = v_bat > 0.0 ? v * i / v_bat : 0.0;
  r.motor_torque_Nm = physics::motor_shaft_torque_Nm(m, i, w);
  if (c.stalled) return r;  // locked: the torque does not turn it (omega_dot 0)
  r.drag_torque_Nm = p.kappa_m * thrust_N;
  r.omega_dot_rad_s2 = (r.motor_torque_Nm - r.drag_torque_Nm) / rotor_inertia_kgm2(p, c);
  return r;
}

double esc_integral_next(const RotorParams& p, const EscGains& g, int saturation, double x_I, double err, double dt) {
  if (saturation != 0 && (err > 0.0) == (saturation > 0)) return x_I;  // anti-windup
  const double limit = p.motor.current_limit_A;
  return std::clamp(x_I + g.ki_A_per_rad * err * dt, -limit, limit);
}

double esc_integral_steady(const RotorParams& p, const RotorCondition& c, double w) {
  if (c.stalled) return 0.0;
  const double drag = c.prop_lost ? 0.0 : p.kappa_m * rotor_thrust(p, w, c.thrust_scale);
  return (drag + physics::motor_loss_torque_Nm(p.motor, w)) / p.motor.torque_constant_Nm_A();
}

double rotor_inertia_kgm2(const RotorParams& p, const RotorCondition& c) {
  return (c.prop_lost ? p.inertia_kgm2 - p.prop_inertia_kgm2 : p.inertia_kgm2) * c.inertia_scale;
}

double rotor_thrust(const RotorParams& p, double w, double s) { return s * p.C_L * w * w; }

double rotor_drag_torque(const RotorParams& p, double w, double s) { return -p.spin * p.kappa_m * rotor_thrust(p, w, s); }

double dshot_command(double u) { return std::round(std::clamp(u, 0.0, 1.0) * 1999.0) / 1999.0; }

double erpm_telemetry_rad_s(double w, int pole_pairs, double jitter_us) {
  // Electrical period in microseconds: one electrical revolution per 1/pole_pairs mechanical.
  if (w <= 0.0) return 0.0;
  const double period_us = 2.0 * M_PI * 1e6 / (w * pole_pairs) + jitter_us;
  constexpr double kMaxPeriodUs = 511.0 * 128.0;  // mantissa 511, exponent 7
  if (!(period_us > 0.0) || period_us >= kMaxPeriodUs) return 0.0;
  int shift = 0;
  while (std::round(period_us / (1 << shift)) > 511.0) ++shift;
  const double decoded_us = std::round(period_us / (1 << shift)) * (1 << shift);
  return 2.0 * M_PI * 1e6 / (decoded_us * pole_pairs);
}

}  // namespace dualhex::plugin
