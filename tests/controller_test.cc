// Unit tests of the controller library (controller/), with nothing but Eigen and the
// controller linked: this target proves the controller has no MuJoCo dependency.
//
// Style: table tests where a grid or a list of cases pins a property; every test states
// above it what it pins and its tolerance with the reason. Comparisons print both sides.
// Equation numbers are those of shared/paper/dual_frame_hexacopter.tex.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "dualhex/controller/allocation.h"
#include "dualhex/controller/body_controller.h"
#include "dualhex/controller/controller.h"
#include "dualhex/controller/loop_schedule.h"
#include "dualhex/controller/frame_controller.h"
#include "dualhex/controller/geometry.h"
#include "dualhex/controller/mixer.h"
#include "dualhex/controller/pid.h"
#include "dualhex/controller/reference.h"

namespace dualhex::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Element-wise |a - b| <= tol, printing both matrices and the worst element on failure.
template <class A, class B>
::testing::AssertionResult MatNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "shape " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x"
                                         << b.cols();
  double worst = 0.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double e = std::fabs(double(a(i, j)) - double(b(i, j)));
      if (!(e <= worst)) { worst = e; wi = i; wj = j; }  // NaN counts as worst
    }
  if (worst <= tol) return ::testing::AssertionSuccess();
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "[", "]");
  return ::testing::AssertionFailure() << "max |a - b| = " << worst << " at (" << wi << "," << wj << ") > tol " << tol
                                       << "\na =\n" << a.format(fmt) << "\nb =\n" << b.format(fmt);
}

std::string Str(const Vec3& v) {
  std::ostringstream o;
  o.precision(17);
  o << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return o.str();
}

// The paper's eq. (1), typed from the .tex (rows as printed).
Mat3 PaperEq1(double ph, double th) {
  Mat3 R;
  R << std::cos(th), 0.0, std::sin(th),
       std::sin(ph) * std::sin(th), std::cos(ph), -std::cos(th) * std::sin(ph),
       -std::cos(ph) * std::sin(th), std::sin(ph), std::cos(ph) * std::cos(th);
  return R;
}

// A vehicle with h_t != h_b, so that a swapped h_t/h_b in a formula cannot pass.
VehicleParams AsymmetricParams() {
  VehicleParams p = default_vehicle_params();
  p.top.p_pivot_B.z() = 0.25;
  p.bottom.p_pivot_B.z() = -0.15;
  return p;
}

Vec3 TiltOf(const FrameSetpoint& f) { return Vec3(f.roll_rad, f.pitch_rad, f.thrust_N); }

// Torque the joints really pass on for an allocation result: eq. (7) plus the joint's drag share.
Vec3 DeliveredTorque(const VehicleParams& p, const AllocationResult& r) {
  return body_moment_paper_B(p, r.top.F_B, r.bottom.F_B) + joint_drag_correction_B(p, TiltOf(r.top), TiltOf(r.bottom));
}

double WorstTilt(const AllocationResult& r) {
  return std::fmax(std::fmax(std::fabs(r.top.roll_rad), std::fabs(r.top.pitch_rad)),
                   std::fmax(std::fabs(r.bottom.roll_rad), std::fabs(r.bottom.pitch_rad)));
}

// ---------------------------------------------------------------------------------------------
// 1. Geometry
// ---------------------------------------------------------------------------------------------

// Pins frame_rotation = Rx(phi) Ry(theta) to the paper's printed eq. (1) element-wise over a
// grid of +-20 deg. Tolerance 1e-15: both sides are products of sines/cosines of the same
// angles (entries <= 1), so they differ by a few ulp at most (ulp(1) = 2.2e-16).
TEST(Geometry, FrameRotationEqualsPaperEq1) {
  for (double ph = -20.0; ph <= 20.0; ph += 2.5)
    for (double th = -20.0; th <= 20.0; th += 2.5) {
      SCOPED_TRACE("phi " + std::to_string(ph) + " deg, theta " + std::to_string(th) + " deg");
      EXPECT_TRUE(MatNear(frame_rotation(ph * kDeg, th * kDeg), PaperEq1(ph * kDeg, th * kDeg), 1e-15));
    }
}

// Pins hinge_angles_from_rotation as the inverse of eq. (1) on the +-20 deg grid (the sleeves'
// range), and thrust_axis_B as R e3. Tolerance 1e-12 on angles: asin/atan2 of exact-to-ulp
// entries; asin's conditioning 1/cos(20 deg) ~ 1.06, so ~1e-15 is expected, 1e-12 is generous
// but still catches any sign or order error (which shows up at 1e-2 and above).
// thrust_axis_B vs R e3: 1e-15, same formulas up to rounding.
TEST(Geometry, HingeAnglesInvertFrameRotationAndThrustAxisIsRe3) {
  const Vec3 e3(0.0, 0.0, 1.0);
  for (double ph = -20.0; ph <= 20.0; ph += 2.0)
    for (double th = -20.0; th <= 20.0; th += 2.0) {
      SCOPED_TRACE("phi " + std::to_string(ph) + " deg, theta " + std::to_string(th) + " deg");
      const Mat3 R = frame_rotation(ph * kDeg, th * kDeg);
      const Vec2 q = hinge_angles_from_rotation(R);
      EXPECT_NEAR(q.x(), ph * kDeg, 1e-12);
      EXPECT_NEAR(q.y(), th * kDeg, 1e-12);
      EXPECT_TRUE(MatNear(thrust_axis_B(ph * kDeg, th * kDeg), Vec3(R * e3), 1e-15));
    }
}

// Pins tilt_from_thrust_vector as the inverse of F = T n(phi, theta): (phi, theta, T) come
// back for T in {0.5, 4, 13} N over the +-20 deg grid. Tolerance 1e-12 absolute on angles and
// 1e-12 relative on T (norm and asin/atan2 of well-conditioned values).
TEST(Geometry, TiltFromThrustVectorInvertsThrustAxis) {
  for (double T : {0.5, 4.0, 13.0})
    for (double ph = -20.0; ph <= 20.0; ph += 4.0)
      for (double th = -20.0; th <= 20.0; th += 4.0) {
        SCOPED_TRACE("T " + std::to_string(T) + " phi " + std::to_string(ph) + " theta " + std::to_string(th));
        const Vec3 t = tilt_from_thrust_vector(T * thrust_axis_B(ph * kDeg, th * kDeg));
        EXPECT_NEAR(t.x(), ph * kDeg, 1e-12);
        EXPECT_NEAR(t.y(), th * kDeg, 1e-12);
        EXPECT_NEAR(t.z(), T, 1e-12 * T);
      }
}

// Pins the Z-Y-X Euler convention: rotation_from_euler_zyx equals Rz Ry Rx written out
// (1e-15, rounding of unit entries) and euler_zyx_from_rotation inverts it for roll, yaw in
// +-170 deg and pitch in +-80 deg (1e-12: away from the pitch singularity asin is conditioned
// by 1/cos(80 deg) ~ 5.8, so rounding stays ~1e-15).
TEST(Geometry, EulerZyxRoundTrip) {
  auto Rx = [](double a) { Mat3 R; R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a); return R; };
  auto Ry = [](double a) { Mat3 R; R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a); return R; };
  auto Rz = [](double a) { Mat3 R; R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1; return R; };
  for (double r = -170.0; r <= 170.0; r += 34.0)
    for (double pi = -80.0; pi <= 80.0; pi += 20.0)
      for (double y = -170.0; y <= 170.0; y += 34.0) {
        SCOPED_TRACE("euler " + std::to_string(r) + " " + std::to_string(pi) + " " + std::to_string(y));
        const Mat3 R = rotation_from_euler_zyx(r * kDeg, pi * kDeg, y * kDeg);
        EXPECT_TRUE(MatNear(R, Mat3(Rz(y * kDeg) * Ry(pi * kDeg) * Rx(r * kDeg)), 1e-15));
        EXPECT_TRUE(MatNear(euler_zyx_from_rotation(R), Vec3(r * kDeg, pi * kDeg, y * kDeg), 1e-12));
      }
}

// ---------------------------------------------------------------------------------------------
// 2. Allocation inverse
// ---------------------------------------------------------------------------------------------

// Pins split_wrench_to_frames as the exact inverse of the body-level model (eq. (7), DESIGN.md):
// for 200 random wrenches, F_t + F_b = f and body_moment_paper_B(F_t, F_b) = tau, on a vehicle
// with h_t = 0.25 != h_b = 0.15 m. Tolerance 1e-12 relative to max(|f|, |tau|/H, 1): the map
// and its inverse are a handful of products and sums with factors <= 1/kappa ~ 62, so rounding
// is ~1e-14 of the wrench's scale.
TEST(Allocation, SplitIsExactInverseOfPaperBodyModel) {
  const VehicleParams p = AsymmetricParams();
  const double H = p.h_top_m() + p.h_bottom_m();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vec3 f(3.0 * u(rng), 3.0 * u(rng), 8.0 + 4.0 * u(rng));
    const Vec3 tau(0.5 * u(rng), 0.5 * u(rng), 0.05 * u(rng));
    Vec3 Ft, Fb;
    split_wrench_to_frames(p, f, tau, Ft, Fb);
    const double scale = std::fmax(1.0, std::fmax(f.norm(), tau.norm() / H));
    SCOPED_TRACE("case " + std::to_string(i) + " f " + Str(f) + " tau " + Str(tau));
    EXPECT_TRUE(MatNear(Vec3(Ft + Fb), f, 1e-12 * scale));
    EXPECT_TRUE(MatNear(body_moment_paper_B(p, Ft, Fb), tau, 1e-12 * scale));
  }
}

// Pins the closed-form entries printed in DESIGN.md and allocation.h, entry by entry, for a
// table of wrenches (each exercising one input) on the asymmetric vehicle:
//   F_tx = (h_b f_x + tau_y)/H  F_bx = (h_t f_x - tau_y)/H  F_ty = (h_b f_y - tau_x)/H
//   F_by = (h_t f_y + tau_x)/H  F_tz = (f_z - tau_z/kappa)/2  F_bz = (f_z + tau_z/kappa)/2
// Tolerance 1e-14 absolute: the same arithmetic on O(10 N) values (ulp(10) = 1.8e-15).
TEST(Allocation, SplitMatchesDesignClosedForm) {
  const VehicleParams p = AsymmetricParams();
  const double ht = p.h_top_m(), hb = p.h_bottom_m(), H = ht + hb, k = p.kappa_m;
  struct Case { Vec3 f, tau; };
  const std::vector<Case> cases = {
      {{1.0, 0.0, 7.84}, {0.0, 0.0, 0.0}},   {{0.0, 1.0, 7.84}, {0.0, 0.0, 0.0}},
      {{0.0, 0.0, 7.84}, {0.3, 0.0, 0.0}},   {{0.0, 0.0, 7.84}, {0.0, 0.3, 0.0}},
      {{0.0, 0.0, 7.84}, {0.0, 0.0, 0.04}},  {{-0.7, 1.2, 6.0}, {-0.2, 0.15, -0.03}},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const Vec3& f = cases[i].f;
    const Vec3& t = cases[i].tau;
    Vec3 Ft, Fb;
    split_wrench_to_frames(p, f, t, Ft, Fb);
    const Vec3 Ft_ref((hb * f.x() + t.y()) / H, (hb * f.y() - t.x()) / H, (f.z() - t.z() / k) / 2.0);
    const Vec3 Fb_ref((ht * f.x() - t.y()) / H, (ht * f.y() + t.x()) / H, (f.z() + t.z() / k) / 2.0);
    SCOPED_TRACE("case " + std::to_string(i));
    EXPECT_TRUE(MatNear(Ft, Ft_ref, 1e-14));
    EXPECT_TRUE(MatNear(Fb, Fb_ref, 1e-14));
  }
}

// ---------------------------------------------------------------------------------------------
// 3. allocate() with the joint correction
// ---------------------------------------------------------------------------------------------

// Pins that the joint correction does its job: for a wrench needing ~11.5 deg tilts with roll,
// pitch and yaw torque, the torque the joints really deliver (eq. (7) + joint_drag_correction_B
// at the resulting tilts) matches the request to < 1e-5 N m with the default 2 passes and
// < 1e-7 with 3, while with 0 passes (plain eq. (7) inverse) it misses by > 1e-3 N m, and each
// pass cuts the residual at least 20x (measured 9.7e-3, 1.9e-4, 2.2e-6, 2.6e-8 N m: the fixed
// point contracts ~50-80x per pass at these tilts; thresholds leave 2-4x margin). The force is
// untouched by the correction: F_t + F_b = f to 1e-12 (only the torque target is corrected).
// Measured residuals are printed (see the test log).
TEST(Allocation, JointCorrectionDeliversRequestedTorque) {
  const VehicleParams p = default_vehicle_params();
  const double mg = p.mass_kg * p.gravity_m_s2;
  const Vec3 f(0.12 * mg, -0.08 * mg, mg);
  const Vec3 tau(0.12, -0.08, 0.03);
  double residual[4];
  for (int passes = 0; passes <= 3; ++passes) {
    AllocationSettings s;
    s.joint_correction_passes = passes;
    const AllocationResult r = allocate(p, s, f, tau);
    ASSERT_EQ(r.lateral_scale, 1.0) << "case must not saturate";
    ASSERT_EQ(r.torque_scale, 1.0);
    ASSERT_FALSE(r.yaw_limited);
    EXPECT_TRUE(MatNear(Vec3(r.top.F_B + r.bottom.F_B), f, 1e-12));
    residual[passes] = (DeliveredTorque(p, r) - tau).norm();
    std::printf("passes %d: worst tilt %.3f deg, |delivered - requested torque| = %.3e N m\n", passes,
                WorstTilt(r) / kDeg, residual[passes]);
    if (passes == 0) {
      EXPECT_GT(WorstTilt(r), 8.0 * kDeg) << "case must need tilts of about 10 deg";
      EXPECT_LT(WorstTilt(r), 15.0 * kDeg);
    }
  }
  EXPECT_GT(residual[0], 1e-3);
  EXPECT_LT(residual[2], 1e-5);
  EXPECT_LT(residual[3], 1e-7);
  for (int k = 1; k <= 3; ++k) EXPECT_LT(residual[k], 0.05 * residual[k - 1]) << "pass " << k;
}

// ---------------------------------------------------------------------------------------------
// 4. Saturation
// ---------------------------------------------------------------------------------------------

// Pins the priority "attitude before translation" for a lateral force beyond what 18 deg tilts
// allow (f_x = 0.8 m g) with a modest torque:
//  - every tilt reference within tilt_ref_limit_rad + 1e-9 (bisection resolves the scale to
//    2^-30 ~ 1e-9, and the tilt is ~Lipschitz-1 in the scale here), and at the limit to 1e-6
//    (the bisection finds the largest feasible scale, not just any);
//  - 0 < lateral_scale < 1, torque_scale == 1 (exactly: the torque is never scaled);
//  - the torque is delivered: with 0 correction passes eq. (7) gives tau to 1e-12 (exact
//    inverse); with the joint model, the default 2 passes to 1e-4 N m and 4 passes to 1e-6 N m
//    (at the 18 deg limit the fixed point contracts only ~10x per pass, measured 3.4e-5 and
//    3.8e-7 N m, against ~80x at 11 deg in JointCorrectionDeliversRequestedTorque);
//  - unallocated_force_B is what was cut: F_t + F_b + unallocated = f (1e-12) and equals
//    (1 - lateral_scale) (f_x, f_y, 0).
TEST(Saturation, LateralForceIsCutBeforeTorque) {
  const VehicleParams p = default_vehicle_params();
  const double mg = p.mass_kg * p.gravity_m_s2;
  const Vec3 f(0.8 * mg, 0.1 * mg, mg);
  const Vec3 tau(0.05, -0.04, 0.01);
  for (int passes : {0, 1, 2, 3, 4}) {
    SCOPED_TRACE("joint_correction_passes " + std::to_string(passes));
    AllocationSettings s;
    s.joint_correction_passes = passes;
    const AllocationResult r = allocate(p, s, f, tau);
    std::printf("passes %d: lateral_scale %.9f, worst tilt %.6f deg, |delivered - requested| %.3e N m\n", passes,
                r.lateral_scale, WorstTilt(r) / kDeg, (DeliveredTorque(p, r) - tau).norm());
    EXPECT_LE(WorstTilt(r), s.tilt_ref_limit_rad + 1e-9);
    EXPECT_GE(WorstTilt(r), s.tilt_ref_limit_rad - 1e-6);
    EXPECT_GT(r.lateral_scale, 0.0);
    EXPECT_LT(r.lateral_scale, 1.0);
    EXPECT_TRUE(r.lateral_saturated());
    EXPECT_EQ(r.torque_scale, 1.0);
    EXPECT_FALSE(r.torque_saturated());
    EXPECT_FALSE(r.yaw_limited);
    if (passes == 0) {
      EXPECT_TRUE(MatNear(body_moment_paper_B(p, r.top.F_B, r.bottom.F_B), tau, 1e-12));
    }
    if (passes == 2) {
      EXPECT_TRUE(MatNear(DeliveredTorque(p, r), tau, 1e-4));
    }
    if (passes == 4) {
      EXPECT_TRUE(MatNear(DeliveredTorque(p, r), tau, 1e-6));
    }
    EXPECT_TRUE(MatNear(Vec3(r.top.F_B + r.bottom.F_B + r.unallocated_force_B), f, 1e-12));
    EXPECT_TRUE(MatNear(r.unallocated_force_B,
                        Vec3((1.0 - r.lateral_scale) * f.x(), (1.0 - r.lateral_scale) * f.y(), 0.0), 1e-15));
    EXPECT_TRUE(MatNear(r.unallocated_torque_B, Vec3::Zero(), 0.0));
  }
}

// Pins the second stage: a roll/pitch torque that alone needs more than 18 deg (tau_y = 1.5 N m
// needs F_x = 3.75 N per frame against F_z = 3.9 N) gets lateral_scale 0, 0 < torque_scale < 1,
// tilts within the limit (+1e-9, bisection resolution) and at it (1e-6); the unallocated force
// is the whole lateral request and the unallocated torque the cut roll/pitch part (1e-15).
TEST(Saturation, TorqueAloneBeyondLimitIsScaled) {
  const VehicleParams p = default_vehicle_params();
  const AllocationSettings s;
  const double mg = p.mass_kg * p.gravity_m_s2;
  const Vec3 f(0.2 * mg, -0.1 * mg, mg);
  const Vec3 tau(0.3, 1.5, 0.0);
  const AllocationResult r = allocate(p, s, f, tau);
  EXPECT_EQ(r.lateral_scale, 0.0);
  EXPECT_GT(r.torque_scale, 0.0);
  EXPECT_LT(r.torque_scale, 1.0);
  EXPECT_LE(WorstTilt(r), s.tilt_ref_limit_rad + 1e-9);
  EXPECT_GE(WorstTilt(r), s.tilt_ref_limit_rad - 1e-6);
  EXPECT_TRUE(MatNear(r.unallocated_force_B, Vec3(f.x(), f.y(), 0.0), 1e-15));
  EXPECT_TRUE(MatNear(r.unallocated_torque_B,
                      Vec3((1.0 - r.torque_scale) * tau.x(), (1.0 - r.torque_scale) * tau.y(), 0.0), 1e-15));
  // What is delivered is the scaled torque (joint model, 2 passes: 1e-6 N m as in test 3).
  EXPECT_TRUE(MatNear(DeliveredTorque(p, r), Vec3(r.torque_scale * tau.x(), r.torque_scale * tau.y(), 0.0), 1e-6));
}

// Pins the yaw limit without tilts: |tau_z| beyond kappa f_z (1 - min_frame_thrust_fraction)
// sets yaw_limited, reports the cut in unallocated_torque_B.z (1e-15: one subtraction) and keeps
// both frames' F_z >= fraction * f_z / 2 (- 1e-12, rounding of O(1 N) values), both signs,
// and with a pure roll torque (frames roll opposite ways, ~3 deg).
TEST(Saturation, YawLimitKeepsBothFramesLifting) {
  const VehicleParams p = default_vehicle_params();
  const AllocationSettings s;
  const double mg = p.mass_kg * p.gravity_m_s2;
  const double tau_z_max = p.kappa_m * mg * (1.0 - s.min_frame_thrust_fraction);
  struct Case { const char* name; Vec3 f, tau; };
  const std::vector<Case> cases = {
      {"+yaw", {0.0, 0.0, mg}, {0.0, 0.0, 3.0 * tau_z_max}},
      {"-yaw", {0.0, 0.0, mg}, {0.0, 0.0, -3.0 * tau_z_max}},
      {"+yaw just over", {0.0, 0.0, mg}, {0.0, 0.0, 1.001 * tau_z_max}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const AllocationResult r = allocate(p, s, c.f, c.tau);
    EXPECT_TRUE(r.yaw_limited);
    EXPECT_NEAR(r.unallocated_torque_B.z(), c.tau.z() - std::copysign(tau_z_max, c.tau.z()), 1e-15);
    const double min_Fz = s.min_frame_thrust_fraction * c.f.z() / 2.0;
    EXPECT_GE(r.top.F_B.z(), min_Fz - 1e-12) << "top frame F_z below the minimum share";
    EXPECT_GE(r.bottom.F_B.z(), min_Fz - 1e-12) << "bottom frame F_z below the minimum share";
  }
  // Just under the limit: not limited.
  EXPECT_FALSE(allocate(p, s, Vec3(0, 0, mg), Vec3(0, 0, 0.999 * tau_z_max)).yaw_limited);
}

// Pins the same contract (allocation.h: "the yaw torque is limited so that neither frame's
// vertical thrust falls below min_frame_thrust_fraction of its share") when the frames are
// tilted, so the joint correction is active. Same tolerance (1e-12).
// FAILS (bug): the yaw limit is applied to the request (allocation.cc, allocate(), lines 56-60),
// but solve() then replaces the torque target by tau - joint_drag_correction_B(...) (line 30),
// whose z part is not limited again. The light frame, tilted most, contributes most to the
// correction (kappa T (1/cos th - cos th) ~ kappa F_x^2 / F_z), which pushes tau_target.z beyond
// tau_z_max and the light frame's F_z ~3% below the minimum (0.7615 N vs 0.784 N here). With
// joint_correction_passes = 0 the same cases meet the minimum, which the test checks too.
TEST(Saturation, YawLimitKeepsBothFramesLiftingWithTilts) {
  const VehicleParams p = default_vehicle_params();
  const double mg = p.mass_kg * p.gravity_m_s2;
  struct Case { const char* name; Vec3 f, tau; };
  for (int passes : {0, 2}) {
    AllocationSettings s;
    s.joint_correction_passes = passes;
    const double tau_z_max = p.kappa_m * mg * (1.0 - s.min_frame_thrust_fraction);
    const std::vector<Case> cases = {
        {"+yaw, lateral", {0.05 * mg, 0.0, mg}, {0.0, 0.0, 3.0 * tau_z_max}},
        {"-yaw, lateral", {0.05 * mg, 0.0, mg}, {0.0, 0.0, -3.0 * tau_z_max}},
        {"+yaw, lateral and roll", {0.05 * mg, 0.03 * mg, mg}, {0.05, 0.0, 3.0 * tau_z_max}},
    };
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(c.name) + ", joint_correction_passes " + std::to_string(passes));
      const AllocationResult r = allocate(p, s, c.f, c.tau);
      EXPECT_TRUE(r.yaw_limited);
      EXPECT_EQ(r.lateral_scale, 1.0);
      EXPECT_GT(WorstTilt(r), 5.0 * kDeg);  // the tilts this test is about
      const double min_Fz = s.min_frame_thrust_fraction * c.f.z() / 2.0;
      EXPECT_GE(r.top.F_B.z(), min_Fz - 1e-12) << "top frame F_z below the minimum share";
      EXPECT_GE(r.bottom.F_B.z(), min_Fz - 1e-12) << "bottom frame F_z below the minimum share";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Mixer
// ---------------------------------------------------------------------------------------------

// Pins the exact mixer: E f = [T, tau_x, tau_y] for top and bottom geometry of
// default_vehicle_params(), for a table of requests within the rotor limits, with no
// saturation reported. Tolerance 1e-12: E^-1 has entries ~1/d ~ 8, on O(1 N) requests.
// Also pins E itself: its rows are (1, y_i, -x_i) of the rotor positions (1e-15).
TEST(Mixer, ExactModeInvertsEffectiveness) {
  const VehicleParams p = default_vehicle_params();
  const MixerSettings s;  // exact
  struct Req { double T, tx, ty; };
  const std::vector<Req> reqs = {{3.92, 0.0, 0.0}, {3.92, 0.02, 0.0}, {3.92, 0.0, -0.03}, {2.0, -0.04, 0.05}, {5.0, 0.1, 0.08}};
  for (bool top : {true, false}) {
    const FrameGeometry& g = top ? p.top : p.bottom;
    const Eigen::Matrix3d E = frame_effectiveness(g);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(E(0, i), 1.0);
      EXPECT_NEAR(E(1, i), g.r_rotor_F[i].y(), 1e-15);
      EXPECT_NEAR(E(2, i), -g.r_rotor_F[i].x(), 1e-15);
    }
    for (const Req& q : reqs) {
      SCOPED_TRACE(std::string(top ? "top" : "bottom") + " T " + std::to_string(q.T) + " tx " + std::to_string(q.tx) +
                   " ty " + std::to_string(q.ty));
      const MixerResult r = mix_frame(g, top, s, p.thrust_max_N(), q.T, q.tx, q.ty);
      EXPECT_FALSE(r.saturated());
      const Eigen::Vector3d f(r.thrust_N[0], r.thrust_N[1], r.thrust_N[2]);
      EXPECT_TRUE(MatNear(Eigen::Vector3d(E * f), Eigen::Vector3d(q.T, q.tx, q.ty), 1e-12));
    }
  }
}

// Pins paper_mixer_matrix to the paper's eq. (12) as printed (typed from the .tex, line ~267):
// exact small rationals, so equality (tolerance 0).
TEST(Mixer, PaperMatrixIsLiteralEq12) {
  Eigen::Matrix<double, 3, 4> top, bottom;
  top << 1, -0.5, 1, -1,
         1, 1, 0, -1,
         1, -0.5, -1, -1;
  bottom << 1, -1, 0, 1,
            1, 0.5, 1, 1,
            1, 0.5, -1, 1;
  EXPECT_TRUE(MatNear(paper_mixer_matrix(true), top, 0.0));
  EXPECT_TRUE(MatNear(paper_mixer_matrix(false), bottom, 0.0));
}

// Pins that the paper's matrix is E^-1 with rescaled columns: with k = 1 the paper mode gives
// the exact mode's thrusts (1e-12, a few products of O(1) values); with k = 2 the paper mode
// delivers twice the request, E f = 2 [T, tau_x, tau_y] (k multiplies every column of eq. (12),
// the collective z'' included), so the torque part (deviation of each rotor from the mean)
// doubles (1e-12).
TEST(Mixer, PaperModeIsRescaledExactInverse) {
  const VehicleParams p = default_vehicle_params();
  MixerSettings exact, paper1, paper2;
  paper1.mode = paper2.mode = MixerMode::kPaper;
  paper1.paper_k = 1.0;
  paper2.paper_k = 2.0;
  struct Req { double T, tx, ty; };
  const std::vector<Req> reqs = {{3.0, 0.02, 0.0}, {3.0, 0.0, -0.03}, {2.5, -0.04, 0.05}, {2.0, 0.03, 0.02}};
  for (bool top : {true, false}) {
    const FrameGeometry& g = top ? p.top : p.bottom;
    const Eigen::Matrix3d E = frame_effectiveness(g);
    for (const Req& q : reqs) {
      SCOPED_TRACE(std::string(top ? "top" : "bottom") + " T " + std::to_string(q.T) + " tx " + std::to_string(q.tx) +
                   " ty " + std::to_string(q.ty));
      const MixerResult re = mix_frame(g, top, exact, p.thrust_max_N(), q.T, q.tx, q.ty);
      const MixerResult r1 = mix_frame(g, top, paper1, p.thrust_max_N(), q.T, q.tx, q.ty);
      const MixerResult r2 = mix_frame(g, top, paper2, p.thrust_max_N(), q.T, q.tx, q.ty);
      ASSERT_FALSE(re.saturated());
      ASSERT_FALSE(r1.saturated());
      ASSERT_FALSE(r2.saturated());
      const Eigen::Vector3d fe(re.thrust_N.data()), f1(r1.thrust_N.data()), f2(r2.thrust_N.data());
      EXPECT_TRUE(MatNear(f1, fe, 1e-12));
      EXPECT_TRUE(MatNear(Eigen::Vector3d(E * f2), Eigen::Vector3d(2 * q.T, 2 * q.tx, 2 * q.ty), 1e-12));
      const Eigen::Vector3d d1 = f1.array() - f1.mean(), d2 = f2.array() - f2.mean();
      EXPECT_TRUE(MatNear(d2, Eigen::Vector3d(2.0 * d1), 1e-12));
    }
  }
}

// Pins the desaturation rule, torque before collective:
//  (a) a torque request whose rotor spread exceeds f_max - f_min: torque_scale < 1, the spread
//      becomes exactly f_max - f_min (min rotor at f_min, max at f_max, 1e-12), and the torque
//      delivered is torque_scale x the request, direction kept (1e-12; this fails if the final
//      clamp rather than the scaling did the work);
//  (b) a collective above 3 f_max with a small torque: torque_scale 1, collective_shift < 0,
//      the top rotor at f_max, and the differences between rotors unchanged from the unlimited
//      E^-1 solution (1e-12), i.e. the torque is delivered exactly and only T drops;
//  (c) the mirror case near idle: collective below 3 f_min shifts up, differences unchanged.
TEST(Mixer, DesaturationKeepsTorqueBeforeCollective) {
  const VehicleParams p = default_vehicle_params();
  const MixerSettings s;
  const double fmax = p.thrust_max_N(), fmin = s.thrust_min_N;
  for (bool top : {true, false}) {
    SCOPED_TRACE(top ? "top" : "bottom");
    const FrameGeometry& g = top ? p.top : p.bottom;
    const Eigen::Matrix3d E = frame_effectiveness(g);
    {  // (a)
      const double tx = 0.4, ty = -0.3, T = 3.9;
      const MixerResult r = mix_frame(g, top, s, fmax, T, tx, ty);
      const Eigen::Vector3d f(r.thrust_N.data());
      EXPECT_LT(r.torque_scale, 1.0);
      EXPECT_GT(r.torque_scale, 0.0);
      EXPECT_NEAR(f.minCoeff(), fmin, 1e-12);
      EXPECT_NEAR(f.maxCoeff(), fmax, 1e-12);
      const Eigen::Vector3d w = E * f;
      EXPECT_NEAR(w(1), r.torque_scale * tx, 1e-12);
      EXPECT_NEAR(w(2), r.torque_scale * ty, 1e-12);
    }
    {  // (b)
      const double tx = 0.02, ty = 0.03, T = 3.0 * fmax + 0.5;
      const MixerResult r = mix_frame(g, top, s, fmax, T, tx, ty);
      const Eigen::Vector3d f(r.thrust_N.data());
      const Eigen::Vector3d f_free = E.inverse() * Eigen::Vector3d(T, tx, ty);
      EXPECT_EQ(r.torque_scale, 1.0);
      EXPECT_LT(r.collective_shift_N, 0.0);
      EXPECT_TRUE(r.saturated());
      EXPECT_NEAR(f.maxCoeff(), fmax, 1e-12);
      EXPECT_GE(f.minCoeff(), fmin);
      const Eigen::Vector3d d = f.array() - f(0), d_free = f_free.array() - f_free(0);
      EXPECT_TRUE(MatNear(d, d_free, 1e-12));
      const Eigen::Vector3d w = E * f;
      EXPECT_NEAR(w(1), tx, 1e-12);
      EXPECT_NEAR(w(2), ty, 1e-12);
      EXPECT_LT(w(0), T);
    }
    {  // (c)
      const double tx = 0.01, ty = -0.01, T = 0.1;
      const MixerResult r = mix_frame(g, top, s, fmax, T, tx, ty);
      const Eigen::Vector3d f(r.thrust_N.data());
      const Eigen::Vector3d f_free = E.inverse() * Eigen::Vector3d(T, tx, ty);
      EXPECT_EQ(r.torque_scale, 1.0);
      EXPECT_GT(r.collective_shift_N, 0.0);
      EXPECT_NEAR(f.minCoeff(), fmin, 1e-12);
      const Eigen::Vector3d d = f.array() - f(0), d_free = f_free.array() - f_free(0);
      EXPECT_TRUE(MatNear(d, d_free, 1e-12));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 6. PID
// ---------------------------------------------------------------------------------------------

// Pins the proportional path: u = kp e (+ feedforward), for a table of errors. Tolerance 1e-15
// relative: one product and a sum.
TEST(Pid, PureProportional) {
  PidGains g;
  g.kp = 2.5;
  for (double e : {-3.0, -0.1, 0.0, 0.7, 12.0}) {
    PidState st;
    const PidResult r = pid_update(g, st, e, 1.0, 0.01);
    EXPECT_NEAR(r.output, 2.5 * e, 1e-15 * (1.0 + std::fabs(e)));
    EXPECT_FALSE(r.saturated);
    PidState st2;
    EXPECT_NEAR(pid_update(g, st2, e, 1.0, 0.01, false, 0.3).output, 2.5 * e + 0.3, 1e-15 * (1.0 + std::fabs(e)));
  }
}

// Pins the integrator: a constant error e over N steps of dt integrates to e N dt, and the output
// after N steps is kp e + ki e N dt. Tolerance 1e-12 relative: N = 1000 rounded additions.
TEST(Pid, IntegralOfConstantError) {
  PidGains g;
  g.kp = 0.5;
  g.ki = 3.0;
  const double e = 0.37, dt = 0.002;
  const int N = 1000;
  PidState st;
  PidResult r;
  for (int i = 0; i < N; ++i) r = pid_update(g, st, e, 0.0, dt);
  EXPECT_NEAR(st.integral, e * N * dt, 1e-12 * e * N * dt);
  EXPECT_NEAR(r.output, g.kp * e + g.ki * e * N * dt, 1e-12);
}

// Pins conditional-integration anti-windup: with kp e = 1, ki = 10 and output_limit 1.5, the
// integrator grows only until the output saturates (ki * integral reaches 0.5 within one step's
// worth, ki e dt = 0.01), then stays constant while the output holds at the limit (exactly).
// When the error reverses, the output leaves the limit at once (no wound-up integral to unwind):
// u = -1 + ki * integral ~ -0.5.
TEST(Pid, AntiWindupStopsIntegratorWhenSaturated) {
  PidGains g;
  g.kp = 1.0;
  g.ki = 10.0;
  g.output_limit = 1.5;
  const double dt = 0.001;
  PidState st;
  PidResult r;
  for (int i = 0; i < 200; ++i) r = pid_update(g, st, 1.0, 0.0, dt);
  const double integral_at_200 = st.integral;
  EXPECT_GE(g.ki * integral_at_200, 0.5);
  EXPECT_LE(g.ki * integral_at_200, 0.5 + g.ki * 1.0 * dt + 1e-12);
  for (int i = 0; i < 5000; ++i) {
    r = pid_update(g, st, 1.0, 0.0, dt);
    ASSERT_EQ(st.integral, integral_at_200) << "integrator grew while saturated at step " << i;
    ASSERT_EQ(r.output, g.output_limit);
    ASSERT_TRUE(r.saturated);
  }
  r = pid_update(g, st, -1.0, 0.0, dt);
  EXPECT_FALSE(r.saturated);
  EXPECT_NEAR(r.output, -1.0 + g.ki * st.integral, 1e-12);
  EXPECT_GT(r.output, -0.6);
}

// Pins freeze_integrator: a frozen step leaves the integral bit-identical (the caller's
// downstream-saturation flag), while the proportional part still acts.
TEST(Pid, FreezeLeavesIntegralUnchanged) {
  PidGains g;
  g.kp = 1.0;
  g.ki = 2.0;
  PidState st;
  for (int i = 0; i < 10; ++i) pid_update(g, st, 0.5, 0.0, 0.01);
  const double before = st.integral;
  ASSERT_GT(before, 0.0);
  for (int i = 0; i < 10; ++i) {
    const PidResult r = pid_update(g, st, 0.8, 0.0, 0.01, /*freeze_integrator=*/true);
    EXPECT_EQ(st.integral, before);
    EXPECT_NEAR(r.output, 0.8 + 2.0 * before, 1e-15);
  }
}

// Pins integral_limit: |ki * integral| is clamped to the limit (exactly at it after a long
// constant error, both signs; 1e-12 for the division i_max = limit / |ki| and product).
TEST(Pid, IntegralLimitClampsKiTimesIntegral) {
  for (double ki : {2.0, -2.0}) {
    for (double e : {1.0, -1.0}) {
      SCOPED_TRACE("ki " + std::to_string(ki) + " e " + std::to_string(e));
      PidGains g;
      g.ki = ki;
      g.integral_limit = 0.3;
      PidState st;
      PidResult r;
      for (int i = 0; i < 2000; ++i) r = pid_update(g, st, e, 0.0, 0.001);
      EXPECT_NEAR(std::fabs(g.ki * st.integral), 0.3, 1e-12);
      EXPECT_NEAR(r.output, g.ki * st.integral, 1e-15);
      EXPECT_GT(st.integral * e, 0.0);  // clamped, not reset
    }
  }
}

// Pins derivative on measurement: a step in the reference (the error jumps from 0 to 1 while
// the measurement stays constant) gives no derivative kick: u = kp e exactly, derivative state 0.
TEST(Pid, NoDerivativeKickOnReferenceStep) {
  PidGains g;
  g.kp = 1.0;
  g.kd = 5.0;
  PidState st;
  for (int i = 0; i < 5; ++i) pid_update(g, st, 0.0, 2.0, 0.001);
  const PidResult r = pid_update(g, st, 1.0, 2.0, 0.001);
  EXPECT_EQ(r.output, 1.0);
  EXPECT_EQ(st.derivative, 0.0);
}

// Pins the derivative filter: a ramp of slope r in the measurement gives, on the first step after
// initialisation, derivative = alpha r with alpha = dt / (tau + dt), tau = 1 / (2 pi fc)
// (1e-12 relative), after n steps r (1 - (1 - alpha)^n) (1e-12 relative: the exact discrete
// first-order response), within 1% of r after 5 time constants, and u = -kd * derivative.
TEST(Pid, FilteredDerivativeOfRamp) {
  PidGains g;
  g.kd = 0.5;
  g.derivative_cutoff_hz = 20.0;
  const double dt = 0.001, rate = 3.0;
  const double tau = 1.0 / (2.0 * kPi * g.derivative_cutoff_hz);
  const double alpha = dt / (tau + dt);
  PidState st;
  pid_update(g, st, 0.0, 0.0, dt);  // initialises prev_measurement = 0
  PidResult r = pid_update(g, st, 0.0, rate * dt, dt);
  EXPECT_NEAR(st.derivative, alpha * rate, 1e-12 * rate);
  EXPECT_NEAR(r.output, -g.kd * alpha * rate, 1e-12 * rate);
  const int n5 = static_cast<int>(std::ceil(5.0 * tau / dt));
  for (int n = 2; n <= n5; ++n) {
    r = pid_update(g, st, 0.0, rate * n * dt, dt);
    ASSERT_NEAR(st.derivative, rate * (1.0 - std::pow(1.0 - alpha, n)), 1e-12 * rate) << "step " << n;
  }
  EXPECT_NEAR(st.derivative, rate, 0.01 * rate);
  EXPECT_NEAR(r.output, -g.kd * st.derivative, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// 7. Body controller
// ---------------------------------------------------------------------------------------------

// Pins attitude_error_B: zero for equal rotations (exactly 0 up to 1e-15, quaternion of R^T R);
// the rotation vector of a known rotation, including yaw 170 deg -> +170 deg and 190 deg -> the
// short way, -170 deg; and an error expressed in B (a measured yaw of 90 deg with a reference
// rolled by 10 deg more in B gives (10 deg, 0, 0)). Tolerance 1e-12: quaternion extraction and
// atan2 of unit-size values.
TEST(BodyController, AttitudeErrorIsShortestRotationVectorInB) {
  struct Case { const char* name; Mat3 R, R_ref; Vec3 expected; };
  const Mat3 I = Mat3::Identity();
  const Mat3 Ry90 = rotation_from_euler_zyx(0, 0, 90 * kDeg);
  const std::vector<Case> cases = {
      {"equal identity", I, I, Vec3::Zero()},
      {"equal generic", rotation_from_euler_zyx(0.3, -0.2, 2.0), rotation_from_euler_zyx(0.3, -0.2, 2.0), Vec3::Zero()},
      {"yaw 170", I, rotation_from_euler_zyx(0, 0, 170 * kDeg), Vec3(0, 0, 170 * kDeg)},
      {"yaw 190 short way", I, rotation_from_euler_zyx(0, 0, 190 * kDeg), Vec3(0, 0, -170 * kDeg)},
      {"yaw -30", I, rotation_from_euler_zyx(0, 0, -30 * kDeg), Vec3(0, 0, -30 * kDeg)},
      {"roll 10 in B at yaw 90", Ry90, Mat3(Ry90 * frame_rotation(10 * kDeg, 0)), Vec3(10 * kDeg, 0, 0)},
      {"pitch -12 in B at yaw 90", Ry90, Mat3(Ry90 * frame_rotation(0, -12 * kDeg)), Vec3(0, -12 * kDeg, 0)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(MatNear(attitude_error_B(c.R, c.R_ref), c.expected, 1e-12));
  }
}

// Pins body_rate_from_euler_rates against the definition w^ = R^T dR/dt, with dR/dt by central
// differences of rotation_from_euler_zyx (h = 1e-6 s: truncation ~h^2 = 1e-12, rounding
// ~1e-16/h = 1e-10), over a table of attitudes and Euler rates. Tolerance 1e-6 rad/s.
// Also checks the skew part is the whole of R^T dR (symmetric part < 1e-6).
TEST(BodyController, BodyRateMatchesFiniteDifference) {
  struct Case { Vec3 e, de; };
  const std::vector<Case> cases = {
      {{0, 0, 0}, {0.3, -0.2, 0.5}},
      {{0.2, -0.3, 1.0}, {0.3, -0.2, 0.5}},
      {{-0.25, 0.15, -2.5}, {-1.0, 0.7, 2.0}},
      {{0.1, 0.6, 0.4}, {0.0, 0.0, 1.0}},
  };
  const double h = 1e-6;
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const Vec3& e = cases[i].e;
    const Vec3& de = cases[i].de;
    const Vec3 ep = e + h * de, em = e - h * de;
    const Mat3 R = rotation_from_euler_zyx(e.x(), e.y(), e.z());
    const Mat3 dR = (rotation_from_euler_zyx(ep.x(), ep.y(), ep.z()) - rotation_from_euler_zyx(em.x(), em.y(), em.z())) / (2 * h);
    const Mat3 W = R.transpose() * dR;
    EXPECT_TRUE(MatNear(Mat3(W + W.transpose()), Mat3::Zero(), 1e-6));
    const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_TRUE(MatNear(body_rate_from_euler_rates(e, de), w_fd, 1e-6));
  }
}

// Pins desired_force_B = m R^T (a + g e3): at level hover (0, 0, m g) (1e-15 relative: one
// product), and at a known attitude with a commanded acceleration against a hand computation.
TEST(BodyController, DesiredForceAtHoverAndTilted) {
  const VehicleParams p = default_vehicle_params();
  const double mg = p.mass_kg * p.gravity_m_s2;
  EXPECT_TRUE(MatNear(desired_force_B(p, Mat3::Identity(), Vec3::Zero()), Vec3(0, 0, mg), 1e-15 * mg));
  // Yawed by 90 deg, accelerating +x in W at 1 m/s^2: in B (x forward) W's +x is B's -y.
  const Mat3 R = rotation_from_euler_zyx(0, 0, 90 * kDeg);
  EXPECT_TRUE(MatNear(desired_force_B(p, R, Vec3(1.0, 0, 0)), Vec3(0, -p.mass_kg, mg), 1e-14));
}

// ---------------------------------------------------------------------------------------------
// 8. Reference
// ---------------------------------------------------------------------------------------------

// Pins the circle of the paper's section V, p = (2.3 - cos(pi t/5), 3.5 - sin(pi t/5), 1.5), at a
// table of times: p against the closed form (1e-15 relative to |c| ~ 4: same formula), v and a
// against central differences of p and v (h = 1e-5: truncation ~h^2 |p'''| ~ 1e-11, rounding
// ~1e-16 * 4 / h ~ 4e-11; tolerance 1e-6).
TEST(Reference, CircleMatchesPaperAndDerivatives) {
  ReferenceSpec spec;
  spec.path = PathType::kCircle;
  const double w = kPi / 5.0, h = 1e-5;
  for (double t : {0.0, 1.3, 2.5, 5.0, 7.77, 10.0}) {
    SCOPED_TRACE("t " + std::to_string(t));
    const ReferenceSample r = evaluate_reference(spec, t);
    EXPECT_TRUE(MatNear(r.p_W, Vec3(2.3 - std::cos(w * t), 3.5 - std::sin(w * t), 1.5), 1e-14));
    const ReferenceSample rp = evaluate_reference(spec, t + h), rm = evaluate_reference(spec, t - h);
    EXPECT_TRUE(MatNear(r.v_W, Vec3((rp.p_W - rm.p_W) / (2 * h)), 1e-6));
    EXPECT_TRUE(MatNear(r.a_W, Vec3((rp.v_W - rm.v_W) / (2 * h)), 1e-6));
    EXPECT_NEAR(r.v_W.norm(), w, 1e-14);          // speed r w
    EXPECT_NEAR(r.a_W.norm(), w * w, 1e-14);      // centripetal r w^2
  }
}

// Pins the quintic blend: s(0) = 0, s(1) = 1, zero rate and acceleration at both ends, both at
// the clamping branches and approaching them from inside (continuity: 1e-12 at 1e-7 from the
// end, the polynomial's values there are O(1e-14)); symmetry s(tau) + s(1 - tau) = 1; and its
// integral identities by Simpson's rule on 2000 intervals (exact for the degree-4 s'; s'' is
// cubic): int s' = 1, int s'' = 0, int s = 1/2 (1e-12). The rates are checked against
// central differences (h = 1e-5, 1e-8).
TEST(Reference, QuinticBlendEndpointsAndIntegrals) {
  EXPECT_TRUE(MatNear(quintic_blend(0.0), Vec3(0, 0, 0), 0.0));
  EXPECT_TRUE(MatNear(quintic_blend(1.0), Vec3(1, 0, 0), 0.0));
  EXPECT_TRUE(MatNear(quintic_blend(-0.5), Vec3(0, 0, 0), 0.0));
  EXPECT_TRUE(MatNear(quintic_blend(1.5), Vec3(1, 0, 0), 0.0));
  // Continuity at the ends: at eps = 1e-7 from either end the polynomial is its leading term
  // (10 eps^3, 30 eps^2, 60 eps) to 1e-6 relative (next terms are ~eps/1 smaller), plus rounding:
  // 1e-15 near 0 (tiny terms), 1e-13 near 1 (terms up to 180 cancel, ulp(180) = 2.8e-14).
  const double eps = 1e-7;
  const Vec3 lead(10 * eps * eps * eps, 30 * eps * eps, 60 * eps);
  const Vec3 s0 = quintic_blend(eps), s1 = quintic_blend(1.0 - eps);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s0[i], lead[i], 1e-6 * lead[i] + 1e-15) << "component " << i << " near 0";
    EXPECT_NEAR(s1[i], (i == 0 ? 1.0 - lead[0] : i == 1 ? lead[1] : -lead[2]), 1e-6 * lead[i] + 1e-13)
        << "component " << i << " near 1";
  }
  const int n = 2000;
  double I1 = 0, I2 = 0, I0 = 0;
  for (int i = 0; i <= n; ++i) {
    const double tau = double(i) / n, wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const Vec3 s = quintic_blend(tau);
    I0 += wgt * s.x();
    I1 += wgt * s.y();
    I2 += wgt * s.z();
    EXPECT_NEAR(s.x() + quintic_blend(1.0 - tau).x(), 1.0, 1e-14);
    if (i > 0 && i < n) {
      const double hh = 1e-5;
      EXPECT_NEAR(s.y(), (quintic_blend(tau + hh).x() - quintic_blend(tau - hh).x()) / (2 * hh), 1e-8);
      EXPECT_NEAR(s.z(), (quintic_blend(tau + hh).y() - quintic_blend(tau - hh).y()) / (2 * hh), 1e-8);
    }
  }
  const double c = 1.0 / (3.0 * n);
  EXPECT_NEAR(I1 * c, 1.0, 1e-12);
  EXPECT_NEAR(I2 * c, 0.0, 1e-12);
  EXPECT_NEAR(I0 * c, 0.5, 1e-12);
}

// Pins line and waypoints: a line sits at `from` before and at its start, reaches `to` at
// t_start + duration and stays there, at rest at both ends, and passes the midpoint at
// mid-time with peak speed 1.875 |to - from| / T (the quintic's s'(1/2) = 15/8). Waypoints:
// each keyframe position reached at its time at rest, held after the last. Tolerance 1e-14
// (exact-valued blends on O(1 m) positions).
TEST(Reference, LineAndWaypointsReachEndpoints) {
  ReferenceSpec line;
  line.path = PathType::kLine;
  line.from_W = Vec3(1.0, -2.0, 0.5);
  line.to_W = Vec3(3.0, 1.0, 1.5);
  line.t_start_s = 2.0;
  line.duration_s = 4.0;
  const Vec3 delta = line.to_W - line.from_W;
  struct Pt { double t; Vec3 p, v; };
  const std::vector<Pt> pts = {
      {0.0, line.from_W, Vec3::Zero()},
      {2.0, line.from_W, Vec3::Zero()},
      {4.0, Vec3(0.5 * (line.from_W + line.to_W)), Vec3(1.875 / 4.0 * delta)},
      {6.0, line.to_W, Vec3::Zero()},
      {9.0, line.to_W, Vec3::Zero()},
  };
  for (const Pt& q : pts) {
    SCOPED_TRACE("line t " + std::to_string(q.t));
    const ReferenceSample r = evaluate_reference(line, q.t);
    EXPECT_TRUE(MatNear(r.p_W, q.p, 1e-14));
    EXPECT_TRUE(MatNear(r.v_W, q.v, 1e-14));
  }
  ReferenceSpec wp;
  wp.path = PathType::kWaypoints;
  wp.waypoints = {{1.0, Vec3(0, 0, 1)}, {3.0, Vec3(1, 0, 1)}, {4.5, Vec3(1, 2, 1.5)}, {7.0, Vec3(-1, 0, 1)}};
  for (const Keyframe& k : wp.waypoints) {
    SCOPED_TRACE("waypoint t " + std::to_string(k.t_s));
    const ReferenceSample r = evaluate_reference(wp, k.t_s);
    EXPECT_TRUE(MatNear(r.p_W, k.value, 1e-14));
    EXPECT_TRUE(MatNear(r.v_W, Vec3::Zero(), 1e-14));
    EXPECT_TRUE(MatNear(r.a_W, Vec3::Zero(), 1e-14));
  }
  EXPECT_TRUE(MatNear(evaluate_reference(wp, 0.0).p_W, wp.waypoints.front().value, 0.0));
  EXPECT_TRUE(MatNear(evaluate_reference(wp, 20.0).p_W, wp.waypoints.back().value, 0.0));
  // Between waypoints it moves (not a step): halfway through the second leg, halfway there.
  EXPECT_TRUE(MatNear(evaluate_reference(wp, 3.75).p_W, Vec3(1, 1, 1.25), 1e-14));
}

// ---------------------------------------------------------------------------------------------
// 9. Controller scheduling
// ---------------------------------------------------------------------------------------------

Measurement HoverMeasurement(const VehicleParams& p, const Vec3& p_W) {
  Measurement m;
  m.p_W = p_W;
  const double w_hover = std::sqrt(p.mass_kg * p.gravity_m_s2 / 6.0 / p.C_L);
  m.top.rotor_speed_sum_rad_s = 3.0 * w_hover;
  m.bottom.rotor_speed_sum_rad_s = 3.0 * w_hover;
  return m;
}

// Pins time-based scheduling: step() called a second time at the same time runs nothing and
// leaves the state bit-identical (memcmp), at the first tick and at a later one, and with a
// perturbed measurement (so a re-run would show). Exact: no tolerance.
TEST(ControllerScheduling, SecondStepAtSameTimeChangesNothing) {
  const VehicleParams p = default_vehicle_params();
  const Controller c(p, ControllerSettings{});
  ReferenceSample ref;
  ref.p_W = Vec3(0.1, -0.2, 1.0);
  Measurement m = HoverMeasurement(p, Vec3(0, 0, 1));
  m.v_W = Vec3(0.05, 0.0, -0.02);
  m.w_B = Vec3(0.01, -0.02, 0.03);
  ControllerState s;
  for (double t : {0.0, 0.0123, 0.5}) {
    SCOPED_TRACE("t " + std::to_string(t));
    EXPECT_TRUE(c.step(t, m, ref, s));
    const ControllerState before = s;
    EXPECT_FALSE(c.step(t, m, ref, s));
    EXPECT_EQ(std::memcmp(&before, &s, sizeof(ControllerState)), 0);
  }
}

// Pins the loop rates: at 200/500/1000 Hz, stepping at 1 kHz for 1 s (t = k ms, k = 0..999) runs
// the position loop 200, the attitude loop 500 and the frame loop 1000 times (count changes of
// last_tick[i]); the same with time accumulated as t += 1e-3 (its rounding is what the 1e-9 in
// tick_index absorbs) and at 2 kHz stepping (frame loop still 1000). Exact counts, and each
// loop runs at exactly the steps where t is a multiple of its period.
TEST(ControllerScheduling, LoopRatesByTime) {
  const VehicleParams p = default_vehicle_params();
  const Controller c(p, ControllerSettings{});
  const ReferenceSample ref;
  const Measurement m = HoverMeasurement(p, Vec3::Zero());
  struct Case { const char* name; double dt; bool accumulate; };
  for (const Case& k : {Case{"1 kHz, t = k dt", 1e-3, false}, Case{"1 kHz, t += dt", 1e-3, true},
                        Case{"2 kHz, t = k dt", 5e-4, false}, Case{"2 kHz, t += dt", 5e-4, true}}) {
    SCOPED_TRACE(k.name);
    ControllerState s;
    const double rates[3] = {200.0, 500.0, 1000.0};
    int runs[3] = {0, 0, 0};
    const int steps = static_cast<int>(std::lround(1.0 / k.dt));
    double t = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double ti = k.accumulate ? t : i * k.dt;
      const double last[3] = {s.last_tick[0], s.last_tick[1], s.last_tick[2]};
      c.step(ti, m, ref, s);
      for (int j = 0; j < 3; ++j) {
        const bool ran = s.last_tick[j] != last[j];
        runs[j] += ran;
        // Each loop runs exactly at the steps on its period boundaries (t = n / rate), not one
        // step late because t * rate rounded just below an integer.
        const int steps_per_period = static_cast<int>(std::lround(1.0 / (rates[j] * k.dt)));
        EXPECT_EQ(ran, i % steps_per_period == 0) << "loop " << j << " at step " << i << " t " << ti;
      }
      t += k.dt;
    }
    EXPECT_EQ(runs[0], 200);
    EXPECT_EQ(runs[1], 500);
    EXPECT_EQ(runs[2], 1000);
  }
}

// Pins that ControllerState is a plain bag of doubles that can be copied by bytes: the static
// asserts, and a memcpy round trip through a double buffer mid-flight gives a state whose
// continuation is bit-identical to the original's (a forked simulation continues exactly).
TEST(ControllerScheduling, StateMemcpyRoundTrip) {
  static_assert(std::is_trivially_copyable_v<ControllerState>);
  static_assert(sizeof(ControllerState) == kControllerStateDoubles * sizeof(double));
  const VehicleParams p = default_vehicle_params();
  const Controller c(p, ControllerSettings{});
  ReferenceSpec spec;
  spec.path = PathType::kCircle;
  Measurement m = HoverMeasurement(p, Vec3(1.3, 3.5, 1.4));
  m.w_B = Vec3(0.02, -0.01, 0.0);
  ControllerState a;
  for (int i = 0; i < 137; ++i) c.step(i * 1e-3, m, evaluate_reference(spec, i * 1e-3), a);
  std::vector<double> buf(kControllerStateDoubles);
  std::memcpy(buf.data(), &a, sizeof(ControllerState));
  ControllerState b;
  std::memcpy(static_cast<void*>(&b), buf.data(), sizeof(ControllerState));
  ASSERT_EQ(std::memcmp(&a, &b, sizeof(ControllerState)), 0);
  for (int i = 137; i < 300; ++i) {
    c.step(i * 1e-3, m, evaluate_reference(spec, i * 1e-3), a);
    c.step(i * 1e-3, m, evaluate_reference(spec, i * 1e-3), b);
  }
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(ControllerState)), 0);
  // The state did evolve (the round trip is not of a default state): integrators are non-zero.
  EXPECT_NE(a.body.velocity[0].integral, 0.0);
  EXPECT_NE(a.top.rate[0].prev_measurement + a.body.rate[0].integral, 0.0);
}

// Pins hover: level, at the reference, at rest, rotors at the hover speed: tilt references 0,
// six equal thrusts summing to m g (1e-9 relative: no internal cancellation; a canted design
// would need m g / cos alpha), frame thrust references m g / 2, no saturation flags, and
// u_i = sqrt(f_i / C_L) / omega_max (1e-12).
TEST(ControllerScheduling, HoverGivesSixEqualThrustsSummingToWeight) {
  const VehicleParams p = default_vehicle_params();
  const Controller c(p, ControllerSettings{});
  const double mg = p.mass_kg * p.gravity_m_s2;
  ReferenceSample ref;
  ref.p_W = Vec3(2.3, 3.5, 1.5);
  const Measurement m = HoverMeasurement(p, ref.p_W);
  ControllerState s;
  for (int i = 0; i < 50; ++i) c.step(i * 1e-3, m, ref, s);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.tilt_ref_rad[i], 0.0, 1e-15) << "tilt ref " << i;
  EXPECT_NEAR(s.frame_thrust_ref_N[0], mg / 2, 1e-9 * mg);
  EXPECT_NEAR(s.frame_thrust_ref_N[1], mg / 2, 1e-9 * mg);
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) {
    sum += s.thrust_cmd_N[i];
    EXPECT_NEAR(s.thrust_cmd_N[i], mg / 6, 1e-9 * mg) << "rotor " << i + 1;
    EXPECT_NEAR(s.u[i], std::sqrt(s.thrust_cmd_N[i] / p.C_L) / p.omega_max_rad_s, 1e-12) << "rotor " << i + 1;
  }
  EXPECT_NEAR(sum, mg, 1e-9 * mg);
  EXPECT_EQ(s.lateral_scale, 1.0);
  EXPECT_EQ(s.torque_scale, 1.0);
  EXPECT_EQ(s.yaw_limited, 0.0);
  EXPECT_EQ(s.mixer_saturated, 0.0);
}

// ---------------------------------------------------------------------------------------------
// 10. Frame torque feedforward
// ---------------------------------------------------------------------------------------------

// Pins the drag share on the outer hinge: with alpha = 0, w = 0 and pitch theta, the rotors
// must give tau_x = spin kappa T tan(theta) (DESIGN.md: kappa T tan theta for the top frame,
// the opposite sign for the bottom, which spins the other way) and tau_y = 0; none with the
// drag feedforward off. Table over theta in +-20 deg. Tolerance 1e-15: one tan and two products
// on values ~1e-2.
TEST(FrameController, DragShareOnOuterHinge) {
  const VehicleParams p = default_vehicle_params();
  const double T = 4.0;
  for (bool top : {true, false}) {
    const FrameGeometry& g = top ? p.top : p.bottom;
    for (double th : {-20.0, -7.0, 0.0, 5.0, 18.0}) {
      SCOPED_TRACE(std::string(top ? "top" : "bottom") + " theta " + std::to_string(th));
      const Vec2 tau = frame_torque_for_acceleration(g, p.kappa_m, th * kDeg, T, Vec3::Zero(), Vec3::Zero(),
                                                     Vec3(0, 0, 0.02), true, true);
      EXPECT_NEAR(tau.x(), g.spin * p.kappa_m * T * std::tan(th * kDeg), 1e-15);
      EXPECT_NEAR(tau.y(), 0.0, 1e-15);
      const Vec2 off = frame_torque_for_acceleration(g, p.kappa_m, th * kDeg, T, Vec3::Zero(), Vec3::Zero(),
                                                     Vec3(0, 0, 0.02), true, false);
      EXPECT_TRUE(MatNear(off, Vec2::Zero(), 0.0));
    }
  }
}

// Pins the gyroscopic and Euler terms against hand derivation, N = J alpha + w x (J w + h):
//  - w_F = (wx, wy, 0), h = (0, 0, H), J_F = diag(a, a, c), theta = 0, alpha = 0:
//    w x J w = (0, 0, 0) for Jxx = Jyy, w x h = (wy H, -wx H, 0) -> tau = (wy H, -wx H);
//    with gyro_ff off -> 0;
//  - at pitch theta with drag: tau_x = wy H + tan(theta) (N_z + spin kappa T), N_z = 0 here;
//  - J = diag(1, 2, 3) e-3, w = (wx, wy, wz), alpha = (ax, ay, az), h = (0, 0, H), theta:
//    N = (1e-3 ax + (3-2)e-3 wy wz + wy H, 2e-3 ay + (1-3)e-3 wz wx - wx H, 3e-3 az + (2-1)e-3 wx wy)
//    tau = (N_x + tan(theta) (N_z + spin kappa T), N_y).
// Tolerance 1e-15: sums of products of values <= 1e-1.
TEST(FrameController, GyroscopicAndEulerTerms) {
  const VehicleParams p = default_vehicle_params();
  const double wx = 0.7, wy = -1.3, H = 0.021, T = 3.5;
  FrameGeometry g = p.top;
  {
    const Vec2 tau = frame_torque_for_acceleration(g, p.kappa_m, 0.0, T, Vec3::Zero(), Vec3(wx, wy, 0),
                                                   Vec3(0, 0, H), true, true);
    EXPECT_TRUE(MatNear(tau, Vec2(wy * H, -wx * H), 1e-15));
    const Vec2 off = frame_torque_for_acceleration(g, p.kappa_m, 0.0, T, Vec3::Zero(), Vec3(wx, wy, 0),
                                                   Vec3(0, 0, H), false, true);
    EXPECT_TRUE(MatNear(off, Vec2::Zero(), 1e-18));
  }
  {
    const double th = 12.0 * kDeg;
    const Vec2 tau = frame_torque_for_acceleration(g, p.kappa_m, th, T, Vec3::Zero(), Vec3(wx, wy, 0),
                                                   Vec3(0, 0, H), true, true);
    EXPECT_TRUE(MatNear(tau, Vec2(wy * H + std::tan(th) * (g.spin * p.kappa_m * T), -wx * H), 1e-15));
  }
  for (bool top : {true, false}) {
    SCOPED_TRACE(top ? "top" : "bottom");
    g = top ? p.top : p.bottom;
    g.J_F = Vec3(1e-3, 2e-3, 3e-3).asDiagonal();
    const double wz = 0.4, ax = 2.0, ay = -3.0, az = 1.5, th = -9.0 * kDeg;
    const double Hs = g.spin * H;
    const Vec3 N(1e-3 * ax + 1e-3 * wy * wz + wy * Hs, 2e-3 * ay - 2e-3 * wz * wx - wx * Hs,
                 3e-3 * az + 1e-3 * wx * wy);
    const Vec2 tau = frame_torque_for_acceleration(g, p.kappa_m, th, T, Vec3(ax, ay, az), Vec3(wx, wy, wz),
                                                   Vec3(0, 0, Hs), true, true);
    EXPECT_TRUE(MatNear(tau, Vec2(N.x() + std::tan(th) * (N.z() + g.spin * p.kappa_m * T), N.y()), 1e-15));
  }
}

}  // namespace
}  // namespace dualhex::control

// ---------------------------------------------------------------------------------------
// The loop scheduler (loop_schedule.h) over an hour of MuJoCo-style time, t += dt.

TEST(LoopSchedule, EveryLoopTicksOncePerPeriodOverAnHour) {
  using dualhex::control::step_time;
  using dualhex::control::tick_index;
  const double dt = 0.001;
  double t = 0.0;
  long bad_1k = 0, bad_200 = 0, raw_skips = 0;
  for (long k = 1; k <= 3600000; ++k) {
    t += dt;  // what mj_step does to d->time
    const double ts = step_time(t, dt);
    bad_1k += tick_index(ts, 1000.0) != static_cast<double>(k);
    bad_200 += tick_index(ts, 200.0) != static_cast<double>(k / 5);
    // The rule before the fix: floor(t * rate + 1e-9) on the accumulated time.
    raw_skips += std::floor(t * 1000.0 + 1e-9) != static_cast<double>(k);
  }
  // Exact: the step index is recovered from the accumulated time and a loop ticks at its
  // boundary, never one step early or late.
  EXPECT_EQ(bad_1k, 0);
  EXPECT_EQ(bad_200, 0);
  // Not vacuous: the accumulated time alone misses ticks (the first at k = 11621).
  EXPECT_GT(raw_skips, 0);
  // RK4's mid-step stage belongs to the step it starts from.
  EXPECT_EQ(step_time(5 * dt + 0.5 * dt, dt), 5 * dt);
}

// The inverse of the Euler-rate map: a round trip is the identity (1e-12: round-off of a 3x3
// solve at angles within the envelope).
TEST(BodyController, EulerRatesFromBodyRateInvertsTheMap) {
  using dualhex::control::Vec3;
  const Vec3 e(0.3, -0.25, 2.0), de(0.7, -1.1, 0.4);
  const Vec3 w = dualhex::control::body_rate_from_euler_rates(e, de);
  EXPECT_LE((dualhex::control::euler_rates_from_body_rate(e, w) - de).norm(), 1e-12);
  EXPECT_GT((w - de).norm(), 0.1);  // not vacuous: the map is not the identity here
}
