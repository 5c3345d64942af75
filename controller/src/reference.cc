#include "dualhex/controller/reference.h"

#include <cmath>

namespace dualhex::control {

Vec3 quintic_blend(double tau) {
  if (tau <= 0.0) return Vec3::Zero();
  if (tau >= 1.0) return Vec3(1.0, 0.0, 0.0);
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  return Vec3(10 * t3 - 15 * t4 + 6 * t5, 30 * t2 - 60 * t3 + 30 * t4, 60 * tau - 180 * t2 + 120 * t3);
}

namespace {

// Value, rate and acceleration of a piecewise-quintic keyframe track at t.
void keyframe_track(const std::vector<Keyframe>& k, double t, Vec3& x, Vec3& dx, Vec3& ddx) {
  dx.setZero();
  ddx.setZero();
  if (k.empty()) { x.setZero(); return; }
  if (t <= k.front().t_s) { x = k.front().value; return; }
  if (t >= k.back().t_s) { x = k.back().value; return; }
  for (size_t i = 1; i < k.size(); ++i) {
    if (t <= k[i].t_s) {
      const double T = k[i].t_s - k[i - 1].t_s;
      const Vec3 delta = k[i].value - k[i - 1].value;
      if (T <= 0.0) { x = k[i].value; return; }
      const Vec3 s = quintic_blend((t - k[i - 1].t_s) / T);
      x = k[i - 1].value + s.x() * delta;
      dx = s.y() / T * delta;
      ddx = s.z() / (T * T) * delta;
      return;
    }
  }
}

}  // namespace

ReferenceSample evaluate_reference(const ReferenceSpec& spec, double t) {
  ReferenceSample r;
  switch (spec.path) {
    case PathType::kSetpoint:
      r.p_W = spec.setpoint_W;
      break;
    case PathType::kCircle: {
      const double w = spec.angular_rate_rad_s, a = w * t + spec.phase_rad, R = spec.radius_m;
      r.p_W = spec.center_W + Vec3(-R * std::cos(a), -R * std::sin(a), 0.0);
      r.v_W = Vec3(R * w * std::sin(a), -R * w * std::cos(a), 0.0);
      r.a_W = Vec3(R * w * w * std::cos(a), R * w * w * std::sin(a), 0.0);
      break;
    }
    case PathType::kLine: {
      const double T = spec.duration_s;
      const Vec3 s = quintic_blend((t - spec.t_start_s) / T);
      const Vec3 delta = spec.to_W - spec.from_W;
      r.p_W = spec.from_W + s.x() * delta;
      r.v_W = s.y() / T * delta;
      r.a_W = s.z() / (T * T) * delta;
      break;
    }
    case PathType::kFigureEight: {
      const double w = spec.angular_rate_rad_s, a = spec.radius_m, ph = w * t + spec.phase_rad;
      r.p_W = spec.center_W + Vec3(a * std::sin(ph), 0.5 * a * std::sin(2 * ph), 0.0);
      r.v_W = Vec3(a * w * std::cos(ph), a * w * std::cos(2 * ph), 0.0);
      r.a_W = Vec3(-a * w * w * std::sin(ph), -2.0 * a * w * w * std::sin(2 * ph), 0.0);
      break;
    }
    case PathType::kWaypoints:
      keyframe_track(spec.waypoints, t, r.p_W, r.v_W, r.a_W);
      break;
  }
  keyframe_track(spec.attitude, t, r.euler_rad, r.euler_rate_rad_s, r.euler_acc_rad_s2);
  return r;
}

}  // namespace dualhex::control
