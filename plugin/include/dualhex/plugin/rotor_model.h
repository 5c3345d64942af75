// One rotor with its motor and ESC (pure functions; RotorSet calls them inside the step).
// The physics is physics/propulsion.h's: I_r dw/dt = K_t i - tau_loss(w) - Q(w), Q = kappa T.
//
// ESC (DShot, speed-governed: the command u in [0, 1] asks for w_ref = u w_max):
//   speed loop   i_req = K_p (w_ref - w) + x_I,  dx_I/dt = K_i (w_ref - w)
//                K_p = I_r / (K_t tau_esc): alone it closes the loop with time constant tau_esc;
//                K_i = K_p / (10 tau_esc) removes the steady error. The loop is second order,
//                not first: near hover (1600 -> 1650 rad/s, tau_esc 6 ms) its poles are at
//                6.4 ms and 56 ms, the prop's damping 2 kappa C_L w is 4.8 % of K_t K_p, and a
//                step reaches 63 % in 5.7 ms and then overshoots 3.3 % at 35 ms, while the
//                integrator takes up the prop's added torque (measured and matched to the
//                linear model: tests/plugin_test.cc, EscSpeedLoopStepMatchesItsLinearModel).
//   drive        the terminal voltage for that current, v = e + R i_req, bounded by what PWM
//                can give: 0 <= v <= v_bat (duty v / v_bat). The current then is (v - e) / R,
//                bounded by the ESC's current limit; with active braking (complementary PWM)
//                it may reverse down to -limit (the motor brakes and charges the battery);
//                without it the freewheeling diodes block reverse current: i >= 0, and the
//                rotor slows only by its own drag and losses.
//   x_I integrates only while the output is not saturated in the error's direction.
// Open loop (tau_esc = 0: a plain ESC without the speed loop): the duty is the command,
//   v = u v_bat, with the same current limit and braking rule.
#pragma once

#include "dualhex/physics/propulsion.h"

namespace dualhex::plugin {

// Every value comes from the instance's config; default_rotor_config() (rotor_set.h) has the
// data set's (physics/propulsion_data.h).
struct RotorParams {
  double C_L = 0.0;                   // N s^2, thrust T = C_L w^2
  double kappa_m = 0.0;               // m, Q = kappa T; signed drag torque along the axis is -spin Q
  double spin = 1.0;                  // +1: spins counter-clockwise seen from above (+z of its frame)
  double omega_max_rad_s = 0.0;       // the ESC's full-scale speed command (u = 1)
  physics::MotorConstants motor;      // Kv, R, I_0, current limit
  double inertia_kgm2 = 0.0;          // bell + prop, about the spin axis
  double prop_inertia_kgm2 = 0.0;     // the prop's share: gone with the prop
  double tau_esc_s = 0.006;           // speed loop time constant (0: open loop)
  bool active_braking = true;
};

// What is wrong with a rotor at this instant (a fault, from its start time on).
struct RotorCondition {
  double thrust_scale = 1.0;  // of C_L (imperfection x damaged prop); 0 without a prop
  bool prop_lost = false;     // no thrust, no drag, no prop inertia
  bool stalled = false;       // the rotor is locked: w = 0
  double inertia_scale = 1.0; // of the whole rotor's inertia (an imperfection)
};

// The spinning inertia about the rotor's axis at this instant: bell and prop, without the prop
// once it is lost, times the imperfection's scale. The ESC gains keep the nominal inertia.
double rotor_inertia_kgm2(const RotorParams& p, const RotorCondition& c);

struct EscGains {
  double kp_A_s_per_rad = 0.0;  // A per rad/s
  double ki_A_per_rad = 0.0;    // A per rad (per rad/s per s)
};
// The ESC's speed-loop gains, tuned for the nominal rotor; tau_scale multiplies tau_esc
// (the motor_tau_scale imperfection: an ESC loop slower or faster than nominal).
EscGains esc_gains(const RotorParams& p, double tau_scale);

// The drive of one rotor at this instant.
struct RotorDrive {
  double voltage_V = 0.0;          // terminal voltage the ESC applies (duty x battery)
  double current_A = 0.0;          // motor current
  double motor_torque_Nm = 0.0;    // shaft torque on the rotor, K_t i - tau_loss
  double drag_torque_Nm = 0.0;     // the prop's aerodynamic torque magnitude, kappa T
  double omega_dot_rad_s2 = 0.0;
  double battery_current_A = 0.0;  // what the ESC draws from the battery, v i / v_bat
  int saturation = 0;              // +1: wanted more than the voltage or current allows; -1: less
  bool current_limited = false;
};
// thrust_N: this instant's thrust (C_L w^2 with the condition's scale).
RotorDrive rotor_drive(const RotorParams& p, const EscGains& g, const RotorCondition& c, double omega_rad_s,
                       double omega_ref_rad_s, double esc_integral_A, double battery_V, double thrust_N);

// The next ESC integrator value after dt (conditional integration, bounded by the limit).
double esc_integral_next(const RotorParams& p, const EscGains& g, int saturation, double esc_integral_A,
                         double speed_error_rad_s, double dt_s);
// The integrator value of the steady state at speed w (the current that holds it).
double esc_integral_steady(const RotorParams& p, const RotorCondition& c, double omega_rad_s);

// Thrust (N) at speed w for scale s (C_L s w^2).
double rotor_thrust(const RotorParams& p, double omega_rad_s, double thrust_scale = 1.0);
// Drag torque about the rotor's axis (N m, signed, on the frame) at speed w.
double rotor_drag_torque(const RotorParams& p, double omega_rad_s, double thrust_scale = 1.0);

// DShot: the 11-bit command carries 2000 throttle steps (48..2047): u quantised to k / 1999.
double dshot_command(double u);
// Bidirectional DShot eRPM telemetry: the electrical period in microseconds as a 9-bit
// mantissa and 3-bit exponent, decoded back to mechanical rad/s; jitter_us is added to the
// period before encoding. Below the slowest encodable speed it reads 0.
double erpm_telemetry_rad_s(double omega_rad_s, int pole_pairs, double jitter_us);

}  // namespace dualhex::plugin
