// Body controller (paper section IV.A, eq. (9) applied per loop): two cascades.
//   position -> velocity -> acceleration   (P, then PID), output a desired force in B
//   attitude -> angular rate -> angular acceleration (P on SO(3), then PID), output a torque in B
// Feedforward of the reference velocity, acceleration, body rate and angular acceleration.
#pragma once

#include "dualhex/controller/geometry.h"
#include "dualhex/controller/pid.h"

namespace dualhex::control {

struct BodyGains {
  Vec3 kp_position{3.0, 3.0, 3.0};   // 1/s: velocity command per metre of error
  double max_speed_xy_m_s = 2.0;     // m/s, limit of the position loop's correction
  double max_speed_z_m_s = 1.2;      // m/s
  // 1/s, 1/s^2 -> m/s^2. ki 16 (was 8): with kp_position 3 the cascade's slowest closed-loop
  // pole, a real root of s^3 + kv s^2 + (kv kp + ki) s + ki kp, moves from -0.95/s to about
  // -1.5/s: a 0.5 m reference step is within 1.9 mm after 3 s (5.5 mm with 8), and the paper
  // circle's RMS falls from 0.30 to 0.20 mm (MuJoCo 4.0.1; every scenario still passes).
  PidGains velocity_xy{8.0, 16.0, 0.0, 30.0, 3.0, 6.0};
  PidGains velocity_z{6.0, 6.0, 0.0, 30.0, 4.0, 8.0};
  Vec3 kp_attitude{6.0, 6.0, 4.0};   // 1/s: rate command per radian of error
  double max_rate_rad_s = 3.0;       // rad/s
  PidGains rate_xy{16.0, 20.0, 0.0, 60.0, 20.0, 60.0};   // 1/s -> rad/s^2
  PidGains rate_z{10.0, 8.0, 0.0, 60.0, 10.0, 30.0};
  double max_attitude_ref_rad = 0.2617993877991494;      // 15 deg: what 20 deg frames can hold
};

struct BodyState {
  PidState velocity[3];
  PidState rate[3];
};

// A sample of the reference the planner gives (all in W, Euler angles ZYX).
struct ReferenceSample {
  Vec3 p_W = Vec3::Zero();       // m
  Vec3 v_W = Vec3::Zero();       // m/s
  Vec3 a_W = Vec3::Zero();       // m/s^2
  Vec3 euler_rad = Vec3::Zero();       // roll, pitch, yaw
  Vec3 euler_rate_rad_s = Vec3::Zero();
  Vec3 euler_acc_rad_s2 = Vec3::Zero();
};

// Reference attitude after clamping roll and pitch to the feasible envelope; returns
// whether it clamped (a saturation the summary reports).
bool clamp_attitude_reference(const BodyGains& g, Vec3& euler_rad);

// Body rates and angular acceleration of a Z-Y-X Euler trajectory, in the rotating body
// of that trajectory (the standard kinematic map w = E(euler) euler_dot).
Vec3 body_rate_from_euler_rates(const Vec3& euler_rad, const Vec3& euler_rate_rad_s);
// Its inverse: the Euler angle rates of a body rate (singular at pitch +-90 deg, far outside
// the attitude envelope).
Vec3 euler_rates_from_body_rate(const Vec3& euler_rad, const Vec3& w_B);

// Attitude error on SO(3), reference minus measured, as a rotation vector in B:
// the rotation that takes R_WB to R_WB_ref, expressed in B (shortest way round).
Vec3 attitude_error_B(const Mat3& R_WB, const Mat3& R_WB_ref);

// Position cascade: returns the commanded acceleration in W (m/s^2, gravity not included).
// freeze_xy / freeze_z stop the velocity integrators while the allocation saturates.
Vec3 position_loop(const BodyGains& g, BodyState& s, const ReferenceSample& ref, const Vec3& p_W,
                   const Vec3& v_W, double dt_s, bool freeze_xy, bool freeze_z);

// Attitude cascade: returns the commanded angular acceleration of B, in B (rad/s^2).
Vec3 attitude_loop(const BodyGains& g, BodyState& s, const Mat3& R_WB_ref, const Vec3& w_ref_B,
                   const Vec3& alpha_ff_B, const Mat3& R_WB, const Vec3& w_B, double dt_s, bool freeze);

// Desired force in B that produces a_W (m/s^2) against gravity: f_B = m R_WB^T (a_W + g e3)
// (paper eq. (8) solved for the thrust).
Vec3 desired_force_B(const VehicleParams& p, const Mat3& R_WB, const Vec3& a_W);

// Desired torque in B from the angular acceleration (paper eq. (6) solved for M):
// M = J_thrust alpha + w x J w, where J_thrust leaves out the frames' own roll/pitch inertia,
// which the frame loops accelerate with their own rotors.
Vec3 desired_torque_B(const VehicleParams& p, const Vec3& w_B, const Vec3& alpha_B);

}  // namespace dualhex::control
