#include "dualhex/controller/rigid_controller.h"
#include "dualhex/controller/loop_schedule.h"

#include <algorithm>
#include <cmath>

namespace dualhex::control {
namespace {

Vec3 v3(const double* a) { return Vec3(a[0], a[1], a[2]); }
void put(double* a, const Vec3& v) { a[0] = v.x(); a[1] = v.y(); a[2] = v.z(); }

// Lateral force counts as cut when more than this is left unallocated (N): rounding of an
// exact allocation stays far below it.
constexpr double kCutForce_N = 1e-6;
constexpr double kCutTorque_Nm = 1e-7;

GeneralAllocationSettings with_limits(GeneralAllocationSettings s, const RigidVehicleParams& p) {
  s.thrust_max_N = p.thrust_max_N();
  return s;
}

}  // namespace

VehicleParams RigidVehicleParams::body_params() const {
  VehicleParams p;
  p.mass_kg = mass_kg;
  p.J_B = J_B;
  p.gravity_m_s2 = gravity_m_s2;
  p.top.J_F = Mat3::Zero();
  p.bottom.J_F = Mat3::Zero();
  p.C_L = C_L;
  p.omega_max_rad_s = omega_max_rad_s;
  return p;
}

RigidController::RigidController(const RigidVehicleParams& params, const RigidControllerSettings& settings)
    : params_(params),
      settings_(settings),
      body_params_(params.body_params()),
      allocator_(params.rotors, params.rotor_count, with_limits(settings.allocation, params)) {}

bool RigidController::step(double t_s, const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const {
  const double rates[2] = {settings_.position_rate_hz, settings_.attitude_rate_hz};
  bool due[2];
  for (int i = 0; i < 2; ++i) {
    const double n = tick_index(t_s, rates[i]);
    due[i] = n > s.last_tick[i];
    if (due[i]) s.last_tick[i] = n;
  }
  if (due[0]) position_tick(m, ref, s);
  if (due[1]) attitude_tick(m, ref, s);
  return due[0] || due[1];
}

void RigidController::position_tick(const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const {
  const double dt = 1.0 / settings_.position_rate_hz;
  const bool lateral_cut = fully_actuated() && (std::fabs(s.unallocated[0]) > kCutForce_N || std::fabs(s.unallocated[1]) > kCutForce_N);
  const bool vertical_cut = std::fabs(s.unallocated[2]) > kCutForce_N;
  put(s.a_cmd_W, position_loop(settings_.body, s.body, ref, m.p_W, m.v_W, dt, lateral_cut, vertical_cut));
}

void RigidController::attitude_tick(const Measurement& m, const ReferenceSample& ref, RigidControllerState& s) const {
  const double dt = 1.0 / settings_.attitude_rate_hz;
  const Vec3 a_W = v3(s.a_cmd_W);
  Mat3 R_ref;
  Vec3 w_ref_B, alpha_ff_B;
  bool clamped = false;
  if (fully_actuated()) {
    Vec3 euler = ref.euler_rad;
    clamped = clamp_attitude_reference(settings_.body, euler);
    put(s.ref_euler_rad, euler);
    R_ref = rotation_from_euler_zyx(euler.x(), euler.y(), euler.z());
    w_ref_B = clamped ? Vec3::Zero() : body_rate_from_euler_rates(euler, ref.euler_rate_rad_s);
    alpha_ff_B = clamped ? Vec3::Zero() : body_rate_from_euler_rates(euler, ref.euler_acc_rad_s2);
  } else {
    // Thrust direction as the attitude reference, heading from the reference yaw.
    Vec3 F = a_W + Vec3(0.0, 0.0, params_.gravity_m_s2);
    if (F.z() < 0.1 * params_.gravity_m_s2) F.z() = 0.1 * params_.gravity_m_s2;
    const double lim = std::tan(settings_.max_tilt_underactuated_rad) * F.z();
    const double lat = F.head<2>().norm();
    if (lat > lim) {
      F.head<2>() *= lim / lat;
      clamped = true;
    }
    const Vec3 z = F.normalized();
    const double yaw = ref.euler_rad.z();
    const Vec3 x_c(std::cos(yaw), std::sin(yaw), 0.0);
    const Vec3 y = z.cross(x_c).normalized();
    R_ref.col(0) = y.cross(z);
    R_ref.col(1) = y;
    R_ref.col(2) = z;
    put(s.ref_euler_rad, euler_zyx_from_rotation(R_ref));
    w_ref_B = R_ref.transpose() * Vec3(0.0, 0.0, ref.euler_rate_rad_s.z());
    alpha_ff_B = R_ref.transpose() * Vec3(0.0, 0.0, ref.euler_acc_rad_s2.z());
  }
  s.attitude_ref_clamped = clamped ? 1.0 : 0.0;
  const bool torque_cut = std::fabs(s.unallocated[3]) > kCutTorque_Nm || std::fabs(s.unallocated[4]) > kCutTorque_Nm ||
                          std::fabs(s.unallocated[5]) > kCutTorque_Nm;
  const Vec3 alpha = attitude_loop(settings_.body, s.body, R_ref, w_ref_B, alpha_ff_B, m.R_WB, m.w_B, dt, torque_cut);
  put(s.alpha_cmd_B, alpha);
  Vec3 force = desired_force_B(body_params_, m.R_WB, a_W);
  if (!fully_actuated()) force = Vec3(0.0, 0.0, force.z());  // thrust along the current z_B only
  const Vec3 torque = desired_torque_B(body_params_, m.w_B, alpha);
  put(s.force_B, force);
  put(s.torque_B, torque);
  Vec6 w;
  w << force, torque;
  const GeneralAllocationResult r = allocator_.allocate(w);
  for (int k = 0; k < 6; ++k) s.unallocated[k] = r.unallocated(k);
  s.saturated = r.saturated ? 1.0 : 0.0;
  for (int i = 0; i < kMaxRotors; ++i) {
    s.thrust_cmd_N[i] = r.thrust_N[i];
    s.u[i] = i < params_.rotor_count
                 ? std::clamp(std::sqrt(std::fmax(r.thrust_N[i], 0.0) / params_.C_L) / params_.omega_max_rad_s, 0.0, 1.0)
                 : 0.0;
  }
}

}  // namespace dualhex::control
