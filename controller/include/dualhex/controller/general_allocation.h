// General control allocation for a rigid multirotor with up to six fixed rotors (issue 8):
// the comparison vehicles (fixed-tilt hexarotor, coplanar hexacopter) share the body
// controller with the dual-frame vehicle and differ only here.
//
// Effectiveness as a pure function of the geometry (PX4 ActuatorEffectivenessRotors):
// rotor i at p_i (B, from the centre of mass), thrust axis a_i (unit, B), spin s_i (+1:
// counter-clockwise seen from the tip of a_i), drag ratio kappa_i; its thrust f_i gives
//   force  f_i a_i,   torque  f_i (p_i x a_i - s_i kappa_i a_i)
// (the reaction of a counter-clockwise rotor turns the body clockwise about a_i: the same
// convention as the MJCF gear "0 0 1 0 0 -/+kappa" and plugin/rotor_model.h). Column i of
// the 6xN effectiveness matrix B is [a_i; p_i x a_i - s_i kappa_i a_i]; wrench = B f.
//
// Allocation: weighted pseudo-inverse P = (W B)^+ W (W diagonal; for a full-rank B it is the
// exact inverse and W does not matter), with rotor-limit desaturation by a stated priority,
// attitude before translation as in the dual-frame allocation:
//  0. f = P w if that is within [f_min, f_max] (the wrench is feasible: allocated exactly).
//  1. w_hi = the wrench without its lateral force (f_x, f_y). If P w_hi is within
//     [f_min, f_max], the lateral force is added scaled by the largest s <= 1 that keeps every
//     rotor within its limits (its direction is kept): f = P (w_hi + s w_lat).
//  2. Otherwise the lateral force is dropped and w_hi is desaturated by the redistributed
//     pseudo-inverse (Bordignon & Durham 1995): every rotor outside its limits is fixed at the
//     limit it crossed and the rest of w_hi is re-solved over the free rotors, weighted by W
//     (roll/pitch torque, then f_z, then yaw), until none crosses (at most N passes).
// What could not be allocated, w - B f, is returned so the loops above stop integrating.
//
// Fixed-size Eigen (6x6; unused columns zero), JacobiSVD on a fixed-size matrix: no heap.
#pragma once

#include <array>

#include <Eigen/Core>

#include "dualhex/controller/geometry.h"

namespace dualhex::control {

constexpr int kMaxRotors = 6;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct RotorGeometry {
  Vec3 p_B = Vec3::Zero();         // m, rotor centre relative to the centre of mass, in B
  Vec3 axis_B = Vec3::UnitZ();     // thrust direction, unit, in B
  double spin = 1.0;               // +1 counter-clockwise about axis_B, -1 clockwise
  double kappa_m = 0.016;          // m, drag torque / thrust
};

// The effectiveness matrix of rotors[0..n-1] (wrench = [force_B; torque_B] = B f); columns
// n..5 are zero.
Mat6 effectiveness_matrix(const std::array<RotorGeometry, kMaxRotors>& rotors, int n);

// Moore-Penrose pseudo-inverse of a 6x6 matrix by SVD; singular values below
// relative_tolerance * the largest count as zero (rank-deficient B: the coplanar hexacopter).
Mat6 pseudo_inverse(const Mat6& A, double relative_tolerance = 1e-9);

// Rank of B with the same tolerance (6: fully actuated).
int effectiveness_rank(const Mat6& B, double relative_tolerance = 1e-9);

struct GeneralAllocationSettings {
  // Diagonal of W for [f_x, f_y, f_z, tau_x, tau_y, tau_z] (N and N m rows: a torque weight of
  // 20 equates 1 N m with 20 N, i.e. a 5 cm lever). Used where B is rank-deficient and in step 2.
  Vec6 wrench_weight = (Vec6() << 1.0, 1.0, 4.0, 20.0, 20.0, 5.0).finished();
  double thrust_min_N = 0.05;   // rotors keep spinning (the dual-frame mixer's f_min)
  double thrust_max_N = 2.6;    // C_L w_max^2
};

struct GeneralAllocationResult {
  std::array<double, kMaxRotors> thrust_N{};  // rotors n..5 zero
  Vec6 unallocated = Vec6::Zero();            // requested minus achieved wrench (B f)
  bool saturated = false;                     // a rotor limit was hit
  int passes = 0;                             // pseudo-inverse solves used
};

class GeneralAllocator {
 public:
  GeneralAllocator() = default;
  GeneralAllocator(const std::array<RotorGeometry, kMaxRotors>& rotors, int n, const GeneralAllocationSettings& s);

  const Mat6& effectiveness() const { return B_; }
  int rotors() const { return n_; }
  int rank() const { return rank_; }
  const GeneralAllocationSettings& settings() const { return s_; }
  const Mat6& allocation_matrix() const { return P_; }  // (W B)^+ W

  // Thrusts for a wrench [force_B; torque_B]. Allocation-free.
  GeneralAllocationResult allocate(const Vec6& wrench) const;

 private:
  Mat6 B_ = Mat6::Zero();
  Mat6 P_ = Mat6::Zero();   // (W B)^+ W, the unconstrained allocation
  int n_ = 0, rank_ = 0;
  GeneralAllocationSettings s_;
};

// The largest s >= 0 for which base + s direction is allocated exactly (no rotor limit
// crossed) by the unconstrained allocation P w: f(s) = P base + s P direction is linear in s,
// so s_max = min over rotors of the distance to the limit it moves toward. For a full-rank B
// the solution is unique and this is the vehicle's true capacity along that direction (e.g. the
// lateral force it can hold at level hover). 0 if base itself is not feasible.
double max_feasible_scale(const GeneralAllocator& a, const Vec6& base, const Vec6& direction);

}  // namespace dualhex::control
