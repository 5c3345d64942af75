// Reference trajectories: pure functions of time (no state, so a copied simulation and a
// repeated evaluation give the same sample). Position in W (m), attitude as Z-Y-X Euler
// angles (rad). Each sample carries the analytic first and second derivatives, which the
// body controller feeds forward.
#pragma once

#include <vector>

#include "dualhex/controller/body_controller.h"

namespace dualhex::control {

enum class PathType { kSetpoint, kCircle, kLine, kFigureEight, kWaypoints };

// One keyframe of a waypoint list or an attitude schedule: reached at time t_s.
struct Keyframe {
  double t_s = 0.0;
  Vec3 value = Vec3::Zero();  // position (m) or Euler angles (rad)
};

struct ReferenceSpec {
  PathType path = PathType::kSetpoint;
  Vec3 setpoint_W = Vec3::Zero();        // kSetpoint: the point held
  // kCircle (the paper's section V: p = [cx - r cos(w t), cy - r sin(w t), cz]):
  Vec3 center_W{2.3, 3.5, 1.5};
  double radius_m = 1.0;
  double angular_rate_rad_s = 0.6283185307179586;  // pi/5: one lap in 10 s
  double phase_rad = 0.0;
  // kLine: from -> to over [t_start, t_start + duration] with a quintic (minimum-jerk) profile.
  Vec3 from_W = Vec3::Zero(), to_W = Vec3::Zero();
  double t_start_s = 0.0, duration_s = 1.0;
  // kFigureEight: center + (a sin(w t), a/2 sin(2 w t), 0), w = angular_rate_rad_s, a = radius_m.
  // kWaypoints: positions reached at their times, quintic between consecutive ones (rest at each).
  std::vector<Keyframe> waypoints;
  // Attitude schedule: Euler angles at keyframe times, quintic between; empty = level, yaw 0.
  std::vector<Keyframe> attitude;
};

// The reference at time t. Allocation-free.
ReferenceSample evaluate_reference(const ReferenceSpec& spec, double t_s);

// Quintic rest-to-rest blend s(tau), tau in [0, 1]: s, ds/dtau, d2s/dtau2.
Vec3 quintic_blend(double tau);

}  // namespace dualhex::control
