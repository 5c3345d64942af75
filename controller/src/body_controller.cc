#include "dualhex/controller/body_controller.h"

#include <cmath>

#include <Eigen/Geometry>

namespace dualhex::control {
namespace {
double clampd(double v, double lim) { return std::fmax(-lim, std::fmin(lim, v)); }
}  // namespace

bool clamp_attitude_reference(const BodyGains& g, Vec3& euler_rad) {
  bool clamped = false;
  for (int i = 0; i < 2; ++i) {
    const double c = clampd(euler_rad[i], g.max_attitude_ref_rad);
    clamped = clamped || c != euler_rad[i];
    euler_rad[i] = c;
  }
  return clamped;
}

Vec3 body_rate_from_euler_rates(const Vec3& e, const Vec3& de) {
  // w_B = [droll, 0, 0] + Rx^T [0, dpitch, 0] + (Ry Rx)^T [0, 0, dyaw]
  const double sr = std::sin(e.x()), cr = std::cos(e.x());
  const double sp = std::sin(e.y()), cp = std::cos(e.y());
  return Vec3(de.x() - sp * de.z(), cr * de.y() + sr * cp * de.z(), -sr * de.y() + cr * cp * de.z());
}

Vec3 euler_rates_from_body_rate(const Vec3& e, const Vec3& w) {
  // Solves the map above: dyaw from the last two rows, then dpitch, then droll.
  const double sr = std::sin(e.x()), cr = std::cos(e.x());
  const double sp = std::sin(e.y()), cp = std::cos(e.y());
  const double dyaw = (sr * w.y() + cr * w.z()) / cp;
  const double dpitch = cr * w.y() - sr * w.z();
  return Vec3(w.x() + sp * dyaw, dpitch, dyaw);
}

Vec3 attitude_error_B(const Mat3& R_WB, const Mat3& R_WB_ref) {
  Eigen::Quaterniond q_err(Mat3(R_WB.transpose() * R_WB_ref));
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();
  const double s = q_err.vec().norm();
  if (s < 1e-12) return 2.0 * q_err.vec();
  const double angle = 2.0 * std::atan2(s, q_err.w());
  return q_err.vec() * (angle / s);
}

Vec3 position_loop(const BodyGains& g, BodyState& s, const ReferenceSample& ref, const Vec3& p_W,
                   const Vec3& v_W, double dt_s, bool freeze_xy, bool freeze_z) {
  Vec3 dv = g.kp_position.cwiseProduct(ref.p_W - p_W);
  const double dv_xy = dv.head<2>().norm();
  if (dv_xy > g.max_speed_xy_m_s) dv.head<2>() *= g.max_speed_xy_m_s / dv_xy;
  dv.z() = clampd(dv.z(), g.max_speed_z_m_s);
  const Vec3 v_cmd = ref.v_W + dv;
  Vec3 a;
  for (int i = 0; i < 3; ++i) {
    const PidGains& pg = i < 2 ? g.velocity_xy : g.velocity_z;
    const bool freeze = i < 2 ? freeze_xy : freeze_z;
    a[i] = pid_update(pg, s.velocity[i], v_cmd[i] - v_W[i], v_W[i], dt_s, freeze, ref.a_W[i]).output;
  }
  return a;
}

Vec3 attitude_loop(const BodyGains& g, BodyState& s, const Mat3& R_WB_ref, const Vec3& w_ref_B,
                   const Vec3& alpha_ff_B, const Mat3& R_WB, const Vec3& w_B, double dt_s, bool freeze) {
  const Vec3 e_B = attitude_error_B(R_WB, R_WB_ref);
  // The reference rate lives in the reference body; seen from B it is rotated by R_B,ref.
  const Mat3 R_B_ref = R_WB.transpose() * R_WB_ref;
  Vec3 w_cmd = R_B_ref * w_ref_B + g.kp_attitude.cwiseProduct(e_B);
  for (int i = 0; i < 3; ++i) w_cmd[i] = clampd(w_cmd[i], g.max_rate_rad_s + std::fabs(w_ref_B[i]));
  const Vec3 alpha_ff = R_B_ref * alpha_ff_B;
  Vec3 alpha;
  for (int i = 0; i < 3; ++i) {
    const PidGains& pg = i < 2 ? g.rate_xy : g.rate_z;
    alpha[i] = pid_update(pg, s.rate[i], w_cmd[i] - w_B[i], w_B[i], dt_s, freeze, alpha_ff[i]).output;
  }
  return alpha;
}

Vec3 desired_force_B(const VehicleParams& p, const Mat3& R_WB, const Vec3& a_W) {
  return p.mass_kg * (R_WB.transpose() * (a_W + Vec3(0.0, 0.0, p.gravity_m_s2)));
}

Vec3 desired_torque_B(const VehicleParams& p, const Vec3& w_B, const Vec3& alpha_B) {
  Mat3 J_thrust = p.J_B;
  J_thrust(0, 0) -= p.top.J_F(0, 0) + p.bottom.J_F(0, 0);
  J_thrust(1, 1) -= p.top.J_F(1, 1) + p.bottom.J_F(1, 1);
  return J_thrust * alpha_B + w_B.cross(p.J_B * w_B);
}

}  // namespace dualhex::control
