#include "dualhex/controller/general_allocation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace dualhex::control {

Mat6 effectiveness_matrix(const std::array<RotorGeometry, kMaxRotors>& rotors, int n) {
  Mat6 B = Mat6::Zero();
  for (int i = 0; i < n && i < kMaxRotors; ++i) {
    const RotorGeometry& r = rotors[i];
    const Vec3 a = r.axis_B.normalized();
    B.block<3, 1>(0, i) = a;
    B.block<3, 1>(3, i) = r.p_B.cross(a) - r.spin * r.kappa_m * a;
  }
  return B;
}

Mat6 pseudo_inverse(const Mat6& A, double relative_tolerance) {
  const Eigen::JacobiSVD<Mat6> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec6& sv = svd.singularValues();
  const double cut = relative_tolerance * (sv.size() > 0 ? sv(0) : 0.0);
  Vec6 inv = Vec6::Zero();
  for (int i = 0; i < 6; ++i)
    if (sv(i) > cut && sv(i) > 0.0) inv(i) = 1.0 / sv(i);
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

int effectiveness_rank(const Mat6& B, double relative_tolerance) {
  const Eigen::JacobiSVD<Mat6> svd(B);
  const Vec6& sv = svd.singularValues();
  int r = 0;
  for (int i = 0; i < 6; ++i)
    if (sv(i) > relative_tolerance * sv(0) && sv(i) > 0.0) ++r;
  return r;
}

GeneralAllocator::GeneralAllocator(const std::array<RotorGeometry, kMaxRotors>& rotors, int n,
                                   const GeneralAllocationSettings& s)
    : B_(effectiveness_matrix(rotors, n)), n_(std::clamp(n, 0, kMaxRotors)), s_(s) {
  rank_ = effectiveness_rank(B_);
  const Mat6 W = s_.wrench_weight.asDiagonal();
  P_ = pseudo_inverse(W * B_) * W;
}

namespace {
bool within(const Vec6& f, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (f(i) < lo || f(i) > hi) return false;
  return true;
}
}  // namespace

GeneralAllocationResult GeneralAllocator::allocate(const Vec6& wrench) const {
  GeneralAllocationResult r;
  const Mat6 W = s_.wrench_weight.asDiagonal();
  // Priority split: the lateral force (f_x, f_y) is the first to give, as in the dual-frame
  // allocation (attitude and altitude before translation).
  Vec6 w_hi = wrench;
  w_hi(0) = 0.0;
  w_hi(1) = 0.0;
  const Vec6 w_lat = wrench - w_hi;
  Vec6 f = P_ * wrench;
  r.passes = 1;
  if (within(f, n_, s_.thrust_min_N, s_.thrust_max_N)) {
    // Feasible as asked: nothing to give up.
  } else if (f = P_ * w_hi, within(f, n_, s_.thrust_min_N, s_.thrust_max_N)) {
    double scale = 1.0;
    if (w_lat.squaredNorm() > 0.0) scale = std::fmin(1.0, max_feasible_scale(*this, w_hi, w_lat));
    r.saturated = scale < 1.0;
    f = P_ * (w_hi + scale * w_lat);
  } else {
    // Even without lateral force the request crosses a rotor limit: drop the lateral force and
    // desaturate the rest by the redistributed pseudo-inverse (weights: roll/pitch, f_z, yaw).
    r.saturated = true;
    bool fixed[kMaxRotors] = {false, false, false, false, false, false};
    Vec6 f_fixed = Vec6::Zero();
    for (int pass = 0; pass < n_; ++pass) {
      bool crossed = false;
      for (int i = 0; i < n_; ++i) {
        if (fixed[i]) continue;
        if (f(i) < s_.thrust_min_N || f(i) > s_.thrust_max_N) {
          fixed[i] = true;
          f_fixed(i) = std::clamp(f(i), s_.thrust_min_N, s_.thrust_max_N);
          crossed = true;
        }
      }
      if (!crossed) break;
      Mat6 B_free = B_;
      int free_count = 0;
      for (int i = 0; i < n_; ++i) {
        if (fixed[i]) B_free.col(i).setZero();
        else ++free_count;
      }
      if (free_count == 0) {
        f = f_fixed;
        break;
      }
      const Vec6 rest = w_hi - B_ * f_fixed;
      f = f_fixed + pseudo_inverse(W * B_free) * (W * rest);
      ++r.passes;
    }
  }
  for (int i = 0; i < n_; ++i) {
    const double c = std::clamp(f(i), s_.thrust_min_N, s_.thrust_max_N);
    r.saturated = r.saturated || c != f(i);
    r.thrust_N[i] = c;
  }
  Vec6 applied = Vec6::Zero();
  for (int i = 0; i < n_; ++i) applied += B_.col(i) * r.thrust_N[i];
  r.unallocated = wrench - applied;
  return r;
}

double max_feasible_scale(const GeneralAllocator& a, const Vec6& base, const Vec6& direction) {
  const Vec6 f0 = a.allocation_matrix() * base;
  const Vec6 g = a.allocation_matrix() * direction;
  const double lo = a.settings().thrust_min_N, hi = a.settings().thrust_max_N;
  double s = 1e300;
  for (int i = 0; i < a.rotors(); ++i) {
    if (f0(i) < lo || f0(i) > hi) return 0.0;
    if (g(i) > 0.0) s = std::fmin(s, (hi - f0(i)) / g(i));
    if (g(i) < 0.0) s = std::fmin(s, (lo - f0(i)) / g(i));
  }
  return s;
}

}  // namespace dualhex::control
