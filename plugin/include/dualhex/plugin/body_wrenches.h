#pragma once
// The plugin's applied forces and torques, summed per body and handed to MuJoCo once per body.
//
// Why (issue 17): every mj_applyFT computes the point's Jacobian (a walk down the tree) and
// J^T F over all dofs. The aerodynamics apply up to 12 forces and torques a step (H-forces at
// the rotors, slipstream torque differences, the bodies' drag) and the gyroscopic reactions two
// more, on only three bodies. Summing them as a wrench about each body's centre of mass first
// (tau += (p - c) x F) gives the same generalized force in 3 calls instead of 14; it differs
// from the per-force sum by the order of the additions only (rounding).
#include <mujoco/mujoco.h>

namespace dualhex::plugin {

class BodyWrenches {
 public:
  // A force (world axes, N) at a world point on body b.
  void add_force_at(const mjModel* m, mjData* d, int body, const double force_W[3], const double point_W[3]);
  // A torque (world axes, N m) on body b.
  void add_torque(const mjModel* m, mjData* d, int body, const double torque_W[3]);
  // Adds every body's wrench to d->qfrc_passive (mj_applyFT at its centre of mass).
  void apply(const mjModel* m, mjData* d) const;

 private:
  // The vehicles push on three bodies (fuselage, two frames). Past kMaxBodies a force goes to
  // MuJoCo at once (slot -1): correct, only not summed.
  static constexpr int kMaxBodies = 4;
  int slot(int body);
  int n_ = 0;
  int body_[kMaxBodies] = {};
  double force_W_[kMaxBodies][3] = {};
  double torque_W_[kMaxBodies][3] = {};  // about the body's centre of mass, d->xipos
};

}  // namespace dualhex::plugin
