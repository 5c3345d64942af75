// Rotor and ESC model, one rotor (pure functions; the MuJoCo callbacks call these).
//
// ESC map: the command u in [0, 1] (the paper's PWM, normalised: 1000-2000 us -> 0-1) asks
// for the rotor speed w_cmd = u * w_max (an RPM-governed ESC; linear in speed).
// Motor: first order with separate spin-up and spin-down time constants (open loop):
//   dw/dt = (w_cmd - w) / tau_up   (w_cmd > w),   (w_cmd - w) / tau_down   (otherwise).
// Closed speed loop (tau_cl > 0: ESC with RPM telemetry running its own speed PI): the ESC
// drives toward w_cmd with the faster time constant tau_cl, but it cannot beat the motor:
// spin-up is at most what full throttle gives, (w_max - w)/tau_up, and spin-down at most
// what coasting at zero throttle gives, (0 - w)/tau_down (no active braking).
#pragma once

namespace dualhex::plugin {

struct RotorParams {
  double C_L = 3.846153846e-7;   // N s^2, thrust f = C_L w^2
  double kappa_m = 0.016;        // m, C_T / C_L; signed drag torque along the rotor axis is -spin*kappa*f
  double spin = 1.0;             // +1: spins counter-clockwise seen from above (+z of its frame)
  double tau_up_s = 0.020;
  double tau_down_s = 0.030;
  double tau_closed_loop_s = 0.006;  // 0: open loop
  double omega_max_rad_s = 2600.0;
};

// dw/dt (rad/s^2) for rotor speed w (rad/s) and command u (clamped to [0, 1]).
double rotor_acceleration(const RotorParams& p, double omega_rad_s, double u);

// Thrust (N) and drag torque about the rotor's axis (N m, signed) at speed w.
double rotor_thrust(const RotorParams& p, double omega_rad_s);
double rotor_drag_torque(const RotorParams& p, double omega_rad_s);

}  // namespace dualhex::plugin
