// Tests of the wind model (physics/include/dualhex/physics/wind.h): the Dryden filters'
// spectra against the MIL PSDs (Welch estimate), their standard deviations, the 1-cosine gust,
// determinism, turbulence none, the MIL scales at two heights, and V = 0.
#include "dualhex/physics/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <vector>

namespace dc = dualhex::physics;
using dc::Vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------
// Welch PSD estimate: Hann window (periodic), 50 % overlap, no detrending (the process has
// zero mean by construction), one-sided, returned in (units)^2 / (rad/s) so that
// var = sum(P) * d_omega, the convention of dryden_psd. Radix-2 FFT, segment length a power
// of 2.

void fft_inplace(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2.0 * kPi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

struct Psd {
  std::vector<double> omega_rad_s, phi;  // bins 1 .. M/2 - 1
  int segments = 0;
};

Psd welch(const std::vector<double>& x, double fs_hz, std::size_t m) {
  std::vector<double> win(m);
  double u = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    win[i] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(m)));
    u += win[i] * win[i];
  }
  Psd p;
  p.phi.assign(m / 2 - 1, 0.0);
  std::vector<std::complex<double>> buf(m);
  for (std::size_t start = 0; start + m <= x.size(); start += m / 2) {
    for (std::size_t i = 0; i < m; ++i) buf[i] = {win[i] * x[start + i], 0.0};
    fft_inplace(buf);
    for (std::size_t k = 1; k < m / 2; ++k) p.phi[k - 1] += std::norm(buf[k]);
    ++p.segments;
  }
  // One-sided PSD in Hz: 2 |X_k|^2 / (fs U); per rad/s: divide by 2 pi.
  const double scale = 2.0 / (fs_hz * u) / (2.0 * kPi) / p.segments;
  p.omega_rad_s.resize(m / 2 - 1);
  for (std::size_t k = 1; k < m / 2; ++k) {
    p.phi[k - 1] *= scale;
    p.omega_rad_s[k - 1] = 2.0 * kPi * fs_hz * static_cast<double>(k) / static_cast<double>(m);
  }
  return p;
}

// ---------------------------------------------------------------------------------------
// One long record shared by the spectrum and sigma tests: moderate turbulence, h = 1.5 m
// (the paper's flight height; clamped to 10 ft by the model), V = 5 m/s, calm mean (so
// world x, y, z = u, v, w), dt = 1 ms, 4000 s (4e6 steps).
constexpr double kDt = 1e-3;
constexpr double kRecord_s = 4000.0;
constexpr double kHeight = 1.5;
constexpr double kAirspeed = 5.0;
constexpr int kDecimate = 5;  // Welch on every 5th sample (200 Hz), see SpectraMatchMil

struct Record {
  std::vector<double> axis[3];  // decimated, 200 Hz
  double mean[3] = {0, 0, 0}, sd[3] = {0, 0, 0};  // full 1 kHz record
};

const Record& record() {
  static const Record rec = [] {
    Record r;
    dc::WindSettings s;
    s.turbulence = dc::Turbulence::kModerate;
    s.seed = 20240514;
    dc::WindState st;
    dc::wind_reset(s, &st);
    const long n = static_cast<long>(kRecord_s / kDt);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (auto& a : r.axis) a.reserve(n / kDecimate + 1);
    for (long i = 0; i < n; ++i) {
      dc::wind_step(s, kDt, kHeight, kAirspeed, &st);
      const Vec3 t = dc::turbulence_W(st);
      for (int k = 0; k < 3; ++k) {
        sum[k] += t[k];
        sum2[k] += t[k] * t[k];
        if (i % kDecimate == 0) r.axis[k].push_back(t[k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      r.mean[k] = sum[k] / n;
      r.sd[k] = std::sqrt(sum2[k] / n - r.mean[k] * r.mean[k]);
    }
    return r;
  }();
  return rec;
}

}  // namespace

// (1) Welch estimate against the MIL PSD in three bands per axis, within 20 %.
// Bands in units of the corner frequency 1/T = V/L of each axis: [1, 3], [3, 10], [10, 30]
// (u, v: 0.22-6.5 rad/s; w: 1.6-49 rad/s). In each band the estimate summed over the bins is
// compared with dryden_psd summed over the same bins.
// Why 20 % holds with margin: segments of 32768 samples at 200 Hz (163.84 s, bin 0.038 rad/s)
// give 47 half-overlapped segments; the narrowest band (u, v: [1, 3]/T) has 11 bins, about 7
// independent with the Hann window, so the band estimate's relative standard error is about
// 1/sqrt(45 * 7) = 6 % (wider bands: 1-3 %); 20 % is more than 3 standard errors. The Hann
// bias (smoothing over +-2 bins of a spectrum whose corner is 5.7 bins wide) is ~1 %.
// Decimation by 5 (plain subsampling, which keeps the exact sampled autocorrelation) aliases
// the Dryden tail back by at most 2 (omega / 2 pi 200 Hz)^2 ~ 0.5 % at the top band's edge.
// The 1 ms record is what the plugin steps; the filters are exact at any dt.
TEST(Wind, SpectraMatchMil) {
  const Record& r = record();
  const double fs = 1.0 / (kDt * kDecimate);
  const dc::DrydenScales sc = dc::dryden_scales(dc::Turbulence::kModerate, kHeight);
  const double L[3] = {sc.L_u_m, sc.L_v_m, sc.L_w_m};
  const double bands[3][2] = {{1, 3}, {3, 10}, {10, 30}};
  const char* names = "uvw";
  for (int axis = 0; axis < 3; ++axis) {
    const Psd p = welch(r.axis[axis], fs, 32768);
    ASSERT_GE(p.segments, 40);
    const double wc = kAirspeed / L[axis];
    for (const auto& b : bands) {
      double est = 0.0, mil = 0.0;
      int bins = 0;
      for (std::size_t k = 0; k < p.phi.size(); ++k) {
        const double w = p.omega_rad_s[k];
        if (w < b[0] * wc || w > b[1] * wc) continue;
        est += p.phi[k];
        mil += dc::dryden_psd(axis, sc, kAirspeed, w);
        ++bins;
      }
      ASSERT_GE(bins, 10);
      const double ratio = est / mil;
      std::printf("PSD %c band [%g, %g]/T = [%.3f, %.3f] rad/s (%d bins): Welch / MIL = %.4f\n",
                  names[axis], b[0], b[1], b[0] * wc, b[1] * wc, bins, ratio);
      EXPECT_NEAR(ratio, 1.0, 0.20) << "axis " << names[axis] << " band " << b[0];
    }
  }
}

// (2) Standard deviations against sigma within 10 %. Reason: the sample variance of a
// record of length T_rec of a process with correlation R has relative standard error
// sqrt(2 int R^2 dtau / T_rec) / sigma^2; for u (R = sigma^2 exp(-|tau|/T), T = L_u / V =
// 4.6 s) it is sqrt(2 T / T_rec) = 4.8 %, so the sd's error is 2.4 %; v: 1.9 %, w
// (T = 0.61 s): 0.9 %. 10 % is 4 standard errors for the worst axis; a wrong noise scaling
// (a factor sqrt(2), or a dt dependence at 1 ms) would be off by 29 % or more.
TEST(Wind, StandardDeviationsMatchSigma) {
  const Record& r = record();
  const dc::DrydenScales sc = dc::dryden_scales(dc::Turbulence::kModerate, kHeight);
  const double sigma[3] = {sc.sigma_u_m_s, sc.sigma_v_m_s, sc.sigma_w_m_s};
  for (int k = 0; k < 3; ++k) {
    std::printf("sd %c: %.4f m/s, sigma %.4f m/s, ratio %.4f (mean %.4f m/s)\n", "uvw"[k],
                r.sd[k], sigma[k], r.sd[k] / sigma[k], r.mean[k]);
    EXPECT_NEAR(r.sd[k] / sigma[k], 1.0, 0.10) << "axis " << k;
  }
}

// (2b) The variance does not depend on dt (exact discretisation): 20 ms steps, same record
// length, same tolerance and reason as above.
TEST(Wind, StandardDeviationsIndependentOfDt) {
  dc::WindSettings s;
  s.turbulence = dc::Turbulence::kSevere;
  s.seed = 7;
  dc::WindState st;
  dc::wind_reset(s, &st);
  const double dt = 0.02;
  const long n = static_cast<long>(kRecord_s / dt);
  double sum2[3] = {0, 0, 0};
  for (long i = 0; i < n; ++i) {
    dc::wind_step(s, dt, kHeight, kAirspeed, &st);
    const Vec3 t = dc::turbulence_W(st);
    for (int k = 0; k < 3; ++k) sum2[k] += t[k] * t[k];
  }
  const dc::DrydenScales sc = dc::dryden_scales(dc::Turbulence::kSevere, kHeight);
  const double sigma[3] = {sc.sigma_u_m_s, sc.sigma_v_m_s, sc.sigma_w_m_s};
  for (int k = 0; k < 3; ++k) {
    const double sd = std::sqrt(sum2[k] / n);
    std::printf("dt 20 ms, severe: sd %c / sigma = %.4f\n", "uvw"[k], sd / sigma[k]);
    EXPECT_NEAR(sd / sigma[k], 1.0, 0.10) << "axis " << k;
  }
}

// (2c) A height that jumps between 2 m and 50 m every 5 s changes the scales at once; the
// normalised turbulence (velocity / sigma(h)) keeps unit variance (no transient). V = 40 m/s
// so that T_u <= 5 s; 4000 s at 20 ms: standard error of the sd about 2.5 % (u); 10 %.
TEST(Wind, VarianceFollowsHeightChanges) {
  dc::WindSettings s;
  s.turbulence = dc::Turbulence::kLight;
  s.seed = 99;
  dc::WindState st;
  dc::wind_reset(s, &st);
  const double dt = 0.02, V = 40.0;
  const long n = static_cast<long>(4000.0 / dt);
  double sum2[3] = {0, 0, 0};
  for (long i = 0; i < n; ++i) {
    const double h = (static_cast<long>(i * dt / 5.0) % 2 == 0) ? 2.0 : 50.0;
    dc::wind_step(s, dt, h, V, &st);
    const dc::DrydenScales sc = dc::dryden_scales(s.turbulence, h);
    const Vec3 t = dc::turbulence_W(st);
    sum2[0] += std::pow(t[0] / sc.sigma_u_m_s, 2);
    sum2[1] += std::pow(t[1] / sc.sigma_v_m_s, 2);
    sum2[2] += std::pow(t[2] / sc.sigma_w_m_s, 2);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(sum2[k] / n), 1.0, 0.10) << "axis " << k;
}

// The PSD's normalisation: one-sided, variance = its integral over omega in [0, inf).
// omega = tan(theta) / T maps the integral to a smooth one on [0, pi/2) (for u a constant),
// so a 20000-point midpoint rule is exact to ~1e-9.
TEST(Wind, PsdIntegratesToVariance) {
  for (double h : {1.5, 40.0, 250.0}) {
    const dc::DrydenScales sc = dc::dryden_scales(dc::Turbulence::kModerate, h);
    const double L[3] = {sc.L_u_m, sc.L_v_m, sc.L_w_m};
    const double sigma[3] = {sc.sigma_u_m_s, sc.sigma_v_m_s, sc.sigma_w_m_s};
    for (int axis = 0; axis < 3; ++axis) {
      const double T = L[axis] / 5.0;
      const int n = 20000;
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double th = (i + 0.5) * (0.5 * kPi / n);
        const double c = std::cos(th);
        sum += dc::dryden_psd(axis, sc, 5.0, std::tan(th) / T) / (T * c * c);
      }
      sum *= 0.5 * kPi / n;
      EXPECT_NEAR(sum / (sigma[axis] * sigma[axis]), 1.0, 1e-9) << "h " << h << " axis " << axis;
    }
  }
  const dc::DrydenScales sc = dc::dryden_scales(dc::Turbulence::kModerate, 10.0);
  EXPECT_EQ(dc::dryden_psd(3, sc, 5.0, 1.0), 0.0);
  EXPECT_EQ(dc::dryden_psd(1, sc, 5.0, -2.0), dc::dryden_psd(1, sc, 5.0, 2.0));
}

// (3) The 1-cosine gust, exactly: 0 at start and at end, A at mid-duration, A/2 at a quarter,
// 0 outside. 1e-15 m/s: the only rounding is cos(2 pi tau / d) near 1 and the product with A.
TEST(Wind, GustShapeExact) {
  dc::Gust g;
  g.start_s = 2.0;
  g.duration_s = 4.0;
  g.amplitude_m_s = Vec3(3.0, -1.5, 0.5);
  const double tol = 1e-15;
  EXPECT_LE((dc::gust_velocity_W(g, 2.0)).norm(), tol);                    // start
  EXPECT_LE((dc::gust_velocity_W(g, 4.0) - g.amplitude_m_s).norm(), tol);  // mid: A
  EXPECT_LE((dc::gust_velocity_W(g, 3.0) - 0.5 * g.amplitude_m_s).norm(), tol);  // quarter
  EXPECT_LE((dc::gust_velocity_W(g, 5.0) - 0.5 * g.amplitude_m_s).norm(), tol);  // 3/4
  EXPECT_LE((dc::gust_velocity_W(g, 6.0)).norm(), tol);                    // end
  EXPECT_EQ(dc::gust_velocity_W(g, 1.999), Vec3::Zero());                  // before
  EXPECT_EQ(dc::gust_velocity_W(g, 6.001), Vec3::Zero());                  // after
  EXPECT_EQ(dc::gust_velocity_W(g, -100.0), Vec3::Zero());
  EXPECT_EQ(dc::gust_velocity_W(g, 1e9), Vec3::Zero());
  // An arbitrary point against the formula.
  const double t = 2.0 + 4.0 * 0.1;
  EXPECT_LE((dc::gust_velocity_W(g, t) - 0.5 * (1.0 - std::cos(2.0 * kPi * 0.1)) * g.amplitude_m_s)
                .norm(),
            tol);
  // Degenerate duration: no gust (no division by zero).
  dc::Gust z = g;
  z.duration_s = 0.0;
  EXPECT_EQ(dc::gust_velocity_W(z, 2.0), Vec3::Zero());
}

// (5) Turbulence none: exactly the mean plus the gusts, whatever is stepped.
TEST(Wind, NoneIsMeanPlusGusts) {
  dc::WindSettings s;
  s.mean_W = Vec3(1.25, -0.5, 0.125);
  s.turbulence = dc::Turbulence::kNone;
  s.gust_count = 2;
  s.gusts[0] = {1.0, 2.0, Vec3(1.0, 0.0, 0.0)};
  s.gusts[1] = {1.5, 1.0, Vec3(0.0, 2.0, -1.0)};
  s.gusts[2] = {0.0, 100.0, Vec3(50.0, 50.0, 50.0)};  // beyond gust_count: ignored
  dc::WindState st;
  dc::wind_reset(s, &st);
  EXPECT_EQ(dc::turbulence_W(st), Vec3::Zero());
  for (int i = 0; i <= 4000; ++i) {
    const double t = i * 1e-3;
    dc::wind_step(s, 1e-3, 2.0, 0.0, &st);
    const Vec3 expect = s.mean_W + dc::gust_velocity_W(s.gusts[0], t) +
                        dc::gust_velocity_W(s.gusts[1], t);
    ASSERT_EQ(dc::wind_velocity_W(s, st, t), expect) << "t " << t;
  }
  EXPECT_EQ(dc::wind_velocity_W(s, st, 0.5), s.mean_W);
  // t = 2 s: both gusts at mid-duration.
  EXPECT_EQ(dc::wind_velocity_W(s, st, 2.0),
            s.mean_W + s.gusts[0].amplitude_m_s + s.gusts[1].amplitude_m_s);
}

// (4) Determinism: same seed -> bit-identical states; a copied state continues identically;
// another seed differs.
TEST(Wind, Deterministic) {
  dc::WindSettings s;
  s.mean_W = Vec3(2.0, 1.0, 0.0);
  s.turbulence = dc::Turbulence::kModerate;
  s.seed = 12345;
  dc::WindState a, b;
  dc::wind_reset(s, &a);
  dc::wind_reset(s, &b);
  auto drive = [&](dc::WindState* st, int i) {
    const double t = i * 1e-3;
    dc::wind_step(s, 1e-3, 1.0 + 0.5 * std::sin(t), 3.0 + 2.0 * std::cos(0.3 * t), st);
  };
  for (int i = 0; i < 20000; ++i) {
    drive(&a, i);
    drive(&b, i);
  }
  ASSERT_EQ(std::memcmp(&a, &b, sizeof(a)), 0);
  // Copy as the plugin does (raw doubles), continue both.
  double raw[dc::kWindStateDoubles];
  std::memcpy(raw, &a, sizeof(a));
  dc::WindState c;
  std::memcpy(&c, raw, sizeof(c));
  for (int i = 20000; i < 30000; ++i) {
    drive(&a, i);
    drive(&c, i);
  }
  EXPECT_EQ(std::memcmp(&a, &c, sizeof(a)), 0);
  EXPECT_EQ(dc::wind_velocity_W(s, a, 30.0), dc::wind_velocity_W(s, c, 30.0));
  // Another seed.
  dc::WindSettings s2 = s;
  s2.seed = 12346;
  dc::WindState d;
  dc::wind_reset(s2, &d);
  dc::wind_reset(s, &b);
  for (int i = 0; i < 100; ++i) {
    dc::wind_step(s, 1e-3, 1.0, 3.0, &b);
    dc::wind_step(s2, 1e-3, 1.0, 3.0, &d);
  }
  EXPECT_GT((dc::turbulence_W(b) - dc::turbulence_W(d)).norm(), 1e-3);
  static_assert(std::is_trivially_copyable_v<dc::WindState>);
  static_assert(dc::kWindStateDoubles * sizeof(double) == sizeof(dc::WindState));
}

// (6) MIL-HDBK-1797 low-altitude scales against hand-computed values (Python, from the
// formulas in ft and kt: 1 ft = 0.3048 m, 1 kt = 1852/3600 m/s) at h = 10 ft and h = 100 m.
// 1e-12 relative: the literals carry 16 digits.
TEST(Wind, DrydenScalesHandValues) {
  auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b); };
  // h = 10 ft: d = 0.177 + 0.00823 = 0.18523; L_u = 10 / d^1.2 ft; sigma_w = 3 kt.
  dc::DrydenScales a = dc::dryden_scales(dc::Turbulence::kModerate, 3.048);
  EXPECT_PRED2(near, a.L_w_m, 3.048);
  EXPECT_PRED2(near, a.L_u_m, 23.05480061160221);
  EXPECT_PRED2(near, a.L_v_m, 23.05480061160221);
  EXPECT_PRED2(near, a.sigma_w_m_s, 1.5433333333333334);
  EXPECT_PRED2(near, a.sigma_u_m_s, 3.0295296382467645);
  EXPECT_PRED2(near, a.sigma_v_m_s, 3.0295296382467645);
  // h = 100 m = 328.08 ft: d = 0.44701; L_u = 862.2 ft.
  dc::DrydenScales b = dc::dryden_scales(dc::Turbulence::kModerate, 100.0);
  EXPECT_PRED2(near, b.L_w_m, 100.0);
  EXPECT_PRED2(near, b.L_u_m, 262.7941371659983);
  EXPECT_PRED2(near, b.sigma_w_m_s, 1.5433333333333334);
  EXPECT_PRED2(near, b.sigma_u_m_s, 2.1297647121732575);
  dc::DrydenScales c = dc::dryden_scales(dc::Turbulence::kSevere, 100.0);
  EXPECT_PRED2(near, c.sigma_w_m_s, 2.3150000000000004);
  EXPECT_PRED2(near, c.sigma_u_m_s, 3.194647068259887);
  EXPECT_PRED2(near, dc::dryden_scales(dc::Turbulence::kLight, 100.0).sigma_w_m_s,
               0.5 * 1.5433333333333334);
  EXPECT_EQ(dc::dryden_scales(dc::Turbulence::kNone, 100.0).sigma_u_m_s, 0.0);
  // The clamp: below 10 ft the 10 ft values, above 1000 ft the 1000 ft values (L_u = h).
  dc::DrydenScales low = dc::dryden_scales(dc::Turbulence::kModerate, 0.2);
  EXPECT_EQ(low.L_u_m, a.L_u_m);
  EXPECT_EQ(low.sigma_u_m_s, a.sigma_u_m_s);
  EXPECT_EQ(dc::dryden_scales(dc::Turbulence::kModerate, NAN).L_w_m, a.L_w_m);
  dc::DrydenScales high = dc::dryden_scales(dc::Turbulence::kModerate, 2000.0);
  EXPECT_PRED2(near, high.L_w_m, 304.8);
  EXPECT_PRED2(near, high.L_u_m, 304.8);
  EXPECT_PRED2(near, high.sigma_u_m_s, high.sigma_w_m_s);
}

// V near 0: the filters use max(|V|, sigma_u, 0.1 m/s): V = 0, V = sigma_u and V = NaN give
// bit-identical turbulence, which stays finite and keeps changing.
TEST(Wind, ZeroAirspeedUsesSweepingFloor) {
  dc::WindSettings s;
  s.turbulence = dc::Turbulence::kModerate;
  s.seed = 5;
  const dc::DrydenScales sc = dc::dryden_scales(s.turbulence, 1.5);
  EXPECT_EQ(dc::dryden_convection_speed(sc, 0.0), sc.sigma_u_m_s);
  EXPECT_EQ(dc::dryden_convection_speed(sc, -7.0), 7.0);
  EXPECT_EQ(dc::dryden_convection_speed(dc::dryden_scales(dc::Turbulence::kNone, 1.5), 0.0),
            dc::kMinConvectionSpeed_m_s);
  dc::WindState a, b, c;
  dc::wind_reset(s, &a);
  dc::wind_reset(s, &b);
  dc::wind_reset(s, &c);
  Vec3 first = Vec3::Zero();
  for (int i = 0; i < 5000; ++i) {
    dc::wind_step(s, 1e-3, 1.5, 0.0, &a);
    dc::wind_step(s, 1e-3, 1.5, sc.sigma_u_m_s, &b);
    dc::wind_step(s, 1e-3, 1.5, NAN, &c);
    if (i == 0) first = dc::turbulence_W(a);
  }
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(a)), 0);
  EXPECT_EQ(std::memcmp(&a, &c, sizeof(a)), 0);
  EXPECT_TRUE(dc::turbulence_W(a).allFinite());
  EXPECT_GT((dc::turbulence_W(a) - first).norm(), 1e-3);
}

// Axes: u along the horizontal mean wind, v to its left, w up; dt <= 0 does nothing.
TEST(Wind, AxesFollowMeanWind) {
  dc::WindSettings s;
  s.mean_W = Vec3(0.0, 4.0, 1.0);  // wind towards +y: u = +y, v = -x
  s.turbulence = dc::Turbulence::kLight;
  dc::WindState st;
  dc::wind_reset(s, &st);
  dc::wind_step(s, 1e-3, 5.0, 4.0, &st);
  const Vec3 t = dc::turbulence_W(st);
  EXPECT_NEAR(t.x(), -st.uvw_m_s[1], 1e-15);
  EXPECT_NEAR(t.y(), st.uvw_m_s[0], 1e-15);
  EXPECT_EQ(t.z(), st.uvw_m_s[2]);
  const dc::WindState before = st;
  dc::wind_step(s, 0.0, 5.0, 4.0, &st);
  dc::wind_step(s, -1.0, 5.0, 4.0, &st);
  dc::wind_step(s, NAN, 5.0, 4.0, &st);
  EXPECT_EQ(std::memcmp(&before, &st, sizeof(st)), 0);
}
