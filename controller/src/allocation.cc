#include "dualhex/controller/allocation.h"

#include <cmath>

namespace dualhex::control {

void split_wrench_to_frames(const VehicleParams& p, const Vec3& f, const Vec3& tau, Vec3& F_t, Vec3& F_b) {
  const double h_t = p.h_top_m(), h_b = p.h_bottom_m(), H = h_t + h_b;
  F_t = Vec3((h_b * f.x() + tau.y()) / H, (h_b * f.y() - tau.x()) / H, 0.5 * (f.z() - tau.z() / p.kappa_m));
  F_b = Vec3((h_t * f.x() - tau.y()) / H, (h_t * f.y() + tau.x()) / H, 0.5 * (f.z() + tau.z() / p.kappa_m));
}

namespace {

struct Candidate {
  Vec3 F_t, F_b, tilt_t, tilt_b;
  double worst_tilt = 0.0;
};

// The split for a given torque target, corrected so that the torque the joints really pass
// on (eq. (7) plus joint_drag_correction_B) equals tau: tau_target = tau - correction(F(tau_target)).
// tau_z_max bounds the yaw target after correction too: the correction is largest on the
// most tilted, lightest frame, and could otherwise push that frame below its minimum share.
Candidate solve(const VehicleParams& p, const AllocationSettings& s, const Vec3& f, const Vec3& tau,
                double tau_z_max) {
  Candidate c;
  Vec3 tau_target = tau;
  for (int pass = 0; pass <= s.joint_correction_passes; ++pass) {
    split_wrench_to_frames(p, f, tau_target, c.F_t, c.F_b);
    c.tilt_t = tilt_from_thrust_vector(c.F_t);
    c.tilt_b = tilt_from_thrust_vector(c.F_b);
    if (pass < s.joint_correction_passes) {
      tau_target = tau - joint_drag_correction_B(p, c.tilt_t, c.tilt_b);
      tau_target.z() = std::fmax(-tau_z_max, std::fmin(tau_z_max, tau_target.z()));
    }
  }
  c.worst_tilt = std::fmax(std::fmax(std::fabs(c.tilt_t.x()), std::fabs(c.tilt_t.y())),
                           std::fmax(std::fabs(c.tilt_b.x()), std::fabs(c.tilt_b.y())));
  return c;
}

// Largest scale in [0, 1] for which make(scale) stays within the tilt limit, by bisection
// (make(lo) is known feasible). 30 halvings: 1e-9 of the range.
template <class Make>
double largest_feasible_scale(const Make& make, double limit) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (make(mid).worst_tilt <= limit) lo = mid; else hi = mid;
  }
  return lo;
}

}  // namespace

AllocationResult allocate(const VehicleParams& p, const AllocationSettings& s, const Vec3& force_B,
                          const Vec3& torque_B) {
  AllocationResult r;
  Vec3 f = force_B;
  Vec3 tau = torque_B;
  // Keep both frames pushing upward with at least a fraction of their share.
  f.z() = std::fmax(f.z(), 1e-3);
  const double tau_z_max = p.kappa_m * f.z() * (1.0 - s.min_frame_thrust_fraction);
  if (std::fabs(tau.z()) > tau_z_max) {
    tau.z() = std::copysign(tau_z_max, tau.z());
    r.yaw_limited = true;
  }
  const double limit = s.tilt_ref_limit_rad;
  auto with = [&](double lateral, double torque) {
    const Vec3 fs(lateral * f.x(), lateral * f.y(), f.z());
    const Vec3 ts(torque * tau.x(), torque * tau.y(), tau.z());
    return solve(p, s, fs, ts, tau_z_max);
  };
  Candidate c = with(1.0, 1.0);
  if (c.worst_tilt > limit) {
    if (with(0.0, 1.0).worst_tilt <= limit) {
      r.lateral_scale = largest_feasible_scale([&](double k) { return with(k, 1.0); }, limit);
    } else {
      r.lateral_scale = 0.0;
      r.torque_scale = largest_feasible_scale([&](double k) { return with(0.0, k); }, limit);
    }
    c = with(r.lateral_scale, r.torque_scale);
  }
  r.unallocated_force_B = Vec3((1.0 - r.lateral_scale) * f.x(), (1.0 - r.lateral_scale) * f.y(), 0.0);
  r.unallocated_torque_B = Vec3((1.0 - r.torque_scale) * tau.x(), (1.0 - r.torque_scale) * tau.y(),
                                torque_B.z() - tau.z());
  auto fill = [](FrameSetpoint& fs, const Vec3& F, const Vec3& tilt) {
    fs.roll_rad = tilt.x();
    fs.pitch_rad = tilt.y();
    fs.thrust_N = tilt.z();
    fs.F_B = F;
  };
  fill(r.top, c.F_t, c.tilt_t);
  fill(r.bottom, c.F_b, c.tilt_b);
  return r;
}

}  // namespace dualhex::control
