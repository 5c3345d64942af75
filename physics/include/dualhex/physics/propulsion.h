// The propulsion physics of one rotor and the battery (issue 13): a propeller, a brushless
// motor and a LiPo pack, as pure functions of their constants. The plugin's rotors
// (plugin/rotor_model.h), the power model (power_model.h) and the tests all use these, so the
// thrust, the drag torque, the current and the power the simulation dissipates come from one
// set of equations and one data set (propulsion_data.h, sources in models/README.md).
//
// Prop (static, hover): thrust T = C_T rho n^2 D^4 and power P = C_P rho n^3 D^5 with n in
// rev/s. With w = 2 pi n (rad/s):
//   T = C_L w^2,   C_L = C_T rho D^4 / (4 pi^2)
//   Q = P / w = kappa T,   kappa = D C_P / (2 pi C_T)     (drag torque, N m)
// Motor (brushless DC, trapezoidal drive, line-to-line constants; the winding's electrical
// time constant L/R, ~0.1 ms, is far below the 1 ms step, so the current is algebraic):
//   e = w / K_v (back EMF, K_v in rad/s per V),   i = (v - e) / R,   tau = K_t i - tau_loss(w)
//   K_t = 1 / K_v (N m/A),   tau_loss = K_t I_0 w / w_0 (the no-load current I_0 measured at
//   speed w_0, taken as proportional to speed: iron and bearing losses, zero at rest).
//   Rotor: I_r dw/dt = tau - Q(w).
// Battery: n cells in series, open-circuit voltage against state of charge (a table per
// cell), internal resistance R_b: v_bat = v_oc(soc) - R_b i_bat, d soc/dt = -i_bat / C.
#pragma once

#include <array>

namespace dualhex::physics {

struct PropConstants {
  double diameter_m = 0.0;
  double C_T = 0.0;            // static thrust coefficient, T / (rho n^2 D^4)
  double C_P = 0.0;            // static power coefficient, P / (rho n^3 D^5)
  double air_density_kg_m3 = 1.225;  // ISA sea level, 15 C
};
// C_L = C_T rho D^4 / (4 pi^2), N s^2 (thrust T = C_L w^2, w in rad/s).
double prop_thrust_coefficient_Ns2(const PropConstants& p);
// kappa = D C_P / (2 pi C_T), m (drag torque Q = kappa T).
double prop_drag_ratio_m(const PropConstants& p);

struct MotorConstants {
  double kv_rpm_per_V = 0.0;          // speed constant, rpm per volt (datasheet)
  double resistance_ohm = 0.0;        // winding, line to line, plus the ESC's on-resistance
  double no_load_current_A = 0.0;     // I_0 at no_load_voltage_V
  double no_load_voltage_V = 0.0;
  double current_limit_A = 0.0;       // the ESC's limit on the motor current (both signs when braking)
  double kv_rad_s_per_V() const;      // K_v in SI
  double torque_constant_Nm_A() const;  // K_t = 1 / K_v
  double no_load_speed_rad_s() const;   // w_0 = K_v (V_0 - R I_0), where I_0 is measured
};
// Back EMF (V) at speed w.
double motor_back_emf_V(const MotorConstants& m, double omega_rad_s);
// Loss torque (N m) at speed w: K_t I_0 w / w_0 (no-load current, proportional to speed).
double motor_loss_torque_Nm(const MotorConstants& m, double omega_rad_s);
// Current (A) at terminal voltage v and speed w, before any limit: (v - e) / R.
double motor_current_A(const MotorConstants& m, double voltage_V, double omega_rad_s);
// Shaft torque (N m) on the rotor at current i and speed w: K_t i - tau_loss(w).
double motor_shaft_torque_Nm(const MotorConstants& m, double current_A, double omega_rad_s);

// The steady operating point of a rotor making thrust T: speed, drag torque, current,
// terminal voltage and electrical power (what the motor draws from the ESC).
struct RotorOperatingPoint {
  double omega_rad_s = 0.0;
  double drag_torque_Nm = 0.0;
  double shaft_power_W = 0.0;     // Q w, into the air
  double current_A = 0.0;
  double voltage_V = 0.0;
  double electrical_power_W = 0.0;  // v i = shaft + copper (i^2 R) + no-load losses
};
RotorOperatingPoint rotor_operating_point(const PropConstants& prop, const MotorConstants& motor, double thrust_N);

struct BatteryConstants {
  int cells = 0;                      // in series
  double capacity_Ah = 0.0;
  double resistance_ohm = 0.0;        // the pack's, under load
  // Open-circuit voltage of one cell at soc = 0, 0.1, ..., 1 (linear in between).
  std::array<double, 11> cell_ocv_V{};
};
// Open-circuit voltage (V) of the pack at state of charge soc (clamped to [0, 1]).
double battery_open_circuit_V(const BatteryConstants& b, double soc);
// Terminal voltage (V) when the pack delivers power P (W; negative: charging) at soc:
// the root of v = v_oc - R_b P / v nearer v_oc, v = (v_oc + sqrt(v_oc^2 - 4 R_b P)) / 2.
// Beyond the pack's maximum power (v_oc^2 / 4 R_b) it returns v_oc / 2.
double battery_terminal_V(const BatteryConstants& b, double soc, double power_W);
// Energy (J) between two states of charge (each clamped to [0, 1]), at the open-circuit
// voltage: C integral v_oc dsoc, positive from a higher to a lower charge.
double battery_energy_J(const BatteryConstants& b, double soc_from, double soc_to);

}  // namespace dualhex::physics
