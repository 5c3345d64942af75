// The fast forms of the aerodynamics (issue 17) against their definitions: wake_at_plane must
// return bit for bit what the step-by-step integration detail::wake_at_plane_stepwise returns,
// and the one-argument interference_factor (its inflow solution solved once) what the
// two-argument form returns at the far wake. Tolerance: none (exact equality of the bits). These
// fast forms only skip work whose outcome is certain and reuse values computed with the same
// operations, so any difference is a bug, not rounding. The one exception is the inflow
// solution, Newton's method against the definition's bisection, which agrees to rounding (its
// test states the tolerance).
#include "dualhex/physics/aerodynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dualhex/physics/propulsion_data.h"
#include "dualhex/physics/types.h"

namespace dualhex::physics {
namespace {

const double kR = 0.5 * propulsion_data().prop.diameter_m;  // the tabulated radius

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

struct WakeCase {
  Vec3 pos = Vec3::Zero(), axis = Vec3::UnitZ();
  double R = 0.0, v_i = 0.0;
  Vec3 air = Vec3::Zero(), plane_point = Vec3::Zero(), plane_normal = Vec3::UnitZ();
};

std::string describe(const WakeCase& c) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "pos %.17g %.17g %.17g axis %.17g %.17g %.17g R %.17g v_i %.17g air %.17g %.17g %.17g "
                "plane %.17g %.17g %.17g normal %.17g %.17g %.17g",
                c.pos.x(), c.pos.y(), c.pos.z(), c.axis.x(), c.axis.y(), c.axis.z(), c.R, c.v_i, c.air.x(),
                c.air.y(), c.air.z(), c.plane_point.x(), c.plane_point.y(), c.plane_point.z(), c.plane_normal.x(),
                c.plane_normal.y(), c.plane_normal.z());
  return buf;
}

// True when both give the same bits; counts the cases whose wake reaches the plane.
bool same(const WakeCase& c, int* reached) {
  const WakeCrossing a = wake_at_plane(c.pos, c.axis, c.R, c.v_i, c.air, c.plane_point, c.plane_normal);
  const WakeCrossing b =
      detail::wake_at_plane_stepwise(c.pos, c.axis, c.R, c.v_i, c.air, c.plane_point, c.plane_normal);
  *reached += b.reaches;
  bool ok = a.reaches == b.reaches && bits(a.radius_m) == bits(b.radius_m);
  for (int k = 0; k < 3; ++k) ok = ok && bits(a.centre[k]) == bits(b.centre[k]);
  return ok;
}

Vec3 unit_near(std::mt19937_64& rng, const Vec3& about, double max_angle_rad) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 v;
  do v = Vec3(u(rng), u(rng), u(rng));
  while (v.norm() > 1.0 || v.norm() < 1e-3);
  const Vec3 side = (v - v.dot(about) * about);
  const double a = max_angle_rad * std::abs(u(rng));
  return side.norm() > 0 ? (std::cos(a) * about + std::sin(a) * side.normalized()) : about;
}

// The vehicle's situations: a top rotor 0.1-0.5 m above a bottom plane, both tilted up to
// 40 deg, hover to full-throttle induced velocities, still air to 15 m/s gusts from any side
// (some stop or reverse the slipstream, some sweep it past 50 R), at the tabulated radius and
// at others.
TEST(AeroFastPath, WakeAtPlaneMatchesStepwiseOnRandomFlights) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  int reached = 0, n = 0;
  for (int i = 0; i < 40000; ++i) {
    WakeCase c;
    c.R = i % 4 == 3 ? kR * (0.5 + 2.0 * unit(rng)) : kR;
    c.pos = Vec3(0.2 * u(rng), 0.2 * u(rng), 0.2 + 0.05 * u(rng));
    c.axis = unit_near(rng, Vec3::UnitZ(), 40.0 * M_PI / 180.0) * (i % 5 == 0 ? 0.5 + unit(rng) : 1.0);
    c.v_i = 0.5 + 15.0 * unit(rng);
    const double wind = i % 3 == 0 ? 0.0 : 15.0 * unit(rng);
    c.air = wind * Vec3(u(rng), u(rng), 0.5 * u(rng));
    c.plane_point = Vec3(0.2 * u(rng), 0.2 * u(rng), -0.2 + 0.2 * u(rng));
    c.plane_normal = unit_near(rng, Vec3::UnitZ(), 40.0 * M_PI / 180.0) * (i % 7 == 0 ? 2.0 : 1.0);
    ++n;
    ASSERT_TRUE(same(c, &reached)) << describe(c);
  }
  // Most wakes reach the plane; some do not (the comparison covers both outcomes).
  EXPECT_GT(reached, n / 2);
  EXPECT_LT(reached, n);
}

// Planes through the very points of the integration (f = 0 exactly, or within rounding of it,
// at a step boundary): where the scalar form cannot decide and the exact arithmetic must.
TEST(AeroFastPath, WakeAtPlaneMatchesStepwiseAtStepBoundaries) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int reached = 0;
  const double ds = kR / 8.0;
  for (int i = 0; i < 4000; ++i) {
    WakeCase c;
    c.R = kR;
    c.pos = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2);
    c.axis = unit_near(rng, Vec3::UnitZ(), 0.5);
    c.v_i = 7.73;
    c.air = i % 2 ? Vec3::Zero() : Vec3(1e-3 * u(rng), 1e-3 * u(rng), 0.0);  // straight or nearly
    const Vec3 n = c.axis.normalized();
    double s = 0.0;
    const int k = 1 + i % 120;
    for (int j = 0; j < k; ++j) s += ds;
    c.plane_point = c.pos - s * n + Vec3(0.0, 0.0, (i % 3 - 1) * 1e-17);
    c.plane_normal = i % 4 ? n : unit_near(rng, n, 0.3);
    ASSERT_TRUE(same(c, &reached)) << describe(c);
  }
  // The plane through the rotor itself, and planes along the wake (never crossed).
  WakeCase c{Vec3(0.0, 0.0, 0.2), Vec3::UnitZ(), kR, 7.73, Vec3::Zero(), Vec3(0.0, 0.0, 0.2), Vec3::UnitZ()};
  ASSERT_TRUE(same(c, &reached)) << describe(c);
  c.plane_normal = Vec3::UnitX();
  ASSERT_TRUE(same(c, &reached)) << describe(c);
  c.plane_point = Vec3(0.01, 0.0, 0.0);
  ASSERT_TRUE(same(c, &reached)) << describe(c);
  c.plane_normal = Vec3(1.0, 0.0, 1e-9);  // grazing: crosses far down
  ASSERT_TRUE(same(c, &reached)) << describe(c);
}

// One slipstream cut by several planes, near and far, in changing order, between other
// slipstreams (more of them than the fast form keeps): each cut as the definition gives it,
// however much of the slipstream's integration was done before.
TEST(AeroFastPath, WakeAtPlaneMatchesStepwiseForSharedSlipstreams) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  int reached = 0;
  std::vector<WakeCase> wakes;
  for (int w = 0; w < 12; ++w) {
    WakeCase c;
    c.R = kR;
    c.pos = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2);
    c.axis = unit_near(rng, Vec3::UnitZ(), 0.4);
    c.v_i = 5.0 + 5.0 * unit(rng);
    c.air = Vec3(3.0 * u(rng), 3.0 * u(rng), u(rng));
    wakes.push_back(c);
  }
  for (int i = 0; i < 3000; ++i) {
    WakeCase c = wakes[(i * 7 + i / 5) % (i < 1500 ? 3 : wakes.size())];
    c.plane_point = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2 - 0.02 - 1.5 * unit(rng));
    c.plane_normal = unit_near(rng, Vec3::UnitZ(), 0.5);
    ASSERT_TRUE(same(c, &reached)) << i << ": " << describe(c);
  }
  EXPECT_GT(reached, 2000);
}

// Degenerate and non-finite input: the same answer as the definition (the fast form falls back
// to it, or returns as it returns).
TEST(AeroFastPath, WakeAtPlaneMatchesStepwiseOnDegenerateInput) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  const WakeCase base{Vec3(0.0, 0.0, 0.2), Vec3::UnitZ(), kR, 7.73, Vec3(1.0, 0.5, 0.0), Vec3(0.0, 0.0, -0.2),
                      Vec3::UnitZ()};
  int reached = 0;
  for (double x : {0.0, -0.0, -1.0, 1e-300, 1e300, inf, -inf, nan}) {
    for (int field = 0; field < 8; ++field) {
      WakeCase c = base;
      switch (field) {
        case 0: c.pos.x() = x; break;
        case 1: c.axis.z() = x; break;
        case 2: c.R = x; break;
        case 3: c.v_i = x; break;
        case 4: c.air.z() = x; break;
        case 5: c.air.x() = x; break;
        case 6: c.plane_point.z() = x; break;
        default: c.plane_normal.z() = x; break;
      }
      ASSERT_TRUE(same(c, &reached)) << "field " << field << ": " << describe(c);
    }
  }
  // A slipstream that only just flows (V_d + v_i tiny): no shortcut, still the same.
  WakeCase c = base;
  c.air = Vec3(0.3, 0.0, 7.73 - 1e-9);
  ASSERT_TRUE(same(c, &reached)) << describe(c);
}

// The inflow solution: every (u, w) on a grid over and past the clamps (u in [-0.6, 3.1], w in
// [0, 4.1] in units of v_h), including the branch where the bracket starts below 0 (u < 0 with
// w > 2.87), the hover point and the clamp edges, then random points: Newton's root against the
// 60 halvings. Tolerance 2e-15 (about 9 units in the last place at Lambda = 1): both end where
// the computed f changes sign, which for a function of slope >= 1 lies within a few units in
// the last place of the root; measured, the largest difference is 4.4e-16 (2 units).
TEST(AeroFastPath, InflowSolutionNewtonAgreesWithBisection) {
  double worst = 0.0;
  auto check = [&](double u, double w) {
    double t0, l0, t1, l1;
    detail::inflow_solution(u, w, false, &t0, &l0);
    detail::inflow_solution(u, w, true, &t1, &l1);
    if (std::isnan(l0) || std::isnan(l1)) return std::isnan(l0) == std::isnan(l1) && bits(t0) == bits(t1);
    const double diff = std::max(std::abs(l1 - l0), std::abs(t1 - t0));
    worst = std::max(worst, diff);
    return diff <= 2e-15;
  };
  int n = 0;
  for (int i = 0; i <= 370; ++i)
    for (int j = 0; j <= 205; ++j, ++n) {
      const double u = -0.6 + 0.01 * i, w = 0.02 * j;
      ASSERT_TRUE(check(u, w)) << "u " << u << " w " << w;
    }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uu(-0.5, 3.0), ww(0.0, 4.0), tiny(-1e-9, 1e-9);
  for (int i = 0; i < 100000; ++i, ++n) {
    const double u = i % 10 == 0 ? tiny(rng) : uu(rng), w = i % 10 == 1 ? std::abs(tiny(rng)) : ww(rng);
    ASSERT_TRUE(check(u, w)) << "u " << u << " w " << w;
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double u : {-0.5, -0.0, 0.0, 3.0, 1e-300, -1e-300, std::nan(""), -inf, inf})
    for (double w : {0.0, 4.0, 2.87, 1e-300, std::nan(""), inf}) ASSERT_TRUE(check(u, w)) << u << " " << w;
  EXPECT_GT(n, 100000);
  std::printf("inflow: Newton against 60 halvings over %d points: largest difference %.3g\n", n, worst);
}

TEST(AeroFastPath, FarWakeInterferenceIsTheTwoArgumentForm) {
  for (double o : {-0.5, 0.0, 1e-12, 0.1, 0.25, 0.5, 0.737, 0.99, 1.0, 1.5}) {
    const InterferenceFactor a = interference_factor(o), b = interference_factor(o, 2.0);
    EXPECT_EQ(bits(a.thrust), bits(b.thrust)) << o;
    EXPECT_EQ(bits(a.torque), bits(b.torque)) << o;
  }
}

}  // namespace
}  // namespace dualhex::physics
