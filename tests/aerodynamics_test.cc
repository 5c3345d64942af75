// Known answers for the pure rotor / airframe aerodynamics of physics/aerodynamics.h.
#include "dualhex/physics/aerodynamics.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dualhex/controller/geometry.h"
#include "dualhex/physics/propulsion_data.h"

namespace dualhex::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 0.05334;       // m, APC 4.2x4 radius (models/README.md)
constexpr double kRho = 1.225;
constexpr double kHoverThrust = 1.307;  // N per rotor
constexpr double kDeg = kPi / 180.0;
// Closed-form results computed in double: only rounding separates them from the model.
constexpr double kRound = 1e-12;

// Lens area of two circles (radii a, b, centres d apart), written out independently of the model
// for the equal-radius case: 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2).
double equal_lens_fraction(double d, double r) {
  return (2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d)) /
         (kPi * r * r);
}

TEST(Aerodynamics, HoverInducedVelocity) {
  const double vh = induced_velocity_hover_m_s(kHoverThrust, kR, kRho);
  EXPECT_NEAR(vh, std::sqrt(kHoverThrust / (2.0 * kRho * kPi * kR * kR)), kRound);
  EXPECT_NEAR(vh, 7.73, 0.01);  // the figure quoted in the header (2 decimals)
  EXPECT_EQ(induced_velocity_hover_m_s(0.0, kR, kRho), 0.0);
  EXPECT_EQ(induced_velocity_hover_m_s(-1.0, kR, kRho), 0.0);
}

TEST(Aerodynamics, OverlapFractionAgainstHandGeometry) {
  // Apart, touching: nothing covered (exact).
  EXPECT_EQ(disc_overlap_fraction(0.3, 0.1, 0.1), 0.0);
  EXPECT_EQ(disc_overlap_fraction(0.2, 0.1, 0.1), 0.0);
  // Concentric equal circles: all of it; a smaller circle inside: (rw / r)^2.
  EXPECT_NEAR(disc_overlap_fraction(0.0, 1.0, 1.0), 1.0, kRound);
  EXPECT_NEAR(disc_overlap_fraction(0.2, 0.5, 1.0), 0.25, kRound);
  EXPECT_NEAR(disc_overlap_fraction(0.0, kR / std::sqrt(2.0), kR), 0.5, kRound);  // coaxial far wake
  // A bigger circle covering the whole disc.
  EXPECT_NEAR(disc_overlap_fraction(0.1, 2.0, 1.0), 1.0, kRound);
  // Equal circles at half-radius and at one-radius offset: the lens formula by hand,
  // 2 acos(0.25) - 0.25 sqrt(3.75) = 2.1521093 -> 0.685038; 2 pi / 3 - sqrt(3) / 2 -> 0.391002.
  EXPECT_NEAR(disc_overlap_fraction(0.5, 1.0, 1.0), equal_lens_fraction(0.5, 1.0), kRound);
  EXPECT_NEAR(disc_overlap_fraction(0.5, 1.0, 1.0), 0.685038, 1e-6);  // 6 digits by hand
  EXPECT_NEAR(disc_overlap_fraction(1.0, 1.0, 1.0), (2.0 * kPi / 3.0 - std::sqrt(3.0) / 2.0) / kPi,
              kRound);
  // Unequal circles: r = 1, rw = 1/sqrt(2), d = 1. The lens by the general formula, written out:
  // r^2 acos((d^2 + r^2 - rw^2) / 2dr) + rw^2 acos((d^2 + rw^2 - r^2) / 2d rw) - 0.5 sqrt(k).
  {
    const double r = 1.0, rw = 1.0 / std::sqrt(2.0), d = 1.0;
    const double k = (-d + r + rw) * (d + r - rw) * (d - r + rw) * (d + r + rw);
    const double lens = r * r * std::acos((d * d + r * r - rw * rw) / (2 * d * r)) +
                        rw * rw * std::acos((d * d + rw * rw - r * r) / (2 * d * rw)) -
                        0.5 * std::sqrt(k);
    EXPECT_NEAR(disc_overlap_fraction(d, rw, r), lens / kPi, kRound);
    // The fraction is of the disc (r), not of the wake: swapping the radii scales by (r / rw)^2.
    EXPECT_NEAR(disc_overlap_fraction(d, r, rw), lens / (kPi * rw * rw), kRound);
  }
  // Continuity at the edges of the three branches (no jump larger than the step's own change).
  EXPECT_NEAR(disc_overlap_fraction(1.0 - 1e-9, 0.5, 0.5), 0.0, 1e-6);
  EXPECT_NEAR(disc_overlap_fraction(0.5 + 1e-9, 0.5, 1.0), 0.25, 1e-6);
}

TEST(Aerodynamics, InterferenceFactorNoPartialFull) {
  // No overlap: exactly free air.
  const InterferenceFactor none = interference_factor(0.0);
  EXPECT_EQ(none.thrust, 1.0);
  EXPECT_EQ(none.torque, 1.0);
  // Full immersion: the model's stated values t_w = inflow_thrust_factor(2 v_h, 0, v_h) and
  // q_w = 1 - FM + FM t_w Lambda_w (header).
  const double vh = 7.73;
  const double t_w = inflow_thrust_factor(2.0 * vh, 0.0, vh);
  const double L_w = inflow_ratio(2.0 * vh, 0.0, vh);
  const PropConstants& prop = propulsion_data().prop;
  const double fm = std::pow(prop.C_T, 1.5) / (std::sqrt(kPi / 2.0) * prop.C_P);
  const double q_w = 1.0 - fm + fm * t_w * L_w;
  const InterferenceFactor full = interference_factor(1.0);
  EXPECT_NEAR(full.thrust, t_w, kRound);
  EXPECT_NEAR(full.torque, q_w, kRound);
  // The header's rounded figures (3 decimals).
  EXPECT_NEAR(fm, 0.342, 5e-4);
  EXPECT_NEAR(full.thrust, 0.475, 5e-4);
  EXPECT_NEAR(full.torque, 1.017, 5e-4);
  // Partial: linear in the covered area; the coaxial case (half the disc) 0.737 / 1.009.
  const InterferenceFactor half = interference_factor(0.5);
  EXPECT_NEAR(half.thrust, 1.0 - 0.5 * (1.0 - t_w), kRound);
  EXPECT_NEAR(half.torque, 1.0 - 0.5 * (1.0 - q_w), kRound);
  EXPECT_NEAR(half.thrust, 0.737, 5e-4);
  EXPECT_NEAR(half.torque, 1.009, 5e-4);
  const InterferenceFactor partial = interference_factor(0.3);
  EXPECT_NEAR(partial.thrust, 1.0 - 0.3 * (1.0 - t_w), kRound);
  // Clamped outside 0..1 (the caller sums several wakes).
  EXPECT_EQ(interference_factor(1.7).thrust, full.thrust);
  EXPECT_EQ(interference_factor(-0.2).thrust, 1.0);
  // Torque per thrust of the immersed part about doubles (q_w / t_w).
  EXPECT_GT(q_w / t_w, 2.0);
  // A slower slipstream (the upper rotor throttled back) costs less.
  EXPECT_GT(interference_factor(1.0, 1.0).thrust, full.thrust);
  EXPECT_LT(interference_factor(1.0, 1.0).thrust, 1.0);
  std::printf("interference: FM %.4f  full %.4f / %.4f  half %.4f / %.4f  (thrust / torque)\n", fm,
              full.thrust, full.torque, half.thrust, half.torque);
}

TEST(Aerodynamics, InflowThrustFactor) {
  const double vh = 7.73;
  // Hover: exactly 1.
  EXPECT_EQ(inflow_thrust_factor(0.0, 0.0, vh), 1.0);
  EXPECT_EQ(inflow_thrust_factor(1.0, 2.0, 0.0), 1.0);  // rotor stopped: no change
  // Climb loses thrust, descent gains (same rotor speed).
  EXPECT_LT(inflow_thrust_factor(1.0, 0.0, vh), 1.0);
  EXPECT_GT(inflow_thrust_factor(-1.0, 0.0, vh), 1.0);
  // Continuity at hover and the slope -1 / (2p - 1) of the climb solution (header): a central
  // difference over +-1e-4 v_h; the second derivative is O(1), so the error is ~1e-8.
  const double p = prop_pitch_inflow_ratio();
  EXPECT_NEAR(inflow_thrust_factor(1.0, 0.0, vh), 0.976, 5e-4);  // header: -2.4 % at 1 m/s
  EXPECT_NEAR(p, 3.311, 5e-4);
  const double h = 1e-4 * vh;
  const double slope = (inflow_thrust_factor(h, 0.0, vh) - inflow_thrust_factor(-h, 0.0, vh)) /
                       (2.0 * h / vh);
  EXPECT_NEAR(slope, -1.0 / (2.0 * p - 1.0), 1e-6);
  // The closed form of the pure-climb case: t = s^2 - u^2/4, s the positive root of
  // (p-1) s^2 + s - [(p-1) u^2/4 + p - u/2] = 0. Bisection to 2^-60 of the bracket: 1e-12.
  for (double u : {0.25, 1.0, 2.0}) {
    const double c = (p - 1.0) * u * u / 4.0 + p - u / 2.0;
    const double s = (-1.0 + std::sqrt(1.0 + 4.0 * (p - 1.0) * c)) / (2.0 * (p - 1.0));
    EXPECT_NEAR(inflow_thrust_factor(u * vh, 0.0, vh), s * s - u * u / 4.0, 1e-12) << u;
  }
  // In-plane speed: translational lift (thrust up), monotone in the speed, symmetric in sign.
  const double t1 = inflow_thrust_factor(0.0, vh, vh);
  EXPECT_NEAR(t1, 1.089, 5e-4);  // header: +8.9 % at w = 1
  EXPECT_GT(inflow_thrust_factor(0.0, 2.0 * vh, vh), t1);
  EXPECT_EQ(inflow_thrust_factor(0.0, -vh, vh), t1);
  // Clamps: beyond 3 v_h of climb and 0.5 v_h of descent the factor stops changing.
  EXPECT_EQ(inflow_thrust_factor(5.0 * vh, 0.0, vh), inflow_thrust_factor(3.0 * vh, 0.0, vh));
  EXPECT_EQ(inflow_thrust_factor(-2.0 * vh, 0.0, vh), inflow_thrust_factor(-0.5 * vh, 0.0, vh));
  EXPECT_GE(inflow_thrust_factor(3.0 * vh, 0.0, vh), 0.0);
  std::printf("inflow: p %.4f  slope %.4f  climb 1 m/s %.4f  descent 1 m/s %.4f  w=1 %.4f  "
              "descent 0.5 v_h %.4f  climb 3 v_h %.4f\n",
              p, slope, inflow_thrust_factor(1.0, 0.0, vh), inflow_thrust_factor(-1.0, 0.0, vh), t1,
              inflow_thrust_factor(-0.5 * vh, 0.0, vh), inflow_thrust_factor(3.0 * vh, 0.0, vh));
}

// The geometry: top frame pitched theta about its pivot (0, 0, 0.2), bottom frame level
// with its pivot at (0, 0, -0.2). Returns the crossing of rotor `top_r`'s wake with the bottom
// plane, hovering in still air.
WakeCrossing top_wake_at_bottom(const Vec2& top_r, double pitch_rad, double roll_rad = 0.0) {
  const Mat3 R = control::frame_rotation(roll_rad, pitch_rad);
  const Vec3 pivot(0.0, 0.0, 0.2);
  const Vec3 pos = pivot + R * Vec3(top_r.x(), top_r.y(), 0.0);
  const Vec3 axis = R * Vec3::UnitZ();
  const double vh = induced_velocity_hover_m_s(kHoverThrust, kR, kRho);
  return wake_at_plane(pos, axis, kR, vh, Vec3::Zero(), Vec3(0.0, 0.0, -0.2), Vec3::UnitZ());
}

TEST(Aerodynamics, WakeCrossingPitchedTopFrame) {
  const double d = 0.12;
  const Vec2 r1(d / 2.0, d * std::sqrt(3.0) / 2.0);  // top rotor 1
  const Vec2 r5(-d / 2.0, d * std::sqrt(3.0) / 2.0);  // bottom rotor 5
  // Level: straight down, 0.4 m; radius by the contraction law at s = 0.4.
  {
    const WakeCrossing w = top_wake_at_bottom(r1, 0.0);
    ASSERT_TRUE(w.reaches);
    EXPECT_NEAR(w.centre.x(), r1.x(), kRound);
    EXPECT_NEAR(w.centre.y(), r1.y(), kRound);
    EXPECT_NEAR(w.centre.z(), -0.2, kRound);
    const double s = 0.4;
    EXPECT_NEAR(w.radius_m, kR / std::sqrt(1.0 + s / std::sqrt(s * s + kR * kR)), kRound);
    EXPECT_NEAR(w.radius_m / kR, 0.7087, 1e-4);  // header figure
    // No overlap with bottom rotor 5 (centres 0.12 m apart > R + R_w = 0.091 m).
    EXPECT_EQ(disc_overlap_fraction((w.centre.head<2>() - r5).norm(), w.radius_m, kR), 0.0);
  }
  // Pitched: still air, so the centre line is the straight axis; the crossing by hand:
  // rotor at (x cos th, y, 0.2 - x sin th), moving along -(sin th, 0, cos th) down to z = -0.2:
  // x_c = x cos th - (0.4 - x sin th) tan th.  At 17 deg: x_c = -0.0595 m, 0.45 mm from rotor 5.
  // Tolerance: the straight-line case is integrated exactly; rounding of the interpolation only.
  auto hand_x = [&](double th) {
    return r1.x() * std::cos(th) - (0.4 - r1.x() * std::sin(th)) * std::tan(th);
  };
  double offset5 = 0.0, offset17 = 0.0, overlap5 = 0.0, overlap17 = 0.0, onset = -1.0;
  for (double deg : {5.0, 17.0}) {
    const double th = deg * kDeg;
    const WakeCrossing w = top_wake_at_bottom(r1, th);
    ASSERT_TRUE(w.reaches);
    EXPECT_NEAR(w.centre.x(), hand_x(th), 1e-12) << deg;
    EXPECT_NEAR(w.centre.y(), r1.y(), 1e-12) << deg;
    EXPECT_NEAR(w.centre.z(), -0.2, 1e-12) << deg;
    const double s = (0.4 - r1.x() * std::sin(th)) / std::cos(th);  // along the axis
    EXPECT_NEAR(w.radius_m, kR / std::sqrt(1.0 + s / std::sqrt(s * s + kR * kR)), 1e-12);
    const double off = (w.centre.head<2>() - r5).norm();
    const double ov = disc_overlap_fraction(off, w.radius_m, kR);
    (deg == 5.0 ? offset5 : offset17) = off;
    (deg == 5.0 ? overlap5 : overlap17) = ov;
  }
  EXPECT_NEAR(offset17, 0.00045, 0.00005);  // "almost exactly on rotor 5": under half a mm
  EXPECT_GT(overlap5, 0.0);                 // at 5 deg the edges already overlap
  EXPECT_NEAR(overlap17, 0.5, 0.01);        // the whole contracted wake on the disc: (R_w / R)^2
  // Onset: the smallest pitch (0.01 deg steps) with any overlap.
  for (int i = 0; i <= 2000; ++i) {
    const double th = 0.01 * i * kDeg;
    const WakeCrossing w = top_wake_at_bottom(r1, th);
    if (disc_overlap_fraction((w.centre.head<2>() - r5).norm(), w.radius_m, kR) > 0.0) {
      onset = 0.01 * i;
      break;
    }
  }
  EXPECT_GT(onset, 3.0);
  EXPECT_LT(onset, 5.0);
  // Rotor 3 mirrors rotor 1 onto rotor 6; negative pitch moves the wakes away from every
  // bottom rotor (rotor 4 stays >= 0.104 m off).
  {
    const WakeCrossing w3 = top_wake_at_bottom(Vec2(r1.x(), -r1.y()), 17.0 * kDeg);
    EXPECT_NEAR((w3.centre.head<2>() - Vec2(r5.x(), -r5.y())).norm(), offset17, 1e-12);
    const WakeCrossing wn = top_wake_at_bottom(r1, -17.0 * kDeg);
    const Vec2 r4(d, 0.0);
    EXPECT_GT((wn.centre.head<2>() - r4).norm(), 0.1);
  }
  const InterferenceFactor f17 = interference_factor(overlap17);
  std::printf("wake rotor1 -> rotor5: offset %.5f m at 5 deg (overlap %.4f), %.5f m at 17 deg "
              "(overlap %.4f, factor %.4f / %.4f), onset %.2f deg\n",
              offset5, overlap5, offset17, overlap17, f17.thrust, f17.torque, onset);
}

TEST(Aerodynamics, WakeSkewAndFailureModes) {
  const double vh = 7.73;
  const Vec3 pos(0.0, 0.0, 0.2), axis = Vec3::UnitZ();
  const Vec3 plane_p(0.0, 0.0, -0.2), plane_n = Vec3::UnitZ();
  // Air moving +x relative to the rotor (the vehicle flies -x): the wake is carried +x by
  // V tau, tau = integral_0^0.4 ds / w(s) (hover: w = v_i (1 + s / sqrt(s^2 + R^2))); reference by
  // Simpson's rule on 4000 intervals (error ~1e-13). The model's midpoint rule in R/8 steps:
  // within 1e-5 m (its error is ~ds^2 / 24 times the integrand's second derivative).
  const double V = 2.0;
  const WakeCrossing w = wake_at_plane(pos, axis, kR, vh, Vec3(V, 0.0, 0.0), plane_p, plane_n);
  ASSERT_TRUE(w.reaches);
  auto inv_w = [&](double s) { return 1.0 / (vh * (1.0 + s / std::sqrt(s * s + kR * kR))); };
  const int n = 4000;
  double tau = inv_w(0.0) + inv_w(0.4);
  for (int i = 1; i < n; ++i) tau += (i % 2 ? 4.0 : 2.0) * inv_w(0.4 * i / n);
  tau *= 0.4 / n / 3.0;
  EXPECT_NEAR(w.centre.x(), V * tau, 1e-5);
  EXPECT_GT(w.centre.x(), V * 0.4 / (2.0 * vh));  // slower than the far wake near the disc
  EXPECT_NEAR(w.centre.z(), -0.2, 1e-12);
  // Climb inflow (air moving down through the rotor) shortens the skew and widens the wake.
  const WakeCrossing wc = wake_at_plane(pos, axis, kR, vh, Vec3(V, 0.0, -3.0), plane_p, plane_n);
  ASSERT_TRUE(wc.reaches);
  EXPECT_LT(wc.centre.x(), w.centre.x());
  EXPECT_GT(wc.radius_m, w.radius_m);
  // Rotor stopped, air blowing up faster than the induced velocity, plane above the rotor:
  // no crossing.
  EXPECT_FALSE(wake_at_plane(pos, axis, kR, 0.0, Vec3::Zero(), plane_p, plane_n).reaches);
  EXPECT_FALSE(wake_at_plane(pos, axis, kR, vh, Vec3(0, 0, 1.5 * vh), plane_p, plane_n).reaches);
  EXPECT_FALSE(
      wake_at_plane(pos, axis, kR, vh, Vec3::Zero(), Vec3(0, 0, 0.6), plane_n).reaches);
  // A strong crosswind (10 m/s) sweeps the wake 0.28 m sideways: still reaches (the plane is
  // infinite), beyond any bottom rotor.
  const WakeCrossing ws = wake_at_plane(pos, axis, kR, vh, Vec3(10.0, 0, 0), plane_p, plane_n);
  ASSERT_TRUE(ws.reaches);
  EXPECT_GT(ws.centre.x(), 0.25);
}

TEST(Aerodynamics, GroundEffectThreeHeights) {
  // Cheeseman-Bennett, 1 / (1 - (R / 4z)^2): at z = R, 2R and 0.11 m (the bottom rotors standing).
  EXPECT_NEAR(ground_effect_factor(kR, kR), 16.0 / 15.0, kRound);
  EXPECT_NEAR(ground_effect_factor(2.0 * kR, kR), 64.0 / 63.0, kRound);
  const double q = kR / (4.0 * 0.11);
  EXPECT_NEAR(ground_effect_factor(0.11, kR), 1.0 / (1.0 - q * q), kRound);
  EXPECT_NEAR(ground_effect_factor(0.11, kR), 1.015, 5e-4);  // header: +1.5 %
  // Far away 1; clamped at z = R / 2 (4/3), also for z <= 0.
  EXPECT_NEAR(ground_effect_factor(100.0, kR), 1.0, 1e-7);
  EXPECT_NEAR(ground_effect_factor(0.5 * kR, kR), 4.0 / 3.0, kRound);
  EXPECT_EQ(ground_effect_factor(0.1 * kR, kR), ground_effect_factor(0.5 * kR, kR));
  EXPECT_EQ(ground_effect_factor(-1.0, kR), ground_effect_factor(0.5 * kR, kR));
  // Monotone: nearer is more.
  EXPECT_GT(ground_effect_factor(0.08, kR), ground_effect_factor(0.11, kR));
}

TEST(Aerodynamics, HForceSignAndSize) {
  const double c_h = h_force_coefficient();
  // The documented value: Foerster's 10.2506e-7 kg/rad scaled by (0.05334 / 0.0225)^3.
  EXPECT_NEAR(c_h, 10.2506e-7 * std::pow(kR / 0.0225, 3), 1e-12);
  EXPECT_NEAR(c_h, 1.366e-5, 5e-9);
  // Tilted rotor axis, velocity with an axial part: the force is minus c_h |w| times the
  // in-plane part exactly, orthogonal to the axis, opposing the motion.
  const Vec3 axis = Vec3(std::sin(0.3), 0.0, std::cos(0.3));
  const Vec3 v(3.0, -1.0, 2.0);
  const double omega = 1582.0;
  const Vec3 f = rotor_h_force(axis, v, omega, c_h);
  const Vec3 v_inplane = v - v.dot(axis) * axis;
  EXPECT_NEAR((f + c_h * omega * v_inplane).norm(), 0.0, kRound);
  EXPECT_NEAR(f.dot(axis), 0.0, kRound);
  EXPECT_LT(f.dot(v), 0.0);
  // Spin direction does not matter; the axis need not be unit.
  EXPECT_NEAR((rotor_h_force(axis, v, -omega, c_h) - f).norm(), 0.0, kRound);
  EXPECT_NEAR((rotor_h_force(2.5 * axis, v, omega, c_h) - f).norm(), 0.0, kRound);
  // Size at a known airspeed: level rotor, hover speed, 5 m/s sideways: 5 c_h w = 0.108 N.
  const Vec3 f5 = rotor_h_force(Vec3::UnitZ(), Vec3(5.0, 0.0, 0.0), omega, c_h);
  EXPECT_NEAR(f5.x(), -5.0 * c_h * omega, kRound);
  EXPECT_NEAR(f5.x(), -0.108, 5e-4);
  EXPECT_EQ(f5.y(), 0.0);
  EXPECT_EQ(f5.z(), 0.0);
  // Purely axial motion: no H-force.
  EXPECT_NEAR(rotor_h_force(Vec3::UnitZ(), Vec3(0, 0, 4.0), omega, c_h).norm(), 0.0, kRound);
  std::printf("H-force: c_h %.4e kg/rad, %.4f N per m/s at hover speed\n", c_h, c_h * omega);
}

TEST(Aerodynamics, BluffBodyDrag) {
  // 5 m/s along (3, 4, 0)/5 with CdA 0.01 m^2: |F| = 0.5 * 1.225 * 0.01 * 25 = 0.153125 N.
  const Vec3 v(3.0, 4.0, 0.0);
  const Vec3 f = bluff_body_drag(v, 0.01, kRho);
  EXPECT_NEAR(f.norm(), 0.153125, kRound);
  EXPECT_NEAR((f + 0.153125 * v / 5.0).norm(), 0.0, kRound);
  EXPECT_EQ(bluff_body_drag(Vec3::Zero(), 0.01, kRho).norm(), 0.0);
  // Axisymmetric: with equal areas the same as bluff_body_drag; along the axis only the axial
  // area, across only the in-plane one.
  EXPECT_NEAR((axisymmetric_body_drag(v, Vec3::UnitZ(), 0.01, 0.01, kRho) - f).norm(), 0.0, kRound);
  EXPECT_NEAR(axisymmetric_body_drag(Vec3(0, 0, 2.0), Vec3::UnitZ(), 0.01, 0.03, kRho).z(),
              -0.5 * kRho * 0.03 * 4.0, kRound);
  EXPECT_NEAR(axisymmetric_body_drag(Vec3(2.0, 0, 0), Vec3::UnitZ(), 0.01, 0.03, kRho).x(),
              -0.5 * kRho * 0.01 * 4.0, kRound);
}

TEST(Aerodynamics, AirframeDragAreas) {
  const AirframeDrag a = airframe_drag_areas();
  // The header's breakdown, to its rounding (5 decimals of m^2).
  EXPECT_NEAR(a.fuselage_horizontal_cda_m2, 0.01482, 1e-5);
  EXPECT_NEAR(a.fuselage_vertical_cda_m2, 0.00425, 1e-5);
  EXPECT_NEAR(a.frame_horizontal_cda_m2, 0.00207, 1e-5);
  EXPECT_NEAR(a.frame_vertical_cda_m2, 0.00555, 1e-5);
  std::printf("CdA: fuselage h %.5f v %.5f, frame h %.5f v %.5f m^2\n", a.fuselage_horizontal_cda_m2,
              a.fuselage_vertical_cda_m2, a.frame_horizontal_cda_m2, a.frame_vertical_cda_m2);
}

}  // namespace
}  // namespace dualhex::physics
