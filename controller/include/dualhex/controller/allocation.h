// Thrust allocation: desired body wrench -> the two frames' thrust vectors -> tilt
// references and collective thrusts. The exact inverse of the body-level model
// (paper eq. (7), DESIGN.md), corrected for what the universal joints really pass on,
// with the 20 deg sleeves respected by a stated priority.
//
// Saturation priority: attitude before translation. When a tilt reference would exceed
// the limit, the lateral force (f_x, f_y) is scaled down first; only if attitude torque
// alone exceeds the limit is the roll/pitch torque scaled as well. The yaw torque is
// limited so that neither frame's vertical thrust falls below min_frame_thrust_fraction of
// its share. What could not be allocated is returned so the loops above stop winding up.
#pragma once

#include "dualhex/controller/geometry.h"

namespace dualhex::control {

struct AllocationSettings {
  double tilt_ref_limit_rad = 0.29670597283903605;  // 17 deg: 3 deg below the sleeves (see controller/README.md)
  double min_frame_thrust_fraction = 0.2;          // of f_z / 2, per frame
  int joint_correction_passes = 2;                 // fixed-point passes over the exact joint model
};

struct FrameSetpoint {
  double roll_rad = 0.0;   // hinge roll reference phi
  double pitch_rad = 0.0;  // hinge pitch reference theta
  double thrust_N = 0.0;   // collective thrust T of the frame
  Vec3 F_B = Vec3::Zero(); // the thrust vector behind it, N in B
};

struct AllocationResult {
  FrameSetpoint top, bottom;
  double lateral_scale = 1.0;  // fraction of the lateral force kept (1: none cut)
  double torque_scale = 1.0;   // fraction of the roll/pitch torque kept
  bool yaw_limited = false;
  bool lateral_saturated() const { return lateral_scale < 1.0; }
  bool torque_saturated() const { return torque_scale < 1.0; }
  Vec3 unallocated_force_B = Vec3::Zero();
  Vec3 unallocated_torque_B = Vec3::Zero();
};

// Exact inverse of eq. (7) (H = h_t + h_b):
//   F_tx = (h_b f_x + tau_y)/H   F_bx = (h_t f_x - tau_y)/H
//   F_ty = (h_b f_y - tau_x)/H   F_by = (h_t f_y + tau_x)/H
//   F_tz = (f_z - tau_z/kappa)/2 F_bz = (f_z + tau_z/kappa)/2
// (the paper's eq. (10), "phi_td = phi_md'' + y_md''", is this split with unit gains.)
void split_wrench_to_frames(const VehicleParams& p, const Vec3& force_B, const Vec3& torque_B,
                            Vec3& F_top_B, Vec3& F_bottom_B);

// The full allocation with joint correction and saturation.
AllocationResult allocate(const VehicleParams& p, const AllocationSettings& s, const Vec3& force_B,
                          const Vec3& torque_B);

}  // namespace dualhex::control
