// The sensor models against what they claim (issue 15, "unit tests that test the physics"):
//  (a) the noise statistics against the datasheet figures: white noise per sample, the
//      Gauss-Markov drift's stationary value, the turn-on bias, the quantisation step;
//  (b) the IMUs against MuJoCo's own gyro and accelerometer on the same sites, lever arms and
//      tilted mounts included, in a flight that rotates;
//  (c) the loop scheduler over an hour of simulated time at 1 ms and 0.5 ms steps;
//  (d) the digital low-pass filter: DC gain, cutoff and group delay against the analytic values;
//  (e) the rotor vibration: frequencies and amplitudes from an FFT of a frame IMU at constant
//      rotor speeds, and the DLPF's attenuation of it.
// Statistical tolerances are 4 standard errors of the estimate (stated at each check), so a
// correct model fails a check about once in 16000 runs; the seeds are fixed, so a run repeats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dualhex/controller/controller.h"
#include "dualhex/controller/digital_filter.h"
#include "dualhex/controller/loop_schedule.h"
#include "dualhex/plugin/sensors.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "test_util.h"

namespace dualhex {
namespace {

using test::SourcePath;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------
// A vehicle in sensors mode, from models/scene.xml or from an edit of it (mjSpec).

struct Rig {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  plugin::VehiclePlugin* p = nullptr;  // owned by d

  // edit: changes the parsed scene before it is compiled. gravity: false turns it off, so that a
  // vehicle at rest with its rotors stopped stays exactly at rest (every true reading is 0).
  Rig(const plugin::SensorConfig& cfg, bool gravity, bool controller,
      const std::function<void(mjSpec*)>& edit = nullptr) {
    char err[1000] = "";
    mjSpec* spec = mj_parseXML(SourcePath("models/scene.xml").c_str(), nullptr, err, sizeof(err));
    if (!spec) throw std::runtime_error(err);
    if (edit) edit(spec);
    m = mj_compile(spec, nullptr);
    mj_deleteSpec(spec);
    if (!m) throw std::runtime_error("compile failed");
    if (!gravity) m->opt.gravity[2] = 0.0;
    d = mj_makeData(m);
    p = plugin::VehiclePlugin::of(m, d);
    const control::VehicleParams params = plugin::controller_params_from_model(m, p->vehicle());
    p->set_controller(controller ? std::make_shared<const control::Controller>(params, control::ControllerSettings{})
                                 : nullptr);
    control::ReferenceSpec ref;
    ref.path = control::PathType::kSetpoint;
    ref.setpoint_W = control::Vec3(0, 0, 1.5);
    p->write_reference(m, d, control::evaluate_reference(ref, 0.0));
    control::EstimatorSettings es = plugin::estimator_settings_for(cfg, control::EstimatorSettings{});
    es.gravity_m_s2 = params.gravity_m_s2;
    std::string why;
    if (!p->set_sensors(m, cfg, es, &why)) throw std::runtime_error(why);
    d->qpos[p->vehicle().root_qpos + 2] = 1.5;
    if (controller) {
      const double w = std::sqrt(params.mass_kg * params.gravity_m_s2 / 6.0 / params.C_L);
      for (const auto& r : p->vehicle().rotor_ids) d->act[r.act_adr] = w;
    }
  }
  ~Rig() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  plugin::SensorState state() const { return p->sensor_state(m, d); }
};

plugin::SensorConfig sensors_on(std::uint64_t seed = 1) {
  plugin::SensorConfig c;
  c.mode = plugin::SensingMode::kSensors;
  c.seed = seed;
  return c;
}

// Everything off but what a test switches back on.
plugin::SensorConfig bare(std::uint64_t seed = 1) {
  plugin::SensorConfig c = sensors_on(seed);
  for (plugin::ImuParams& p : c.imu) {
    p.gyro_noise_density = p.gyro_bias_turn_on = p.gyro_bias_instability = 0.0;
    p.accel_noise_density = p.accel_bias_turn_on = p.accel_bias_instability = 0.0;
    p.bits = 0;
    p.gyro_range = p.accel_range = 0.0;  // no saturation (a frame on its stop sees 20 g)
    p.dlpf_gyro_hz = p.dlpf_accel_hz = 0.0;
    p.vibration = plugin::VibrationParams{};
  }
  return c;
}

struct Moments {
  double n = 0, s1 = 0, s2 = 0;
  void add(double x) {
    n += 1;
    s1 += x;
    s2 += x * x;
  }
  double mean() const { return s1 / n; }
  double var() const { return s2 / n - mean() * mean(); }
};

// IMU k's readings over `steps` physics steps: gyro and accelerometer, the three axes pooled.
void collect(Rig& r, int k, int steps, Moments* gyro, Moments* accel, std::vector<double>* gx = nullptr) {
  for (int n = 0; n < steps; ++n) {
    mj_step(r.m, r.d);
    const plugin::ImuState& s = r.state().imu[k];
    for (int i = 0; i < 3; ++i) {
      if (gyro) gyro->add(s.gyro[i]);
      if (accel) accel->add(s.accel[i]);
    }
    if (gx) gx->push_back(s.gyro[0]);
  }
}

// ---------------------------------------------------------------------------------------
// (a) Noise statistics. The vehicle is at rest with gravity off and its rotors stopped, so the
// true rate and specific force are exactly 0 and a reading is the error model alone.

// White noise: sigma = density sqrt(B), B = noise_bandwidth x rate (the datasheet density over
// the Nyquist band at 1 kHz). 60000 samples per sensor: the sample standard deviation has a
// relative standard error of 1/sqrt(2N) = 0.29 %; tolerance 4 of them, 1.2 %.
TEST(SensorNoise, WhiteNoisePerSampleIsDensityTimesRootBandwidth) {
  plugin::SensorConfig c = bare();
  const plugin::ImuParams datasheet[3] = {plugin::bmi088_defaults(), plugin::mpu6050_defaults(),
                                          plugin::mpu6050_defaults()};
  for (int k = 0; k < 3; ++k) {
    c.imu[k].gyro_noise_density = datasheet[k].gyro_noise_density;
    c.imu[k].accel_noise_density = datasheet[k].accel_noise_density;
  }
  Rig noisy(c, false, false);
  const int steps = 20000;
  Moments g[3], a[3];  // one flight, the three IMUs
  for (int n = 0; n < steps; ++n) {
    mj_step(noisy.m, noisy.d);
    const plugin::SensorState s = noisy.state();
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) {
        g[k].add(s.imu[k].gyro[i]);
        a[k].add(s.imu[k].accel[i]);
      }
  }
  const double B = c.noise_bandwidth_fraction * 1000.0;
  const double tol = 4.0 / std::sqrt(2.0 * 3.0 * steps);
  for (int k = 0; k < 3; ++k) {
    const double sg = datasheet[k].gyro_noise_density * std::sqrt(B);
    const double sa = datasheet[k].accel_noise_density * std::sqrt(B);
    EXPECT_NEAR(std::sqrt(g[k].var()) / sg, 1.0, tol) << plugin::kImuNames[k] << " gyro";
    EXPECT_NEAR(std::sqrt(a[k].var()) / sa, 1.0, tol) << plugin::kImuNames[k] << " accel";
    // Zero mean: 4 standard errors of the mean.
    EXPECT_NEAR(g[k].mean(), 0.0, 4.0 * sg / std::sqrt(3.0 * steps));
    EXPECT_NEAR(a[k].mean(), 0.0, 4.0 * sa / std::sqrt(3.0 * steps));
  }
  // Datasheet figures as numbers (the MPU6050: 0.005 deg/s/sqrt(Hz), 400 ug/sqrt(Hz)):
  // 0.112 deg/s and 8.77 mg per sample.
  EXPECT_NEAR(std::sqrt(g[1].var()) / kDeg, 0.005 * std::sqrt(500.0), 0.005 * std::sqrt(500.0) * tol);
  EXPECT_NEAR(std::sqrt(a[1].var()) / 9.80665, 400e-6 * std::sqrt(500.0), 400e-6 * std::sqrt(500.0) * tol);
}

// The noise enters before the part's low-pass filter: the output's variance is sigma^2 times
// the filter's noise gain sum(h^2) (h its impulse response). The filtered samples are
// correlated: the variance estimate's relative standard error is sqrt(2 sum(rho^2) / N), rho
// the output's autocorrelation; tolerance 4 of them on the standard deviation (half that).
TEST(SensorNoise, FilteredNoiseIsTheNoiseGainOfTheDlpf) {
  plugin::SensorConfig c = bare();
  const plugin::ImuParams mpu = plugin::mpu6050_defaults();
  c.imu[1].gyro_noise_density = mpu.gyro_noise_density;
  c.imu[1].dlpf_gyro_hz = mpu.dlpf_gyro_hz;
  c.imu[1].dlpf_order = mpu.dlpf_order;
  Rig r(c, false, false);
  Moments g;
  const int steps = 30000;
  collect(r, 1, steps, &g, nullptr);
  const control::LowPassDesign& f = r.p->sensors().gyro_filter(1);
  ASSERT_EQ(f.order, 4);
  std::vector<double> h;
  control::FilterState st;
  for (int n = 0; n < 4000; ++n) h.push_back(control::filter_step(f, st, n == 0 ? 1.0 : 0.0));
  double gain = 0.0;
  for (double x : h) gain += x * x;
  double sum_rho2 = 0.0;
  for (size_t lag = 0; lag < 200; ++lag) {
    double c_lag = 0.0;
    for (size_t n = 0; n + lag < h.size(); ++n) c_lag += h[n] * h[n + lag];
    sum_rho2 += (lag == 0 ? 1.0 : 2.0) * (c_lag / gain) * (c_lag / gain);
  }
  const double sigma = mpu.gyro_noise_density * std::sqrt(500.0) * std::sqrt(gain);
  const double tol = 4.0 * 0.5 * std::sqrt(2.0 * sum_rho2 / (3.0 * steps));
  EXPECT_NEAR(std::sqrt(g.var()) / sigma, 1.0, tol);
  // The noise gain is the filter's noise bandwidth over the 500 Hz band: a continuous 4th-order
  // Butterworth's is (pi / 8) / sin(pi / 8) fc = 193 Hz; the bilinear one's at 0.19 fs a little
  // less (the frequency warping). Within 3 %.
  EXPECT_NEAR(gain * 500.0 / ((kPi / 8.0) / std::sin(kPi / 8.0) * mpu.dlpf_gyro_hz), 1.0, 0.03);
}

// The drift: first-order Gauss-Markov with the stated stationary std. tau = 10 ms here (the
// datasheet's 100 s would need hours of samples); the alignment window (0.5 s = 50 tau) has
// made it stationary by t = 0. AR(1) samples, phi = exp(-dt / tau): the variance estimate's
// relative standard error is sqrt(2 (1 + phi^2) / ((1 - phi^2) N)) = 1.8 % over 60000; tolerance
// 4 of them on the std (half): 3.7 %. The lag-1 correlation is phi within 4 sqrt((1 - phi^2) / N).
TEST(SensorNoise, GaussMarkovDriftHasItsStationaryStdAndCorrelationTime) {
  plugin::SensorConfig c = bare(7);
  const double sigma = 10.0 / 3600.0 * kDeg, tau = 0.01;  // 10 deg/h
  c.imu[2].gyro_bias_instability = sigma;
  c.imu[2].gyro_bias_tau_s = tau;
  Rig r(c, false, false);
  Moments g;
  std::vector<double> x;
  const int steps = 20000;
  collect(r, 2, steps, &g, nullptr, &x);
  const double phi = std::exp(-0.001 / tau);
  const double n = 3.0 * steps;
  EXPECT_NEAR(std::sqrt(g.var()) / sigma, 1.0, 4.0 * 0.5 * std::sqrt(2.0 * (1 + phi * phi) / ((1 - phi * phi) * n)));
  double c0 = 0.0, c1 = 0.0;
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    c0 += x[i] * x[i];
    c1 += x[i] * x[i + 1];
  }
  EXPECT_NEAR(c1 / c0, phi, 4.0 * std::sqrt((1.0 - phi * phi) / steps));
}

// The turn-on offsets: drawn once per boot with the stated std. 1000 boots (seeds) x 3 axes per
// IMU: the sample std's relative standard error is 1/sqrt(2 x 3000) = 1.3 %; tolerance 5.2 %.
TEST(SensorNoise, TurnOnBiasHasItsStdAcrossBoots) {
  char err[1000] = "";
  test::ModelPtr m(mj_loadXML(SourcePath("models/scene.xml").c_str(), nullptr, err, sizeof(err)));
  ASSERT_NE(m, nullptr) << err;
  test::DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  Moments gb[3], ab[3];
  const int boots = 1000;
  for (int seed = 1; seed <= boots; ++seed) {
    plugin::SensorConfig c = sensors_on(seed);
    c.alignment_s = 0.0;  // the boot alone
    plugin::SensorSuite suite;
    std::string why;
    ASSERT_TRUE(suite.bind(m.get(), c, &why)) << why;
    plugin::SensorState s;
    control::EstimatorInput in;
    control::BootInput boot;
    bool booted = false;
    suite.sample(m.get(), d.get(), s, &in, &boot, &booted);
    ASSERT_TRUE(booted);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) {
        gb[k].add(s.imu[k].gyro_bias[i]);
        ab[k].add(s.imu[k].accel_bias[i]);
      }
  }
  const double tol = 4.0 / std::sqrt(2.0 * 3.0 * boots);
  const plugin::ImuParams parts[3] = {plugin::bmi088_defaults(), plugin::mpu6050_defaults(), plugin::mpu6050_defaults()};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(gb[k].s2 / gb[k].n) / parts[k].gyro_bias_turn_on, 1.0, tol);
    EXPECT_NEAR(std::sqrt(ab[k].s2 / ab[k].n) / parts[k].accel_bias_turn_on, 1.0, tol);
  }
}

// Quantisation: every reading is a whole number of LSBs (2 range / 2^16), and against the same
// flight unquantised (same seed: the LSB draws nothing) the error is uniform on [-LSB/2, LSB/2]:
// variance LSB^2 / 12, whose estimate has a relative standard error of
// sqrt(1/80 - 1/144) x 12 / sqrt(N) = 0.89 / sqrt(N); tolerance 4 of them. The datasheet noise
// after the DLPF is 1.1 to 11 LSB per sample, enough for the error to be uniform (its variance
// departs from LSB^2 / 12 by about exp(-2 pi^2 sigma^2 / LSB^2) < 1e-10).
TEST(SensorNoise, ReadingsAreWholeLsbsWithUniformRoundingError) {
  plugin::SensorConfig q = sensors_on(3), raw = sensors_on(3);
  for (plugin::ImuParams& p : raw.imu) p.bits = 0;
  Rig a(q, false, false), b(raw, false, false);
  const int steps = 20000;
  Moments eg[3], ea[3];
  double worst_frac = 0.0, worst_err = 0.0;
  for (int n = 0; n < steps; ++n) {
    mj_step(a.m, a.d);
    mj_step(b.m, b.d);
    const plugin::SensorState sa = a.state(), sb = b.state();
    for (int k = 0; k < 3; ++k) {
      const double lsb_g = 2.0 * q.imu[k].gyro_range / 65536.0, lsb_a = 2.0 * q.imu[k].accel_range / 65536.0;
      for (int i = 0; i < 3; ++i) {
        const double ng = sa.imu[k].gyro[i] / lsb_g, na = sa.imu[k].accel[i] / lsb_a;
        worst_frac = std::max({worst_frac, std::fabs(ng - std::nearbyint(ng)), std::fabs(na - std::nearbyint(na))});
        const double e_g = (sa.imu[k].gyro[i] - sb.imu[k].gyro[i]) / lsb_g;
        const double e_a = (sa.imu[k].accel[i] - sb.imu[k].accel[i]) / lsb_a;
        worst_err = std::max({worst_err, std::fabs(e_g), std::fabs(e_a)});
        eg[k].add(e_g);
        ea[k].add(e_a);
      }
    }
  }
  EXPECT_LT(worst_frac, 1e-9);        // whole LSBs (to the round-off of x / LSB)
  EXPECT_LE(worst_err, 0.5 + 1e-9);   // rounding to the nearest
  const double tol = 4.0 * 0.894 / std::sqrt(3.0 * steps);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(eg[k].s2 / eg[k].n * 12.0, 1.0, tol) << plugin::kImuNames[k];
    EXPECT_NEAR(ea[k].s2 / ea[k].n * 12.0, 1.0, tol) << plugin::kImuNames[k];
  }
}

// ---------------------------------------------------------------------------------------
// (b) The IMUs against MuJoCo's gyro and accelerometer on their sites, the sites moved off the
// bodies' origins and turned (a test-only edit of the model), in a flight that rotates: the
// fuselage spun up to (1, -0.8, 2) rad/s and the frames swinging, under the controller. Noise,
// filters and vibration off: the gyro is MuJoCo's of the same instant and the accelerometer
// MuJoCo's of the step before (the models sample before the step's accelerations exist), both
// to 1e-9 (round-off: the same MuJoCo functions on the same state).
TEST(SensorTruth, ImusEqualMujocoSensorsWithLeverArms) {
  auto edit = [](mjSpec* spec) {
    const struct {
      const char* name;
      double pos[3];
      double quat[4];
    } sites[3] = {{"imu_fuselage", {0.02, -0.015, 0.03}, {0.9659258, 0, 0, 0.2588190}},
                  {"imu_top", {0.05, 0.03, 0.01}, {0.9238795, 0.3826834, 0, 0}},
                  {"imu_bottom", {-0.04, 0.02, -0.012}, {0.9238795, 0, 0.3826834, 0}}};
    for (const auto& s : sites) {
      mjsSite* site = mjs_asSite(mjs_findElement(spec, mjOBJ_SITE, s.name));
      ASSERT_NE(site, nullptr) << s.name;
      for (int i = 0; i < 3; ++i) site->pos[i] = s.pos[i];
      for (int i = 0; i < 4; ++i) site->quat[i] = s.quat[i];
    }
  };
  Rig r(bare(), true, true, edit);
  const int root = r.p->vehicle().root_dof;
  r.d->qvel[root + 3] = 1.0;  // body angular velocity of the freejoint
  r.d->qvel[root + 4] = -0.8;
  r.d->qvel[root + 5] = 2.0;
  const char* gyro[3] = {"fuselage_gyro", "top_gyro", "bottom_gyro"};
  const char* acc[3] = {"fuselage_accel", "top_accel", "bottom_accel"};
  int ga[3], aa[3];
  for (int k = 0; k < 3; ++k) {
    ga[k] = r.m->sensor_adr[mj_name2id(r.m, mjOBJ_SENSOR, gyro[k])];
    aa[k] = r.m->sensor_adr[mj_name2id(r.m, mjOBJ_SENSOR, acc[k])];
  }
  mj_forward(r.m, r.d);
  double prev_acc[3][3];
  double worst_g = 0, worst_a = 0, lever = 0, rate_seen = 0;
  for (int n = 0; n < 400; ++n) {
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) prev_acc[k][i] = r.d->sensordata[aa[k] + i];
    // What the site's accelerometer would read at the body origin: the lever arm's part.
    mjtNum at_site[6], at_origin[6];
    mj_objectAcceleration(r.m, r.d, mjOBJ_SITE, mj_name2id(r.m, mjOBJ_SITE, "imu_top"), at_site, 0);
    mj_objectAcceleration(r.m, r.d, mjOBJ_XBODY, mj_name2id(r.m, mjOBJ_BODY, "top_frame"), at_origin, 0);
    for (int i = 3; i < 6; ++i) lever = std::max(lever, std::fabs(at_site[i] - at_origin[i]));
    mj_step(r.m, r.d);
    mj_forward(r.m, r.d);  // the sample of this instant; sensordata of this instant
    const plugin::SensorState s = r.state();
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) {
        worst_g = std::max(worst_g, std::fabs(s.imu[k].gyro[i] - r.d->sensordata[ga[k] + i]));
        worst_a = std::max(worst_a, std::fabs(s.imu[k].accel[i] - prev_acc[k][i]));
        rate_seen = std::max(rate_seen, std::fabs(s.imu[k].gyro[i]));
      }
  }
  EXPECT_LT(worst_g, 1e-9);
  EXPECT_LT(worst_a, 1e-9);
  // Not vacuous: the flight rotates, and the lever arm changes the specific force.
  EXPECT_GT(rate_seen, 1.0);
  EXPECT_GT(lever, 0.05);
}

// ---------------------------------------------------------------------------------------
// (c) The loop scheduler over an hour: MuJoCo's time is t += dt (rounding accumulates); every
// loop the controller and the sensors run (frames 1 kHz, attitude 500 Hz, position and the
// position filter 200 Hz, UWB 50 Hz) ticks t_end x rate times exactly, each tick index once, in
// order, never skipped or repeated, at 1 ms and at 0.5 ms physics steps.
TEST(LoopSchedule, EveryLoopTicksExactlyOverAnHourAtBothSteps) {
  const control::ControllerSettings cs;
  const plugin::SensorConfig sc;
  const double rates[5] = {cs.frame_rate_hz, cs.attitude_rate_hz, cs.position_rate_hz,
                           control::EstimatorSettings{}.kf_rate_hz, sc.uwb.rate_hz};
  ASSERT_EQ(rates[0], 1000.0);
  ASSERT_EQ(rates[4], 50.0);
  for (const double dt : {0.001, 0.0005}) {
    const long steps = std::lround(3600.0 / dt);
    double t = 0.0;
    double last[5] = {0, 0, 0, 0, 0};  // the tick at t = 0
    long ticks[5] = {1, 1, 1, 1, 1}, bad[5] = {0, 0, 0, 0, 0};
    for (long k = 1; k <= steps; ++k) {
      t += dt;
      const double ts = control::step_time(t, dt);
      for (int j = 0; j < 5; ++j) {
        const double n = control::tick_index(ts, rates[j]);
        if (n > last[j]) {
          bad[j] += n != last[j] + 1.0;  // a skipped index
          ++ticks[j];
          last[j] = n;
        }
        // The tick is the step where k dt reaches n / rate, not one later or earlier.
        bad[j] += std::floor(static_cast<double>(k) * dt * rates[j] + 1e-9) != n;
      }
    }
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(bad[j], 0) << rates[j] << " Hz at dt " << dt;
      EXPECT_EQ(ticks[j], std::lround(3600.0 * rates[j]) + 1) << rates[j] << " Hz at dt " << dt;  // + the tick at 0
    }
  }
}

// ---------------------------------------------------------------------------------------
// (d) The DLPF: a Butterworth has |H(0)| = 1, |H(fc)| = 1/sqrt(2) (pre-warped), and a DC group
// delay of 1 / (W sin(pi / 2n)). The delay is measured, not only computed: a ramp comes out
// exactly that many samples late once the start has died away (a unit-DC-gain filter's ramp
// lag is its DC group delay).
TEST(Dlpf, DcGainCutoffAndGroupDelayAreTheAnalyticOnes) {
  for (const int order : {1, 2, 3, 4, 8}) {
    for (const double fc : {116.0, 184.0, 188.0}) {
      const control::LowPassDesign f = control::butterworth_lowpass(order, fc, 1000.0);
      ASSERT_EQ(f.order, order);
      EXPECT_NEAR(control::filter_gain(f, 0.0), 1.0, 1e-12);
      EXPECT_NEAR(control::filter_gain(f, fc), 1.0 / std::sqrt(2.0), 1e-12);
      const double tau = control::dc_group_delay_samples(f);
      EXPECT_NEAR(tau / 1000.0, control::butterworth_dc_group_delay_s(order, fc, 1000.0), 1e-12);
      control::FilterState s;
      double y = 0.0;
      const int n = 3000;
      for (int k = 0; k <= n; ++k) y = control::filter_step(f, s, static_cast<double>(k));
      EXPECT_NEAR(static_cast<double>(n) - y, tau, 1e-8) << order << " " << fc;
      // Settled on a constant, it stays there: no start-up transient.
      control::FilterState c;
      control::filter_settle(f, c, 2.5);
      for (int k = 0; k < 10; ++k) EXPECT_NEAR(control::filter_step(f, c, 2.5), 2.5, 1e-12);
    }
  }
  // The MPU6050's DLPF_CFG 1 (188 Hz gyro / 184 Hz accel) as the models run it: 1.95 / 2.00 ms,
  // the register map's 1.9 / 2.0 ms; the BMI088's 116 Hz: 3.43 ms.
  const plugin::ImuParams mpu = plugin::mpu6050_defaults(), bmi = plugin::bmi088_defaults();
  EXPECT_NEAR(control::butterworth_dc_group_delay_s(mpu.dlpf_order, mpu.dlpf_gyro_hz, mpu.rate_hz), 1.95e-3, 0.01e-3);
  EXPECT_NEAR(control::butterworth_dc_group_delay_s(mpu.dlpf_order, mpu.dlpf_accel_hz, mpu.rate_hz), 2.00e-3, 0.01e-3);
  EXPECT_NEAR(control::butterworth_dc_group_delay_s(bmi.dlpf_order, bmi.dlpf_gyro_hz, bmi.rate_hz), 3.43e-3, 0.01e-3);
}

// ---------------------------------------------------------------------------------------
// (e) Vibration from an FFT of the top frame's IMU: the vehicle held still (its state put back
// after every step) and its top rotors at three constant speeds, so that each one's line stands
// alone. Each line is at its rotor's w / 2 pi (within a tenth of a bin of the peak's
// interpolated frequency) with the amplitude A (w / w_ref)^2 (the energy of its Hann-window lobe;
// 0.1 %: a Hann lobe leaks under 1e-5 of its energy beyond 8 bins, the next line is 190 bins
// away); the blade passage at 2 w / 2 pi shows on the axis, folded about the 500 Hz Nyquist
// frequency. With the DLPF on, each line is the filter's |H(f)| of that.

std::vector<std::complex<double>> fft(std::vector<std::complex<double>> x) {
  const size_t n = x.size();
  for (size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2.0 * kPi / static_cast<double>(len));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> wk(1.0, 0.0);
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = x[i + k], v = x[i + k + len / 2] * wk;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
  return x;
}

struct Line {
  double freq_hz, amplitude;
};

// The lines of a signal sampled at fs: each local maximum of the Hann spectrum above `floor`
// of the largest, its frequency by parabolic interpolation of |X| and its amplitude from the
// energy of the +-8 bins about it (Parseval, the positive-frequency half of a cosine's energy:
// A = sqrt(4 sum |X|^2 / (N sum w^2))).
std::vector<Line> lines(const std::vector<double>& x, double fs, double floor) {
  const size_t n = x.size();
  std::vector<std::complex<double>> v(n);
  double mean = 0.0, w2 = 0.0;
  for (double s : x) mean += s / static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n));
    v[i] = (x[i] - mean) * w;
    w2 += w * w;
  }
  const std::vector<std::complex<double>> X = fft(v);
  std::vector<double> mag(n / 2);
  double top = 0.0;
  for (size_t k = 0; k < n / 2; ++k) top = std::max(top, mag[k] = std::abs(X[k]));
  std::vector<Line> out;
  for (size_t k = 9; k + 9 < n / 2; ++k) {
    if (!(mag[k] > floor * top && mag[k] >= mag[k - 1] && mag[k] > mag[k + 1])) continue;
    const double a = mag[k - 1], b = mag[k], c = mag[k + 1];
    const double shift = 0.5 * (a - c) / (a - 2.0 * b + c);
    double e = 0.0;
    for (size_t j = k - 8; j <= k + 8; ++j) e += std::norm(X[j]);
    out.push_back({(static_cast<double>(k) + shift) * fs / static_cast<double>(n),
                   std::sqrt(4.0 * e / (static_cast<double>(n) * w2))});
  }
  return out;
}

TEST(Vibration, FrameImuLinesAreAtTheRotorFrequenciesWithTheirAmplitudes) {
  const double w[3] = {1500.0, 1650.0, 1800.0};  // rotors 1-3, rad/s
  for (const bool dlpf : {false, true}) {
    plugin::SensorConfig c = bare(5);
    const plugin::ImuParams mpu = plugin::mpu6050_defaults();
    c.imu[1].vibration = mpu.vibration;
    if (dlpf) {
      c.imu[1].dlpf_order = mpu.dlpf_order;
      c.imu[1].dlpf_gyro_hz = mpu.dlpf_gyro_hz;
      c.imu[1].dlpf_accel_hz = mpu.dlpf_accel_hz;
    }
    Rig r(c, true, false);
    const plugin::VehicleModel& v = r.p->vehicle();
    std::vector<double> q0(r.d->qpos, r.d->qpos + r.m->nq);
    auto hold = [&] {
      for (int i = 0; i < r.m->nq; ++i) r.d->qpos[i] = q0[i];
      for (int i = 0; i < r.m->nv; ++i) r.d->qvel[i] = 0.0;
      for (int i = 0; i < 6; ++i) r.d->act[v.rotor_ids[i].act_adr] = i < 3 ? w[i] : 0.0;
    };
    hold();
    const size_t n = 8192;
    std::vector<double> ax, ay, az, gx;
    for (size_t k = 0; k < n; ++k) {
      mj_step(r.m, r.d);
      hold();
      const plugin::ImuState& s = r.state().imu[1];
      ax.push_back(s.accel[0]);
      ay.push_back(s.accel[1]);
      az.push_back(s.accel[2]);
      gx.push_back(s.gyro[0]);
    }
    const plugin::VibrationParams& vp = mpu.vibration;
    const control::LowPassDesign& fa = r.p->sensors().accel_filter(1);
    const control::LowPassDesign& fg = r.p->sensors().gyro_filter(1);
    const double bin = 1000.0 / static_cast<double>(n);
    for (const auto* sig : {&ax, &ay, &gx}) {
      const std::vector<Line> found = lines(*sig, 1000.0, 0.02);
      ASSERT_EQ(found.size(), 3u) << (dlpf ? "dlpf" : "raw");
      const bool is_gyro = sig == &gx;
      for (int i = 0; i < 3; ++i) {
        const double f = w[i] / (2.0 * kPi);
        const double amp = (is_gyro ? vp.gyro_1x : vp.accel_1x) * (w[i] / vp.reference_speed) * (w[i] / vp.reference_speed) *
                           control::filter_gain(is_gyro ? fg : fa, f);
        EXPECT_NEAR(found[i].freq_hz, f, 0.1 * bin);
        EXPECT_NEAR(found[i].amplitude / amp, 1.0, 1e-3) << "line " << i << (is_gyro ? " gyro" : " accel");
      }
    }
    if (!dlpf) {
      // Blade passage on the rotor axis at 2 f, folded into [0, 500] Hz by the 1 kHz sampling.
      struct Want {
        double f, amp;
      };
      std::vector<Want> want;
      for (int i = 0; i < 3; ++i) {
        const double f2 = 2.0 * w[i] / (2.0 * kPi);
        want.push_back({std::fabs(f2 - 1000.0 * std::nearbyint(f2 / 1000.0)),
                        vp.accel_2x * (w[i] / vp.reference_speed) * (w[i] / vp.reference_speed)});
      }
      std::sort(want.begin(), want.end(), [](const Want& a, const Want& b) { return a.f < b.f; });
      const std::vector<Line> found = lines(az, 1000.0, 0.02);
      ASSERT_EQ(found.size(), 3u);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(found[i].freq_hz, want[i].f, 0.1 * bin);
        EXPECT_NEAR(found[i].amplitude / want[i].amp, 1.0, 1e-3) << "blade passage " << i;
      }
    }
  }
}

}  // namespace
}  // namespace dualhex
