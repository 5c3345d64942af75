// Sensor models and the sensors-mode plugin (plugin/sensors.h): the RNG, determinism of a copied
// mjData, idempotence under extra mj_forward, readings against MuJoCo's own sensors, dropouts,
// stuck sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "dualhex/plugin/ideal_measurement.h"
#include "dualhex/plugin/engine_plugin.h"
#include "dualhex/plugin/sensors.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "test_util.h"

namespace dualhex {
namespace {

using test::SourcePath;

TEST(Rng, SeededSequencesAndNormalMoments) {
  plugin::RngState a, b, c;
  plugin::rng_seed(a, 1);
  plugin::rng_seed(b, 1);
  plugin::rng_seed(c, 2);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = plugin::rng_next(a), y = plugin::rng_next(b), z = plugin::rng_next(c);
    ASSERT_EQ(x, y);
    differs = differs || x != z;
  }
  EXPECT_TRUE(differs);
  // 2e5 deviates: mean within 0.01, variance within 0.02 of N(0, 1) (about 4 sigma), the fourth
  // moment 3 within 0.09 (4 sigma of sqrt(96 / n)), and consecutive deviates uncorrelated:
  // lag-1 correlation within 0.01 (4.5 sigma of 1/sqrt(n)).
  double s1 = 0, s2 = 0, s4 = 0, lag = 0, prev = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = plugin::rng_normal(a);
    s1 += v;
    s2 += v * v;
    s4 += v * v * v * v;
    lag += v * prev;
    prev = v;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
  EXPECT_NEAR(s4 / n, 3.0, 0.09);
  EXPECT_NEAR(lag / n, 0.0, 0.01);
}

// A hovering vehicle in sensors mode.
struct Flight {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  plugin::VehiclePlugin* p = nullptr;  // owned by d

  explicit Flight(const plugin::SensorConfig& cfg, bool with_controller = true) {
    char err[1000] = "";
    m = mj_loadXML(SourcePath("models/scene.xml").c_str(), nullptr, err, sizeof(err));
    if (!m) throw std::runtime_error(err);
    std::string why;
    d = mj_makeData(m);
    p = plugin::VehiclePlugin::of(m, d);
    if (!p) throw std::runtime_error("no dualhex.vehicle instance");
    const control::VehicleParams params = plugin::controller_params_from_model(m, p->vehicle());
    control::ReferenceSpec ref;
    ref.path = control::PathType::kSetpoint;
    ref.setpoint_W = control::Vec3(0, 0, 1.5);
    p->set_controller(with_controller
                          ? std::make_shared<const control::Controller>(params, control::ControllerSettings{})
                          : nullptr);
    p->write_reference(m, d, control::evaluate_reference(ref, 0.0));
    control::EstimatorSettings es = plugin::estimator_settings_for(cfg, control::EstimatorSettings{});
    es.gravity_m_s2 = params.gravity_m_s2;
    if (!p->set_sensors(m, cfg, es, &why)) throw std::runtime_error(why);
    d->qpos[p->vehicle().root_qpos + 2] = 1.5;
    const double w = std::sqrt(params.mass_kg * params.gravity_m_s2 / 6.0 / params.C_L);
    for (const auto& r : p->vehicle().rotor_ids) d->act[r.act_adr] = w;
    mj_forward(m, d);
  }
  ~Flight() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) mj_step(m, d);
  }
};

plugin::SensorConfig sensors_on(std::uint64_t seed = 1) {
  plugin::SensorConfig c;
  c.mode = plugin::SensingMode::kSensors;
  c.seed = seed;
  return c;
}

bool same_state(const mjModel* m, const mjData* a, const mjData* b) {
  return std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * m->nq) == 0 &&
         std::memcmp(a->qvel, b->qvel, sizeof(mjtNum) * m->nv) == 0 &&
         std::memcmp(a->act, b->act, sizeof(mjtNum) * m->na) == 0 &&
         std::memcmp(a->plugin_state, b->plugin_state, sizeof(mjtNum) * m->npluginstate) == 0;
}

TEST(SensorsMode, PluginStateHoldsTheSensorsAndEstimator) {
  Flight f(sensors_on());
  // The fixed parts, then the delay lines' rows: 1 ms of command latency and of telemetry latency
  // at the 1 ms step are 1 command row and 2 telemetry rows of 6 doubles.
  EXPECT_EQ(f.m->npluginstate, plugin::PluginStateLayout::kDelayLines + 6 * (1 + 2));
}

TEST(SensorsMode, CopiedDataContinuesBitForBit) {
  Flight f(sensors_on());
  f.steps(500);
  mjData* c = mj_makeData(f.m);
  mj_copyData(c, f.m, f.d);
  for (int i = 0; i < 500; ++i) {
    mj_step(f.m, f.d);
    mj_step(f.m, c);
  }
  EXPECT_TRUE(same_state(f.m, f.d, c));
  EXPECT_GT(f.p->sensor_state(f.m, f.d).uwb.delivered, 40.0);
  mj_deleteData(c);
}

TEST(SensorsMode, ExtraForwardCallsChangeNothing) {
  Flight f(sensors_on());
  f.steps(300);
  mjData* c = mj_makeData(f.m);
  mj_copyData(c, f.m, f.d);
  for (int i = 0; i < 300; ++i) {
    mj_forward(f.m, f.d);  // as the runner does before logging; and twice
    mj_forward(f.m, f.d);
    mj_step(f.m, f.d);
    mj_step(f.m, c);
  }
  EXPECT_TRUE(same_state(f.m, f.d, c));
  mj_deleteData(c);
}

TEST(SensorsMode, SameSeedSameFlightOtherSeedOther) {
  Flight a(sensors_on(1)), b(sensors_on(1)), c(sensors_on(2));
  a.steps(1000);
  b.steps(1000);
  c.steps(1000);
  EXPECT_TRUE(same_state(a.m, a.d, b.d));
  EXPECT_NE(std::memcmp(a.d->qpos, c.d->qpos, sizeof(mjtNum) * a.m->nq), 0);
}

plugin::SensorConfig noise_free() {
  plugin::SensorConfig c = sensors_on();
  for (auto& p : c.imu) {
    p.gyro_noise_density = p.gyro_bias_turn_on = p.gyro_bias_instability = 0.0;
    p.accel_noise_density = p.accel_bias_turn_on = p.accel_bias_instability = 0.0;
    p.bits = 0;
    p.dlpf_gyro_hz = p.dlpf_accel_hz = 0.0;  // no filter, no vibration: the bare truth
    p.vibration = plugin::VibrationParams{};
  }
  c.uwb.position_std_m = c.uwb.velocity_std_m_s = c.uwb.bias_std_m = 0.0;
  return c;
}

TEST(SensorsMode, NoiseFreeReadingsMatchMujocoSensors) {
  // Accelerometer: MuJoCo's accelerometer of the previous step (the sensors sample before this
  // step's accelerations exist), to round-off (1e-12 m/s^2: the same mj_objectAcceleration).
  // Gyro: MuJoCo's gyro of this instant. Hovering under the controller; the lever arms and a
  // rotating flight are tests/sensor_statistics_test.cc's.
  Flight f(noise_free());
  f.steps(200);
  const int acc = f.m->sensor_adr[mj_name2id(f.m, mjOBJ_SENSOR, "fuselage_accel")];
  const int gyr = f.m->sensor_adr[mj_name2id(f.m, mjOBJ_SENSOR, "fuselage_gyro")];
  mj_forward(f.m, f.d);  // sensordata of this instant (the last step's is of the one before)
  for (int i = 0; i < 50; ++i) {
    mjtNum prev_acc[3];
    for (int k = 0; k < 3; ++k) prev_acc[k] = f.d->sensordata[acc + k];
    mj_step(f.m, f.d);
    mj_forward(f.m, f.d);  // samples at the new instant; sensordata is now of this instant
    const plugin::SensorState s = f.p->sensor_state(f.m, f.d);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.imu[0].accel[k], prev_acc[k], 1e-12);
      EXPECT_NEAR(s.imu[0].gyro[k], f.d->sensordata[gyr + k], 1e-12);
    }
  }
}

// A start in the air (issue 15): the rotors at hover and the frame IMUs vibrating. The boot
// replays the last alignment_s of the steady hover through the sensor models, so the estimate
// starts from window means: with noise-free parts, the fuselage attitude exact (1e-6 deg), the
// hinge angles within 0.025 deg (what is left of the vibration in a 0.4 s mean: at most
// A / (pi f T) = 0.0035 m/s^2, A = 3 x 0.37 m/s^2 after the DLPF, f = 252 Hz: 0.02 deg) and the
// position exact. Without the window the estimate starts from one sample, and a frame's vibration
// of that instant tilts it by the better part of a degree or more.
TEST(SensorsMode, AirStartIsAlignedOverAWindow) {
  for (const double window : {0.5, 0.0}) {
    plugin::SensorConfig c = noise_free();
    const plugin::ImuParams mpu = plugin::mpu6050_defaults();
    for (int k = 1; k < 3; ++k) {
      c.imu[k].vibration = mpu.vibration;
      c.imu[k].dlpf_gyro_hz = mpu.dlpf_gyro_hz;
      c.imu[k].dlpf_accel_hz = mpu.dlpf_accel_hz;
    }
    c.alignment_s = window;
    Flight f(c, false);  // the boot is the first forward's: no controller needed
    const control::Measurement e = f.p->estimate(f.m, f.d);
    const control::Measurement t = plugin::vehicle_truth(f.m, f.d, f.p->vehicle());
    const double hinge_err = std::max(Eigen::AngleAxisd(control::Mat3(e.top.R_WF.transpose() * t.top.R_WF)).angle(),
                                      Eigen::AngleAxisd(control::Mat3(e.bottom.R_WF.transpose() * t.bottom.R_WF)).angle());
    if (window > 0.0) {
      EXPECT_LT(Eigen::AngleAxisd(control::Mat3(e.R_WB.transpose() * t.R_WB)).angle(), 1e-6 * 3.14159265 / 180);
      EXPECT_LT(hinge_err, 0.025 * 3.14159265 / 180);
      EXPECT_LT((e.p_W - plugin::ideal_measurement(f.m, f.d, f.p->vehicle()).p_W).norm(), 1e-9);
    } else {
      EXPECT_GT(hinge_err, 0.5 * 3.14159265 / 180);
    }
  }
}

// The boot's position covariance is that of the window's mean: N = 25 fixes (0.5 s at 50 Hz,
// all at least the 20 ms latency old), P_pp = std^2 / N + bias_std^2 + (mean age)^2 v_std^2 / N
// (the mean carried to now at the mean velocity), P_vv = v_std^2 / N; to round-off.
TEST(SensorsMode, BootCovarianceIsTheWindowMeans) {
  Flight f(sensors_on(), false);
  const control::EstimatorState es = f.p->estimator_state(f.m, f.d);
  const control::KfSnapshot& k = f.p->estimator().current(es);
  const plugin::UwbParams u;
  const double n = 25.0, age = 0.26;  // ages 0.02 .. 0.50 s
  EXPECT_NEAR(k.P[0], u.position_std_m * u.position_std_m / n + u.bias_std_m * u.bias_std_m +
                          age * age * u.velocity_std_m_s * u.velocity_std_m_s / n, 1e-15);
  EXPECT_NEAR(k.P[3], u.velocity_std_m_s * u.velocity_std_m_s / n, 1e-15);
}

TEST(SensorsMode, NoiseFreeEstimateTracksTruth) {
  // Noise-free sensors, 2 s of hover: position within 5 mm, attitude within 0.1 deg of the truth.
  Flight f(noise_free());
  f.steps(2000);
  mj_forward(f.m, f.d);
  const control::Measurement e = f.p->estimate(f.m, f.d);
  const control::Measurement t = plugin::vehicle_truth(f.m, f.d, f.p->vehicle());
  EXPECT_LT((e.p_W - t.p_W).norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(control::Mat3(e.R_WB.transpose() * t.R_WB)).angle(), 0.1 * 3.14159265 / 180);
}

TEST(SensorsMode, DropoutStopsTheFixes) {
  plugin::SensorConfig c = sensors_on();
  c.uwb_dropouts.push_back({0.5, 0.5});
  Flight f(c);
  f.steps(500);
  const double before = f.p->sensor_state(f.m, f.d).uwb.delivered;
  f.steps(500);
  const double after = f.p->sensor_state(f.m, f.d).uwb.delivered;
  EXPECT_LE(after - before, 1.0);  // the fix measured just before the window arrives 20 ms late
  f.steps(500);
  EXPECT_GT(f.p->sensor_state(f.m, f.d).uwb.delivered - after, 20.0);
}

TEST(SensorsMode, StuckUwbRepeatsItsLastFixOnSchedule) {
  // Stuck from 0.5 s: the fixes keep coming at 50 Hz (the run and the filter go on) but every one
  // repeats the last fix measured before 0.5 s, bit for bit; without the fault they differ.
  plugin::SensorConfig c = sensors_on();
  c.stuck.push_back({plugin::StuckSensor::kUwb, 0.5});
  Flight f(c), healthy(sensors_on());
  f.steps(495);
  healthy.steps(495);
  const plugin::UwbState frozen = f.p->sensor_state(f.m, f.d).uwb;
  ASSERT_EQ(frozen.have_last, 1.0);
  f.steps(1000);
  healthy.steps(1000);
  const plugin::UwbState after = f.p->sensor_state(f.m, f.d).uwb;
  EXPECT_GT(after.delivered - frozen.delivered, 45.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(after.last_p[i], frozen.last_p[i]);
    EXPECT_EQ(after.last_v[i], frozen.last_v[i]);
    for (int j = 0; j < static_cast<int>(after.count); ++j) EXPECT_EQ(after.queue[j].p[i], frozen.last_p[i]);
  }
  EXPECT_NE(healthy.p->sensor_state(healthy.m, healthy.d).uwb.last_p[0], frozen.last_p[0]);
  // Up to the fault the flight is the healthy one, and the random streams stay aligned after it.
  EXPECT_EQ(f.p->sensor_state(f.m, f.d).rng.w[0], healthy.p->sensor_state(healthy.m, healthy.d).rng.w[0]);
}

TEST(SensorsMode, StuckGyroRepeatsItsLastReading) {
  // The top frame's gyro stuck from 0.3 s: its reading freezes while it still samples at 1 kHz;
  // the other gyros go on. A copied mjData continues bit for bit with the fault active.
  plugin::SensorConfig c = sensors_on();
  c.stuck.push_back({plugin::StuckSensor::kTopGyro, 0.3});
  Flight f(c);
  EXPECT_EQ(f.p->sensors().stuck_start(plugin::StuckSensor::kTopGyro), 0.3);
  EXPECT_TRUE(std::isinf(f.p->sensors().stuck_start(plugin::StuckSensor::kFuselageGyro)));
  f.steps(300);  // the last sample before the fault (t = 0.299 s)
  const plugin::SensorState before = f.p->sensor_state(f.m, f.d);
  f.steps(200);
  const plugin::SensorState after = f.p->sensor_state(f.m, f.d);
  EXPECT_EQ(after.imu[1].last_index - before.imu[1].last_index, 200.0);
  bool others_moved = false;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(after.imu[1].gyro[i], before.imu[1].gyro[i]);
    others_moved = others_moved || after.imu[0].gyro[i] != before.imu[0].gyro[i] ||
                   after.imu[2].gyro[i] != before.imu[2].gyro[i] || after.imu[1].accel[i] != before.imu[1].accel[i];
  }
  EXPECT_TRUE(others_moved);
  mjData* copy = mj_makeData(f.m);
  mj_copyData(copy, f.m, f.d);
  for (int i = 0; i < 300; ++i) {
    mj_step(f.m, f.d);
    mj_step(f.m, copy);
  }
  EXPECT_TRUE(same_state(f.m, f.d, copy));
  mj_deleteData(copy);
}

TEST(SensorsMode, StuckFromTheStartRepeatsTheFirstReading) {
  plugin::SensorConfig c = sensors_on();
  c.stuck.push_back({plugin::StuckSensor::kFuselageAccel, 0.0});
  Flight f(c);
  f.steps(1);
  const plugin::SensorState first = f.p->sensor_state(f.m, f.d);
  f.steps(100);
  const plugin::SensorState later = f.p->sensor_state(f.m, f.d);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(later.imu[0].accel[i], first.imu[0].accel[i]);
}

// Ideal sensing is the ideal tag: exactly ideal_measurement (the fuselage origin), and on the
// nominal vehicle, whose composite centre of mass is that origin, the truth to rounding (1e-12 m).
TEST(SensorsMode, IdealModeIsTheIdealTag) {
  plugin::SensorConfig c;  // ideal
  Flight f(c);
  f.steps(100);
  mj_forward(f.m, f.d);
  const control::Measurement e = f.p->estimate(f.m, f.d);
  const control::Measurement ideal = plugin::ideal_measurement(f.m, f.d, f.p->vehicle());
  const control::Measurement t = plugin::vehicle_truth(f.m, f.d, f.p->vehicle());
  EXPECT_EQ(e.p_W, ideal.p_W);
  EXPECT_LT((e.p_W - t.p_W).norm(), 1e-12);
  EXPECT_EQ(e.R_WB, t.R_WB);
  EXPECT_FALSE(f.p->sensors_enabled());
}

}  // namespace
}  // namespace dualhex
