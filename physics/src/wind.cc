// Wind: mean + Dryden turbulence + 1-cosine gusts (issue 14). See wind.h for the sources
// ([8785C], [1797]), the axes and the conventions.
//
// The shaping filters, in temporal form (omega = Omega V, T = L / V), driven by white noise of
// two-sided intensity 1 (E[n(t) n(t')] = delta(t - t')), so that the one-sided output PSD is
// |H(i omega)|^2 / pi:
//   u:    H_u(s) = sigma_u sqrt(2 T_u) / (1 + T_u s)                         (first order)
//   v, w: H(s)   = sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2             (second order)
// ([8785C] 3.7 / [1797] 4.9.2, Dryden form). Each is realised with normalised states and
// discretised exactly in its own function below (dryden_u_step, dryden_vw_step).
#include "dualhex/physics/wind.h"

#include <algorithm>
#include <cmath>

namespace dualhex::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.7320508075688772935;

double finite_or(double x, double fallback) { return std::isfinite(x) ? x : fallback; }

// Low-altitude W20 (wind speed at 20 ft): [8785C] 3.7, low-altitude model: light 15 kt,
// moderate 30 kt, severe 45 kt ([1797] 4.9.2 uses the same values).
double w20_m_s(Turbulence t) {
  switch (t) {
    case Turbulence::kLight: return 15.0 * kKnot_m_s;
    case Turbulence::kModerate: return 30.0 * kKnot_m_s;
    case Turbulence::kSevere: return 45.0 * kKnot_m_s;
    case Turbulence::kNone: break;
  }
  return 0.0;
}

// Exact one-step update of the u (longitudinal) filter, [8785C] 3.7 / [1797] 4.9.2, Dryden
// form:  Phi_u(Omega) = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)   (one-sided, spatial)
// i.e. Phi_u(omega) = sigma_u^2 (2 T / pi) / (1 + (T omega)^2), T = L_u / V, which is the
// output of H_u(s) = sigma_u sqrt(2 T) / (1 + T s) (one-sided PSD |H|^2 / pi), a first-order
// Gauss-Markov process with autocorrelation sigma_u^2 exp(-|tau| / T).
// Normalised state x = (u / sigma_u), unit variance; exact discretisation over dt with
// r = dt / T: x+ = a x + sqrt(1 - a^2) n, a = exp(-r), n ~ N(0, 1). The sampled sequence has
// the exact autocorrelation exp(-k r) and unit variance for every dt.
double dryden_u_step(double x, double r, double n) {
  const double a = std::exp(-r);
  return a * x + std::sqrt(-std::expm1(-2.0 * r)) * n;
}

// 2 int_0^r x^k exp(-2x) dx for k = 0, 1, 2: the entries of the exact discrete noise
// covariance of the second-order filter (below). Series for small r (no cancellation),
// closed form otherwise.
void second_order_noise_cov(double r, double* q11, double* q12, double* q22) {
  *q11 = -std::expm1(-2.0 * r);
  if (r < 0.5) {
    // 2 sum_j (-2)^j r^(k+j+1) / (j! (k+j+1)); |terms| shrink as (2r)^j / j! <= 1 / j!.
    double s1 = 0.0, s2 = 0.0;
    double c = 2.0;  // 2 (-2)^j / j!
    double rp = r * r;  // r^(j+2)
    for (int j = 0; j < 30; ++j) {
      s1 += c * rp / (j + 2);
      s2 += c * rp * r / (j + 3);
      if (std::fabs(c * rp) < 1e-18 * std::fabs(s1)) break;
      c *= -2.0 / (j + 1);
      rp *= r;
    }
    *q12 = s1;
    *q22 = s2;
  } else {
    const double e = std::exp(-2.0 * r);
    *q12 = 0.5 - e * (r + 0.5);
    *q22 = 0.5 - e * (r * r + r + 0.5);
  }
}

// Exact one-step update of the v (lateral) or w (vertical) filter, [8785C] 3.7 / [1797]
// 4.9.2, Dryden form:
//   Phi_v(Omega) = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2
//   Phi_w(Omega) = sigma_w^2 (L_w / pi) (1 + 3 (L_w Omega)^2) / (1 + (L_w Omega)^2)^2
// (one-sided, spatial; [1797] writes the same with 2 L_v, 2 L_w and half lengths), i.e. in
// time, T = L / V, the output of H(s) = sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2.
// Realisation: two identical first-order lags in cascade, p = n' / (1 + T s),
// q = p / (1 + T s), with n' scaled so that var p = 1; then by partial fractions
//   (1 + sqrt(3) T s) / (1 + T s)^2 = sqrt(3) / (1 + T s) + (1 - sqrt(3)) / (1 + T s)^2,
// so the output is y = (sigma / sqrt(2)) (sqrt(3) p + (1 - sqrt(3)) q). The stationary
// covariance of (p, q) solves the Lyapunov equation: P = [[1, 1/2], [1/2, 1/2]] for every T,
// and var y = (sigma^2 / 2)(3 + sqrt(3)(1 - sqrt(3)) + (1 - sqrt(3))^2 / 2) = sigma^2.
// Exact discretisation, r = dt / T, a = exp(-r): transition a [[1, 0], [r, 1]]; noise
// covariance Q = 2 int_0^r exp(-2x) [[1, x], [x, x^2]] dx (Van Loan; Q = P - Phi P Phi^T),
// applied through its Cholesky factor with two N(0, 1) draws.
void dryden_vw_step(double x[2], double r, double n1, double n2) {
  double q11, q12, q22;
  second_order_noise_cov(r, &q11, &q12, &q22);
  const double l11 = std::sqrt(q11);
  const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
  const double a = std::exp(-r);
  const double p = x[0], q = x[1];
  x[0] = a * p + l11 * n1;
  x[1] = a * (r * p + q) + l21 * n1 + l22 * n2;
}

// Output of the v / w filter in m/s (see dryden_vw_step).
double dryden_vw_output(const double x[2], double sigma) {
  return sigma * (kSqrt3 * x[0] + (1.0 - kSqrt3) * x[1]) * (1.0 / std::sqrt(2.0));
}

}  // namespace

// [8785C] 3.7 / [1797] 4.9.2, low-altitude model (h < 1000 ft), h and L in ft:
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
// The forms hold for 10 ft <= h <= 1000 ft; h is clamped to that range (wind.h).
DrydenScales dryden_scales(Turbulence t, double height_m) {
  double h_ft = finite_or(height_m, 0.0) / kFoot_m;
  h_ft = std::clamp(h_ft, 10.0, 1000.0);
  const double d = 0.177 + 0.000823 * h_ft;
  DrydenScales sc{};
  sc.L_w_m = h_ft * kFoot_m;
  sc.L_u_m = h_ft / std::pow(d, 1.2) * kFoot_m;
  sc.L_v_m = sc.L_u_m;
  sc.sigma_w_m_s = 0.1 * w20_m_s(t);
  sc.sigma_u_m_s = sc.sigma_w_m_s / std::pow(d, 0.4);
  sc.sigma_v_m_s = sc.sigma_u_m_s;
  return sc;
}

// Convection speed (wind.h): MIL's airspeed, floored at sigma_u (random sweeping in still
// mean air) and at 0.1 m/s (finite formulas when sigma_u = 0).
double dryden_convection_speed(const DrydenScales& sc, double airspeed_m_s) {
  const double v = std::fabs(finite_or(airspeed_m_s, 0.0));
  return std::max({v, sc.sigma_u_m_s, kMinConvectionSpeed_m_s});
}

// [8785C] 3.7 / [1797] 4.9.2 Dryden spectra (see dryden_u_step / dryden_vw_step), converted
// from spatial Omega = omega / V to temporal omega: Phi(omega) = Phi(Omega) / V. One-sided.
double dryden_psd(int axis, const DrydenScales& sc, double airspeed_m_s, double omega_rad_s) {
  const double V = dryden_convection_speed(sc, airspeed_m_s);
  const double w = std::fabs(omega_rad_s);
  if (axis == 0) {
    const double T = sc.L_u_m / V;
    return sc.sigma_u_m_s * sc.sigma_u_m_s * (2.0 * T / kPi) / (1.0 + (T * w) * (T * w));
  }
  if (axis == 1 || axis == 2) {
    const double L = axis == 1 ? sc.L_v_m : sc.L_w_m;
    const double sigma = axis == 1 ? sc.sigma_v_m_s : sc.sigma_w_m_s;
    const double T = L / V;
    const double x2 = (T * w) * (T * w);
    return sigma * sigma * (T / kPi) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
  }
  return 0.0;
}

void wind_reset(const WindSettings& s, WindState* st) {
  *st = WindState{};
  rng_seed(st->rng, s.seed);
  // Stationary initial states: x_u ~ N(0, 1); (p, q) ~ N(0, [[1, 1/2], [1/2, 1/2]]) as
  // p = n1, q = (n1 + n2) / 2.
  st->x_u = rng_normal(st->rng);
  for (double* x : {st->x_v, st->x_w}) {
    const double n1 = rng_normal(st->rng), n2 = rng_normal(st->rng);
    x[0] = n1;
    x[1] = 0.5 * (n1 + n2);
  }
  const double hx = finite_or(s.mean_W.x(), 0.0), hy = finite_or(s.mean_W.y(), 0.0);
  const double hn = std::hypot(hx, hy);
  if (hn > 1e-6) {
    st->cos_psi = hx / hn;
    st->sin_psi = hy / hn;
  }
}

void wind_step(const WindSettings& s, double dt_s, double height_m, double airspeed_m_s,
               WindState* st) {
  if (!(dt_s > 0.0)) return;
  st->steps += 1.0;
  if (s.turbulence == Turbulence::kNone) {
    st->uvw_m_s[0] = st->uvw_m_s[1] = st->uvw_m_s[2] = 0.0;
    return;
  }
  const DrydenScales sc = dryden_scales(s.turbulence, height_m);
  const double V = dryden_convection_speed(sc, airspeed_m_s);
  const double dx = V * dt_s;  // distance the frozen field moves in dt; r = dx / L
  const double n0 = rng_normal(st->rng);
  const double n1 = rng_normal(st->rng), n2 = rng_normal(st->rng);
  const double n3 = rng_normal(st->rng), n4 = rng_normal(st->rng);
  st->x_u = dryden_u_step(st->x_u, dx / sc.L_u_m, n0);
  dryden_vw_step(st->x_v, dx / sc.L_v_m, n1, n2);
  dryden_vw_step(st->x_w, dx / sc.L_w_m, n3, n4);
  st->uvw_m_s[0] = sc.sigma_u_m_s * st->x_u;
  st->uvw_m_s[1] = dryden_vw_output(st->x_v, sc.sigma_v_m_s);
  st->uvw_m_s[2] = dryden_vw_output(st->x_w, sc.sigma_w_m_s);
}

Vec3 turbulence_W(const WindState& st) {
  const double u = st.uvw_m_s[0], v = st.uvw_m_s[1], w = st.uvw_m_s[2];
  return Vec3(st.cos_psi * u - st.sin_psi * v, st.sin_psi * u + st.cos_psi * v, w);
}

// The 1-cosine discrete gust. [8785C] 3.7 (discrete gust) gives the half-period ramp
// 0.5 V_m (1 - cos(pi x / d_m)) that then holds V_m; the full pulse here (up to A at
// mid-duration and back to 0, as the "1-cosine" gust of CS-25.341 / FAR 25.341) is what
// issue 14 asks for: 0.5 A (1 - cos(2 pi (t - start) / duration)) on [start, start + duration].
Vec3 gust_velocity_W(const Gust& g, double t_s) {
  if (!(g.duration_s > 0.0)) return Vec3::Zero();
  const double tau = t_s - g.start_s;
  if (!(tau >= 0.0 && tau <= g.duration_s)) return Vec3::Zero();
  return (0.5 * (1.0 - std::cos(2.0 * kPi * tau / g.duration_s))) * g.amplitude_m_s;
}

Vec3 wind_velocity_W(const WindSettings& s, const WindState& st, double t_s) {
  Vec3 v = s.mean_W + turbulence_W(st);
  const int n = std::clamp(s.gust_count, 0, kMaxGusts);
  for (int i = 0; i < n; ++i) v += gust_velocity_W(s.gusts[i], t_s);
  return v;
}

}  // namespace dualhex::physics
