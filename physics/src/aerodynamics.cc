#include "dualhex/physics/aerodynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "dualhex/physics/propulsion_data.h"

namespace dualhex::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The prop's blade-element constants (aerodynamics.h, inflow_thrust_factor).
struct PropInflowConstants {
  double lambda_h;  // hover inflow ratio sqrt(C_T,heli / 2)
  double p;         // lambda_p / lambda_h
  double fm;        // figure of merit, the ideal induced share of hover power
};

PropInflowConstants make_prop_inflow_constants() {
  const PropConstants& prop = propulsion_data().prop;
  const double ct_heli = 4.0 * prop.C_T / (kPi * kPi * kPi);  // T / (rho pi R^2 (Omega R)^2)
  const double lambda_h = std::sqrt(0.5 * ct_heli);
  const double pitch_m = 4.0 * 0.0254;                         // APC 4.2x4: 4 in pitch
  const double lambda_p = pitch_m / (kPi * prop.diameter_m);   // P / (2 pi R)
  const double fm = std::pow(prop.C_T, 1.5) / (std::sqrt(kPi / 2.0) * prop.C_P);
  return {lambda_h, lambda_p / lambda_h, fm};
}

const PropInflowConstants& prop_inflow() {
  static const PropInflowConstants c = make_prop_inflow_constants();
  return c;
}

struct InflowSolution {
  double thrust_factor, total_inflow;
};

// t (p - 1) = p' - Lambda,  t = (Lambda - u) sqrt(w^2 + Lambda^2),  p' = p (1 + 1.5 lambda_h^2 w^2),
// i.e. the root of f(L) = (p - 1)(L - u) sqrt(w^2 + L^2) - (p' - L) on the bracket [u, p'] (on
// [0, p'] when that brackets a root: the branch of flow down through the disc).
// fast = false is the definition: 60 halvings of the bracket. fast = true (what the simulation
// uses, issue 17) is Newton's method on the same bracket, halving where a step would leave it.
// f rises on the bracket with slope >= 1 (below), so both end within the rounding of f of the
// one root: they agree to 4.4e-16 in Lambda and t over 176,000 points (tested, tolerance
// 2e-15), and Newton takes a few evaluations of f instead of 60.
InflowSolution solve_inflow(double u, double w, bool fast) {
  const PropInflowConstants& c = prop_inflow();
  u = std::clamp(u, -0.5, 3.0);
  w = std::clamp(w, 0.0, 4.0);
  if (u == 0.0 && w == 0.0) return {1.0, 1.0};  // hover: the exact root Lambda = 1
  const double pm1 = c.p - 1.0;
  const double pp = c.p * (1.0 + 1.5 * c.lambda_h * c.lambda_h * w * w);
  auto f = [&](double L) { return pm1 * (L - u) * std::sqrt(w * w + L * L) - (pp - L); };
  auto result = [&](double L) { return InflowSolution{std::clamp((pp - L) / pm1, 0.0, 2.0), L}; };
  // f(u) = -(pp - u) < 0 (u <= 3 < pp); f(pp) >= 0.
  double lo = u, hi = std::max(pp, u);
  if (u < 0.0 && f(0.0) <= 0.0) lo = 0.0;
  if (fast && std::isfinite(u) && std::isfinite(w)) {
    // f increases on the bracket with slope >= 1: f' = 1 + (p - 1)(w^2 + 2L^2 - uL) / sqrt(w^2 + L^2),
    // and L(2L - u) >= 0 for L >= max(u, 0) (u >= 0, or lo = 0); when u < 0 and f(0) > 0 (the
    // bracket starts at u) w > p / (0.5 (p - 1)) = 2.87, so w^2 + 2L^2 - uL >= w^2 - u^2/8 > 0.
    // So Newton converges from anywhere in the bracket once it stays there, and the bracket
    // [nlo, nhi], narrowed by the sign of each f, catches a step that would leave it.
    // Start: the hover root Lambda = 1 moved by its slope in u, (p - 1) / (2p - 1).
    double nlo = lo, nhi = hi, L = std::clamp(1.0 + u * pm1 / (2.0 * c.p - 1.0), lo, hi);
    for (int i = 0; i < 16; ++i) {
      const double fL = f(L);
      if (fL == 0.0) return result(L);
      if (fL < 0.0) nlo = L; else nhi = L;
      const double S = std::sqrt(w * w + L * L);
      const double df = S > 0.0 ? 1.0 + pm1 * (S + (L - u) * L / S) : 1.0;
      const double step = fL / df;
      const double next = L - step;
      if (!(next >= nlo && next <= nhi)) {
        L = 0.5 * (nlo + nhi);
        continue;
      }
      L = next;
      // Quadratic convergence: a step this small leaves an error far below f's rounding.
      if (std::abs(step) <= 1e-15 * (1.0 + std::abs(L))) return result(L);
    }
    // Not converged in 16 evaluations: the definition.
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (f(mid) <= 0.0) lo = mid; else hi = mid;
  }
  return result(0.5 * (lo + hi));
}

InflowSolution solve_inflow(double u, double w) { return solve_inflow(u, w, true); }

}  // namespace

double induced_velocity_hover_m_s(double thrust_N, double radius_m, double rho) {
  if (thrust_N <= 0.0 || radius_m <= 0.0 || rho <= 0.0) return 0.0;
  return std::sqrt(thrust_N / (2.0 * rho * kPi * radius_m * radius_m));
}

double wake_radius_m(double rotor_radius_m, double induced_velocity_m_s, double axial_inflow_m_s,
                     double distance_m) {
  const double R = rotor_radius_m;
  const double s = std::max(distance_m, 0.0);
  const double w = induced_velocity_m_s * (1.0 + s / std::sqrt(s * s + R * R));
  const double num = axial_inflow_m_s + induced_velocity_m_s;
  const double den = axial_inflow_m_s + w;
  if (num <= 0.0 || den <= 0.0) return 0.0;
  return R * std::sqrt(num / den);
}

namespace detail {

// What both forms of wake_at_plane start from (the same arithmetic, so the same bits): the
// unit rotor axis n and plane normal m, and the air split along n (v_down, through the disc
// along -n: climb inflow) and across it (v_lat). False when no slipstream leaves the disc.
struct WakeFrame {
  double R, v_i, v_down;
  Vec3 n, m, v_lat;
};
bool wake_frame(const Vec3& rotor_axis, double rotor_radius_m, double induced_velocity_m_s, const Vec3& air_velocity,
                const Vec3& plane_normal, WakeFrame* w) {
  const double an = rotor_axis.norm(), nn = plane_normal.norm();
  if (induced_velocity_m_s <= 0.0 || rotor_radius_m <= 0.0 || an <= 0.0 || nn <= 0.0) return false;
  w->R = rotor_radius_m;
  w->n = rotor_axis / an;
  w->m = plane_normal / nn;
  w->v_i = induced_velocity_m_s;
  w->v_down = -air_velocity.dot(w->n);
  w->v_lat = air_velocity + w->v_down * w->n;
  return w->v_down + w->v_i > 0.0;
}

// The definition of wake_at_plane (aerodynamics.h), step by step as written there: the oracle
// that the fast version below must reproduce bit for bit (tests/aero_fast_path_test.cc), and
// its fallback for non-finite input.
WakeCrossing wake_at_plane_stepwise(const Vec3& rotor_pos, const Vec3& rotor_axis, double rotor_radius_m,
                                    double induced_velocity_m_s, const Vec3& air_velocity,
                                    const Vec3& plane_point, const Vec3& plane_normal) {
  WakeCrossing out;
  WakeFrame wf;
  if (!wake_frame(rotor_axis, rotor_radius_m, induced_velocity_m_s, air_velocity, plane_normal, &wf)) return out;
  const double R = wf.R, v_i = wf.v_i, v_down = wf.v_down;
  const Vec3 &n = wf.n, &m = wf.m, &v_lat = wf.v_lat;
  auto axial_speed = [&](double s) { return v_down + v_i * (1.0 + s / std::sqrt(s * s + R * R)); };
  auto side = [&](const Vec3& p) { return m.dot(p - plane_point); };

  const double ds = R / 8.0;
  const int steps = kWakeSteps;  // 50 R
  double s = 0.0, tau = 0.0;  // tau = integral of ds / W: time of flight along the centre line
  Vec3 p = rotor_pos;
  double f = side(p);
  if (f == 0.0) {
    out.centre = p;
    out.radius_m = R;
    out.reaches = true;
    return out;
  }
  for (int k = 0; k < steps; ++k) {
    const double W = axial_speed(s + 0.5 * ds);
    if (W <= 0.0 || axial_speed(s + ds) <= 0.0) return out;
    const double tau_next = tau + ds / W;
    const Vec3 p_next = rotor_pos - (s + ds) * n + tau_next * v_lat;
    const double f_next = side(p_next);
    if ((f > 0.0) != (f_next > 0.0) || f_next == 0.0) {
      const double a = f / (f - f_next);  // linear interpolation inside the step
      const double s_cross = s + a * ds;
      out.centre = p + a * (p_next - p);
      out.radius_m = wake_radius_m(R, v_i, v_down, s_cross);
      out.reaches = out.radius_m > 0.0;
      return out;
    }
    s += ds;
    tau = tau_next;
    p = p_next;
    f = f_next;
  }
  return out;
}

}  // namespace detail

namespace {

bool finite3(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// What the stepwise integration computes from R alone (issue 17): the distances s_k = k ds
// accumulated as it accumulates them, and the axial-speed factors 1 + s/sqrt(s^2 + R^2) at the
// midpoints s_k + ds/2, with the same operations in the same order.
struct WakeTable {
  double R;
  double s[kWakeSteps + 1];
  double mid_factor[kWakeSteps];
};

void fill_wake_table(double R, WakeTable* t) {
  t->R = R;
  const double ds = R / 8.0;
  double s = 0.0;
  for (int k = 0; k < kWakeSteps; ++k) {
    t->s[k] = s;
    const double sm = s + 0.5 * ds;
    t->mid_factor[k] = 1.0 + sm / std::sqrt(sm * sm + R * R);
    s += ds;
  }
  t->s[kWakeSteps] = s;
}

// Tabulated once for the prop's radius, the R of every call in a flight; read-only, so batch
// threads share it.
const WakeTable& prop_wake_table() {
  static const WakeTable t = [] {
    WakeTable w;
    fill_wake_table(0.5 * propulsion_data().prop.diameter_m, &w);
    return w;
  }();
  return t;
}

// The times of flight tau_k = sum of ds / W_j of one slipstream, as far as computed: a function of
// (R, v_i, V_d) alone, whatever plane it is cut with. Each lower rotor asks for the same top
// slipstreams (the plant's VehicleAero::apply and the controller's predicted_interference, three
// lower rotors each), so the last few are kept, per thread, for the prop's radius; the
// divisions are the integration's cost.
struct TauSequence {
  std::uint64_t v_i_bits, v_down_bits;
  int len;  // tau[0 .. len) computed; 0: unused
  double tau[kWakeSteps + 1];
};
struct TauMemo {
  TauSequence seq[8];
  int next;
};

// This thread's memo. Not inlined: the thread-local address (a __tls_get_addr call in a shared
// library) is then taken once per lookup, not once per entry compared.
[[gnu::noinline]] TauMemo* thread_memo() {
  thread_local TauMemo memo;  // zero-initialised: every entry unused
  return &memo;
}

TauSequence& memo_sequence(double v_i, double v_down) {
  TauMemo& memo = *thread_memo();
  const std::uint64_t bi = bits_of(v_i), bd = bits_of(v_down);
  for (TauSequence& q : memo.seq)
    if (q.len > 0 && q.v_i_bits == bi && q.v_down_bits == bd) return q;
  TauSequence& q = memo.seq[memo.next];
  memo.next = (memo.next + 1) % 8;
  q.v_i_bits = bi;
  q.v_down_bits = bd;
  q.len = 1;
  q.tau[0] = 0.0;
  return q;
}

}  // namespace

// The same arithmetic as detail::wake_at_plane_stepwise, for a fraction of its cost (issue 17):
//  * s_k and the midpoint factors come from a table of the radius (identical values), tau_k
//    from the slipstream's sequence (identical values, extended as the stepwise sum extends it);
//  * the stepwise version's checks W <= 0 can never fire once V_d + v_i > 0: the factor is
//    >= 1 and v_i > 0, and rounding is monotone, so W_k >= fl(V_d + v_i) > 0;
//  * which side of the plane a point lies on is first decided from a scalar form of the same
//    quantity, m.(r - q) - s m.n + tau m.v_lat, which differs from the vector form's rounded
//    value by a few units in the last place of the magnitudes involved (|r| + |q| + s|n| +
//    tau|v_lat|, componentwise); only when it is within 1e-12 of those magnitudes (at their
//    largest: 10^4 times the rounding, 10^-10 of a step) of zero is the point built and
//    classified as the stepwise version does. A point clear of that margin also clears the
//    points after it that cannot have moved far enough to reach it (at most ds along the axis
//    and ds / (V_d + v_i) of time sideways per step): those are not looked at. The crossing
//    step itself (its two points, the interpolation, the radius) is always the stepwise
//    version's own arithmetic.
// Non-finite input takes the stepwise version. tests/aero_fast_path_test.cc compares the two
// bit for bit.
WakeCrossing wake_at_plane(const Vec3& rotor_pos, const Vec3& rotor_axis, double rotor_radius_m,
                           double induced_velocity_m_s, const Vec3& air_velocity,
                           const Vec3& plane_point, const Vec3& plane_normal) {
  if (!(finite3(rotor_pos) && finite3(rotor_axis) && std::isfinite(rotor_radius_m) &&
        std::isfinite(induced_velocity_m_s) && finite3(air_velocity) && finite3(plane_point) &&
        finite3(plane_normal)))
    return detail::wake_at_plane_stepwise(rotor_pos, rotor_axis, rotor_radius_m, induced_velocity_m_s, air_velocity,
                                          plane_point, plane_normal);
  WakeCrossing out;
  detail::WakeFrame wf;
  if (!detail::wake_frame(rotor_axis, rotor_radius_m, induced_velocity_m_s, air_velocity, plane_normal, &wf)) return out;
  const double R = wf.R, v_i = wf.v_i, v_down = wf.v_down;
  const Vec3 &n = wf.n, &m = wf.m, &v_lat = wf.v_lat;
  auto side = [&](const Vec3& p) { return m.dot(p - plane_point); };

  const double ds = R / 8.0;
  const double f0 = side(rotor_pos);
  if (f0 == 0.0) {
    out.centre = rotor_pos;
    out.radius_m = R;
    out.reaches = true;
    return out;
  }
  // The radius' table and the slipstream's times of flight: kept for the prop's radius, made
  // here for any other (tests).
  const WakeTable& prop = prop_wake_table();
  WakeTable other_table;
  TauSequence other_tau;
  const bool is_prop = prop.R == R;
  if (!is_prop) {
    fill_wake_table(R, &other_table);
    other_tau.len = 1;
    other_tau.tau[0] = 0.0;
  }
  const WakeTable& tab = is_prop ? prop : other_table;
  TauSequence& seq = is_prop ? memo_sequence(v_i, v_down) : other_tau;
  auto tau_at = [&](int upto) {  // tau_upto, extending the sum as the stepwise loop does
    for (int i = seq.len - 1; i < upto; ++i) seq.tau[i + 1] = seq.tau[i] + ds / (v_down + v_i * tab.mid_factor[i]);
    seq.len = std::max(seq.len, upto + 1);
    return seq.tau[upto];
  };

  // The scalar form, and a bound on its distance from the vector form's rounded value over all
  // steps: a multiple of the magnitudes involved at the largest s (50 R) and tau (W >= V_d + v_i
  // throughout, so tau <= s / (V_d + v_i); 1 % for the rounding of that bound).
  const double c0 = m.dot(rotor_pos - plane_point), c1 = m.dot(n), c2 = m.dot(v_lat);
  const double w0 = v_down + v_i;
  const double s_max = kWakeSteps * ds * 1.01, tau_max = s_max / w0;
  const double size_n = n.cwiseAbs().sum(), size_v = v_lat.cwiseAbs().sum();
  constexpr double kMargin = 1e-12, kTiny = 1e-290;  // relative; absolute (subnormal rounding)
  const double size =
      rotor_pos.cwiseAbs().sum() + plane_point.cwiseAbs().sum() + s_max * size_n + tau_max * size_v;
  // Magnitudes near overflow: no shortcut (the rounding argument assumes none).
  const double margin = size < 1e280 ? kMargin * size + kTiny : std::numeric_limits<double>::infinity();
  // The most the form can change in one step (plus the rounding of c1, c2 and of the sums).
  const double dtau_max = 1.01 * ds / w0 + 1e-15 * tau_max;
  const double step_change =
      1.01 * ds * (std::abs(c1) + 1e-14 * size_n) + dtau_max * (std::abs(c2) + 1e-14 * size_v) + kTiny;
  bool positive = f0 > 0.0;  // the side of point k, as the stepwise version has it
  int k = 0;
  while (k < kWakeSteps) {
    const int j = k + 1;  // the point after k
    const double s_j = tab.s[j], tau_j = tau_at(j);
    const double approx = c0 - s_j * c1 + tau_j * c2;
    const double room = (positive ? approx : -approx) - margin;
    if (room > 0.0) {  // point j is certainly on point k's side, and so are the next `ahead` - 1
      const double ahead = room / step_change;
      k = j + (ahead >= kWakeSteps ? kWakeSteps : std::max(0, static_cast<int>(ahead) - 1));
      continue;
    }
    const Vec3 p_next = rotor_pos - s_j * n + tau_j * v_lat;
    const double f_next = side(p_next);
    if (positive != (f_next > 0.0) || f_next == 0.0) {
      const double s = tab.s[k], tau = tau_at(k);
      const Vec3 p = k == 0 ? rotor_pos : Vec3(rotor_pos - s * n + tau * v_lat);
      const double f = k == 0 ? f0 : side(p);
      const double a = f / (f - f_next);  // linear interpolation inside the step
      const double s_cross = s + a * ds;
      out.centre = p + a * (p_next - p);
      out.radius_m = wake_radius_m(R, v_i, v_down, s_cross);
      out.reaches = out.radius_m > 0.0;
      return out;
    }
    positive = f_next > 0.0;
    k = j;
  }
  return out;
}

double disc_overlap_fraction(double centre_distance_m, double wake_radius_m, double disc_radius_m) {
  const double d = std::abs(centre_distance_m);
  const double r = disc_radius_m, rw = wake_radius_m;
  if (r <= 0.0 || rw <= 0.0) return 0.0;
  if (d >= r + rw) return 0.0;
  if (d <= std::abs(r - rw)) {
    const double small = std::min(r, rw);
    return std::min(1.0, (small * small) / (r * r));
  }
  // Lens of two circles: r^2 acos(c1) + rw^2 acos(c2) - 0.5 sqrt(...) (Heron-type term).
  const double c1 = std::clamp((d * d + r * r - rw * rw) / (2.0 * d * r), -1.0, 1.0);
  const double c2 = std::clamp((d * d + rw * rw - r * r) / (2.0 * d * rw), -1.0, 1.0);
  const double k = (-d + r + rw) * (d + r - rw) * (d - r + rw) * (d + r + rw);
  const double area = r * r * std::acos(c1) + rw * rw * std::acos(c2) - 0.5 * std::sqrt(std::max(k, 0.0));
  return std::clamp(area / (kPi * r * r), 0.0, 1.0);
}

namespace {
InterferenceFactor interference_with(double o, const InflowSolution& sol) {
  const double fm = prop_inflow().fm;
  const double q_w = 1.0 - fm + fm * sol.thrust_factor * sol.total_inflow;
  InterferenceFactor out;
  out.thrust = 1.0 - o * (1.0 - sol.thrust_factor);
  out.torque = 1.0 - o * (1.0 - q_w);
  return out;
}
}  // namespace

InterferenceFactor interference_factor(double overlap_fraction, double wake_speed_over_vh) {
  const double o = std::clamp(overlap_fraction, 0.0, 1.0);
  if (o <= 0.0) return InterferenceFactor{};
  return interference_with(o, solve_inflow(std::max(wake_speed_over_vh, 0.0), 0.0));
}

InterferenceFactor interference_factor(double overlap_fraction) {
  const double o = std::clamp(overlap_fraction, 0.0, 1.0);
  if (o <= 0.0) return InterferenceFactor{};
  // The far wake (2 v_h) is one inflow solution for every call: solved once.
  static const InflowSolution far_wake = solve_inflow(2.0, 0.0);
  return interference_with(o, far_wake);
}

InterferenceFactor slipstream_interference(const Vec3* upper_pos, const Vec3* upper_axis, const double* upper_v_h,
                                           const Vec3* air_velocity, int n, double R, const Vec3& disc_pos,
                                           const Vec3& disc_axis) {
  double overlap = 0.0;
  for (int j = 0; j < n; ++j) {
    if (!(upper_v_h[j] > 0.0)) continue;
    const WakeCrossing w = wake_at_plane(upper_pos[j], upper_axis[j], R, upper_v_h[j], air_velocity[j], disc_pos, disc_axis);
    if (w.reaches) overlap += disc_overlap_fraction((w.centre - disc_pos).norm(), w.radius_m, R);
  }
  return interference_factor(std::min(overlap, 1.0));
}

namespace {
// The inflow solution in the caller's units; none (factor and inflow 1) for a stopped rotor.
InflowSolution solve_inflow_SI(double axial_climb_m_s, double inplane_speed_m_s, double v_h) {
  if (v_h <= 0.0) return InflowSolution{1.0, 1.0};
  return solve_inflow(axial_climb_m_s / v_h, std::abs(inplane_speed_m_s) / v_h);
}
}  // namespace

namespace detail {
void inflow_solution(double u, double w, bool fast, double* thrust_factor, double* total_inflow) {
  const InflowSolution sol = solve_inflow(u, w, fast);
  *thrust_factor = sol.thrust_factor;
  *total_inflow = sol.total_inflow;
}
}  // namespace detail

double inflow_thrust_factor(double axial_climb_m_s, double inplane_speed_m_s,
                            double induced_velocity_hover_m_s) {
  return solve_inflow_SI(axial_climb_m_s, inplane_speed_m_s, induced_velocity_hover_m_s).thrust_factor;
}

double inflow_ratio(double axial_climb_m_s, double inplane_speed_m_s,
                    double induced_velocity_hover_m_s) {
  return solve_inflow_SI(axial_climb_m_s, inplane_speed_m_s, induced_velocity_hover_m_s).total_inflow;
}

double prop_pitch_inflow_ratio() { return prop_inflow().p; }

Vec3 rotor_h_force(const Vec3& rotor_axis, const Vec3& rotor_velocity_rel_air, double omega_rad_s,
                   double c_h) {
  const double an = rotor_axis.norm();
  if (an <= 0.0) return Vec3::Zero();
  const Vec3 n = rotor_axis / an;
  const Vec3 v_inplane = rotor_velocity_rel_air - rotor_velocity_rel_air.dot(n) * n;
  return -c_h * std::abs(omega_rad_s) * v_inplane;
}

double h_force_coefficient() {
  constexpr double kForsterKd = 10.2506e-7;  // kg/rad, Crazyflie 2.0, in-plane [F]
  constexpr double kCrazyflieRadius = 0.0225;  // m, 45 mm prop (assumed)
  const double R = 0.5 * propulsion_data().prop.diameter_m;
  const double k = R / kCrazyflieRadius;
  return kForsterKd * k * k * k;
}

double ground_effect_factor(double height_m, double radius_m) {
  if (radius_m <= 0.0) return 1.0;
  const double z = std::max(height_m, 0.5 * radius_m);
  const double q = radius_m / (4.0 * z);
  return 1.0 / (1.0 - q * q);
}

Vec3 bluff_body_drag(const Vec3& velocity_rel_air, double cd_area_m2, double rho) {
  return -0.5 * rho * cd_area_m2 * velocity_rel_air.norm() * velocity_rel_air;
}

Vec3 axisymmetric_body_drag(const Vec3& velocity_rel_air, const Vec3& axis, double cda_inplane_m2,
                            double cda_axial_m2, double rho) {
  const double an = axis.norm();
  if (an <= 0.0) return bluff_body_drag(velocity_rel_air, cda_inplane_m2, rho);
  const Vec3 n = axis / an;
  const Vec3 v_par = velocity_rel_air.dot(n) * n;
  const Vec3 v_perp = velocity_rel_air - v_par;
  return -0.5 * rho * velocity_rel_air.norm() * (cda_axial_m2 * v_par + cda_inplane_m2 * v_perp);
}

namespace {
AirframeDrag compute_airframe_drag() {
  // Geometry of models/dualhex.xml; C_d from [M] (aerodynamics.h gives the reasoning).
  // Fuselage tube: capsule d 0.024, 0.4 m between the pivots, 0.08 m of it inside the box.
  const double tube_h = 0.86 * 0.024 * (0.4 - 0.08);
  // Box 0.06 x 0.05 x 0.08 m.
  const double box_h = 0.91 * 0.5 * (0.05 * 0.08 + 0.06 * 0.08);
  const double box_v = 0.88 * (0.06 * 0.05);
  // Legs: 3 capsules d 0.008, from (0.03 r) at z -0.1 to 0.2 m radius at z -0.3.
  const double leg_dr = std::hypot(0.085, 0.1472243186);  // radial run, m (0.17)
  const double leg_len = std::hypot(leg_dr, 0.2);
  const double sin_beta = leg_dr / leg_len;               // angle from vertical
  const double leg_cd_area = 0.94 * 0.008 * leg_len;
  const double legs_v = 3.0 * leg_cd_area * sin_beta * sin_beta * sin_beta;
  // Horizontal flow at azimuth psi from a leg: cos(alpha) = sin(beta) cos(psi); mean of
  // sin^3(alpha) over psi (numerically, 3600 points; the same for every leg).
  double mean_sin3 = 0.0;
  constexpr int kN = 3600;
  for (int i = 0; i < kN; ++i) {
    const double psi = 2.0 * kPi * (i + 0.5) / kN;
    const double ca = sin_beta * std::cos(psi);
    mean_sin3 += std::pow(1.0 - ca * ca, 1.5);
  }
  mean_sin3 /= kN;
  const double legs_h = 3.0 * leg_cd_area * mean_sin3;
  // Frame: arms d 0.01, 0.084 m exposed; motors d 0.028 x 0.016; hub d 0.044 x 0.012.
  const double arm_cd_area = 0.83 * 0.01 * 0.084;
  const double arms_v = 3.0 * arm_cd_area;
  const double arms_h = 3.0 * arm_cd_area * 4.0 / (3.0 * kPi);  // mean |sin psi|^3
  const double motors_h = 0.63 * 3.0 * 0.028 * 0.016;
  const double motors_v = 0.91 * 3.0 * kPi * 0.014 * 0.014;
  const double hub_h = 0.63 * 0.044 * 0.012;
  const double hub_v = 1.17 * kPi * 0.022 * 0.022;
  AirframeDrag a;
  a.fuselage_horizontal_cda_m2 = tube_h + box_h + legs_h;
  a.fuselage_vertical_cda_m2 = box_v + legs_v;
  a.frame_horizontal_cda_m2 = arms_h + motors_h + hub_h;
  a.frame_vertical_cda_m2 = arms_v + motors_v + hub_v;
  return a;
}
}  // namespace

AirframeDrag airframe_drag_areas() {
  static const AirframeDrag a = compute_airframe_drag();
  return a;
}

}  // namespace dualhex::physics
