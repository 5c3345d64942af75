#include "dualhex/plugin/sensors.h"
#include "dualhex/controller/loop_schedule.h"
#include "dualhex/plugin/instance_names.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dualhex::plugin {
namespace {
using control::step_time;
using control::tick_index;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG0 = 9.80665;  // the datasheets' g



// Turns a reading into what the part outputs: saturation at its range, then its ADC's LSB.
double digitise(double x, double range, int bits) {
  if (!(range > 0.0)) return x;
  x = std::clamp(x, -range, range);
  if (bits <= 0) return x;
  const double lsb = 2.0 * range / std::ldexp(1.0, bits);
  return lsb * std::nearbyint(x / lsb);
}

// First-order Gauss-Markov step with stationary std sigma and correlation time tau.
double gauss_markov(double x, double sigma, double tau, double dt, RngState& rng) {
  if (!(sigma > 0.0)) return 0.0;
  const double phi = std::exp(-dt / tau);
  return phi * x + sigma * std::sqrt(std::max(0.0, 1.0 - phi * phi)) * rng_normal(rng);
}

}  // namespace

// ---------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------
// Datasheet figures (plugin/README.md, "Sensors", says which are datasheet and which chosen).

ImuParams bmi088_defaults() {
  ImuParams p;
  p.part = "BMI088";
  p.rate_hz = 1000.0;                          // gyro ODR 1000 Hz (2000 max), accel 1600 Hz max
  p.gyro_noise_density = 0.014 * kDeg;         // datasheet: 0.014 deg/s/sqrt(Hz)
  p.gyro_bias_turn_on = 0.05 * kDeg;           // residual after a boot calibration (raw: +-1 deg/s)
  p.gyro_bias_instability = 2.0 / 3600.0 * kDeg;  // datasheet bias stability 2 deg/h
  p.gyro_bias_tau_s = 100.0;
  p.gyro_range = 2000.0 * kDeg;                // +-2000 deg/s
  p.accel_noise_density = 175e-6 * kG0;        // datasheet: 175 ug/sqrt(Hz)
  p.accel_bias_turn_on = 2e-3 * kG0;           // residual after a level calibration (raw: +-20 mg)
  p.accel_bias_instability = 0.1e-3 * kG0;     // chosen: 0.1 mg
  p.accel_bias_tau_s = 100.0;
  p.accel_range = 24.0 * kG0;                  // +-24 g
  p.bits = 16;
  // DLPF: GYRO_BANDWIDTH 0x02, the 1000 Hz ODR setting, filter bandwidth 116 Hz (datasheet). The
  // accelerometer has no 1000 Hz ODR; chosen: the gyro's cutoff, so that the attitude filter
  // compares two signals of the same delay. The order is the MPU6050's (below): the datasheet
  // gives no delay to fit one to.
  p.dlpf_order = 4;
  p.dlpf_gyro_hz = 116.0;
  p.dlpf_accel_hz = 116.0;
  return p;
}

ImuParams mpu6050_defaults() {
  ImuParams p;
  p.part = "MPU6050";
  p.rate_hz = 1000.0;                          // gyro up to 8 kHz, accel 1 kHz
  p.gyro_noise_density = 0.005 * kDeg;         // datasheet: rate noise spectral density 0.005 deg/s/sqrt(Hz)
  p.gyro_bias_turn_on = 0.1 * kDeg;            // residual after a boot calibration (raw: +-20 deg/s)
  p.gyro_bias_instability = 10.0 / 3600.0 * kDeg;  // chosen: 10 deg/h (no datasheet figure)
  p.gyro_bias_tau_s = 100.0;
  p.gyro_range = 2000.0 * kDeg;                // FS_SEL 3: +-2000 deg/s
  p.accel_noise_density = 400e-6 * kG0;        // datasheet: 400 ug/sqrt(Hz)
  p.accel_bias_turn_on = 3e-3 * kG0;           // residual after calibration (raw: +-50 mg x, y)
  p.accel_bias_instability = 0.2e-3 * kG0;     // chosen: 0.2 mg
  p.accel_bias_tau_s = 100.0;
  p.accel_range = 16.0 * kG0;                  // AFS_SEL 3: +-16 g
  p.bits = 16;
  // DLPF_CFG 1, the widest setting at a 1 kHz sample rate (register map, register 26): accel
  // 184 Hz / 2.0 ms, gyro 188 Hz / 1.9 ms. The register map gives no filter order; a 4th-order
  // Butterworth at 1 kHz has DC group delays of 2.00 / 1.95 ms at those cutoffs (the datasheet's
  // delays), a 2nd-order one 1.08 / 1.06 ms.
  p.dlpf_order = 4;
  p.dlpf_gyro_hz = 188.0;
  p.dlpf_accel_hz = 184.0;
  // Rotor vibration on the frame (plugin/README.md, "Vibration"): per rotor at 1600 rad/s (hover
  // is 1582 rad/s), once per revolution 2.0 m/s^2 in the rotor plane and 2.5 deg/s about it, and
  // 1.0 m/s^2 along the axis at blade passage.
  p.vibration.accel_1x = 2.0;
  p.vibration.accel_2x = 1.0;
  p.vibration.gyro_1x = 2.5 * kDeg;
  p.vibration.reference_speed = 1600.0;
  return p;
}

std::string validate_sensor_config(const SensorConfig& c, const control::EstimatorSettings& e, double timestep_s) {
  const double physics_hz = 1.0 / timestep_s;
  for (int k = 0; k < 3; ++k)
    if (c.imu[k].rate_hz * timestep_s > 1.0 + 1e-9)
      return std::string("imu ") + kImuNames[k] + " rate " + std::to_string(c.imu[k].rate_hz) +
             " Hz is faster than the physics (" + std::to_string(physics_hz) + " Hz)";
  for (int k = 0; k < 3; ++k) {
    const ImuParams& p = c.imu[k];
    const double cut[2] = {p.dlpf_gyro_hz, p.dlpf_accel_hz};
    const char* what[2] = {"dlpf_gyro", "dlpf_accel"};
    for (int j = 0; j < 2; ++j)
      if (cut[j] > 0.0 && !(cut[j] < 0.5 * p.rate_hz))
        return std::string("imu ") + kImuNames[k] + " " + what[j] + " " + std::to_string(cut[j]) +
               " Hz must be below half its rate (" + std::to_string(0.5 * p.rate_hz) + " Hz)";
    if ((cut[0] > 0.0 || cut[1] > 0.0) && p.dlpf_order < 1)
      return std::string("imu ") + kImuNames[k] + " dlpf_order must be at least 1 with a DLPF cutoff given";
  }
  if (!(c.alignment_s >= 0.0 && c.alignment_s <= 60.0))
    return "alignment " + std::to_string(c.alignment_s) + " s is out of range; allowed: [0, 60] s";
  if (c.uwb.rate_hz * timestep_s > 1.0 + 1e-9) return "uwb rate is faster than the physics";
  const double max_latency = (control::kKfHistory - 1) / e.kf_rate_hz - 1.0 / e.kf_rate_hz;
  if (c.uwb.latency_s > max_latency + 1e-12)
    return "uwb latency " + std::to_string(c.uwb.latency_s) + " s exceeds what the estimator keeps (" +
           std::to_string(max_latency) + " s)";
  if ((c.uwb.latency_s + 1.0 / physics_hz) * c.uwb.rate_hz + 1.0 > kUwbQueue)
    return "uwb latency x rate needs more than " + std::to_string(kUwbQueue) + " fixes in flight";
  return "";
}

control::EstimatorSettings estimator_settings_for(const SensorConfig& c, control::EstimatorSettings e) {
  e.uwb_position_std_m = std::hypot(c.uwb.position_std_m, 0.0);
  e.uwb_velocity_std_m_s = c.uwb.velocity_std_m_s;
  return e;
}

// ---------------------------------------------------------------------------------------

bool SensorSuite::bind(const mjModel* m, const SensorConfig& config, std::string* error, int instance) {
  config_ = config;
  const std::string pre = instance_prefix(m, instance);  // the vehicle's attach prefix
  const char* gyros[3] = {"fuselage_gyro", "top_gyro", "bottom_gyro"};
  for (int k = 0; k < 3; ++k) {
    const int g = find_in_instance(m, instance, mjOBJ_SENSOR, gyros[k]);
    if (g < 0 || m->sensor_type[g] != mjSENS_GYRO) {
      *error = "sensor '" + pre + gyros[k] + "': a <gyro> of that name is required in sensors mode";
      return false;
    }
    gyro_adr_[k] = m->sensor_adr[g];
    site_[k] = find_in_instance(m, instance, mjOBJ_SITE, kImuSiteNames[k]);
    if (site_[k] < 0 || m->sensor_objid[g] != site_[k]) {
      *error = "sensor '" + pre + gyros[k] + "': must sit on site '" + pre + kImuSiteNames[k] + "'";
      return false;
    }
  }
  uwb_site_ = site_[0];
  const int fp = find_in_instance(m, instance, mjOBJ_SENSOR, "fuselage_pos");
  if (fp >= 0 && m->sensor_type[fp] == mjSENS_FRAMEPOS) uwb_pos_adr_ = m->sensor_adr[fp];
  for (int k = 0; k < 3; ++k) {
    const ImuParams& p = config_.imu[k];
    gyro_lpf_[k] = control::butterworth_lowpass(p.dlpf_order, p.dlpf_gyro_hz, p.rate_hz);
    accel_lpf_[k] = control::butterworth_lowpass(p.dlpf_order, p.dlpf_accel_hz, p.rate_hz);
  }
  // The rotors (the vibration's sources): actuators rotor1..rotor6 on their sites, the speed
  // their activation, the spin the sign of the gear's drag term (- counter-clockwise).
  vibration_on_ = false;
  for (int k = 0; k < 3; ++k) vibration_on_ = vibration_on_ || config_.imu[k].vibration.on();
  for (int i = 0; i < kSensorRotors; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    const int a = find_in_instance(m, instance, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0 || m->actuator_actadr[a] < 0 || m->actuator_trntype[a] != mjTRN_SITE) {
      if (!vibration_on_) continue;
      *error = "actuator '" + pre + name + "': a site actuator with a rotor speed is required for the IMU vibration";
      return false;
    }
    rotor_act_[i] = m->actuator_actadr[a] + m->actuator_actnum[a] - 1;
    rotor_site_[i] = m->actuator_trnid[2 * a];
    rotor_spin_[i] = m->actuator_gear[6 * a + 5] < 0.0 ? 1.0 : -1.0;
  }
  return true;
}

bool SensorSuite::uwb_in_dropout(double t) const {
  for (const Dropout& w : config_.uwb_dropouts)
    if (t + 1e-9 >= w.start_s && t + 1e-9 < w.start_s + w.duration_s) return true;
  return false;
}

double SensorSuite::stuck_start(StuckSensor which) const {
  double t = HUGE_VAL;
  for (const Stuck& k : config_.stuck)
    if (k.sensor == which) t = std::min(t, k.start_s);
  return t;
}

double SensorSuite::noise_std(double density, double rate_hz) const {
  return density * std::sqrt(config_.noise_bandwidth_fraction * rate_hz);
}

void SensorSuite::uwb_truth(const mjModel* m, const mjData* d, double p[3], double v[3]) const {
  // The tag is at the fuselage's IMU site: framepos (pos stage, current at control time).
  for (int i = 0; i < 3; ++i) p[i] = uwb_pos_adr_ >= 0 ? d->sensordata[uwb_pos_adr_ + i] : d->site_xpos[3 * uwb_site_ + i];
  mjtNum res[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, uwb_site_, res, 0);
  for (int i = 0; i < 3; ++i) v[i] = res[3 + i];
}

void SensorSuite::capture_accel(const mjModel* m, const mjData* d, SensorState& s) const {
  const double step = std::round(step_time(d->time, m->opt.timestep) / m->opt.timestep);
  const int slot = static_cast<int>(std::fmod(step, 2.0));
  for (int k = 0; k < 3; ++k) {
    mjtNum res[6];
    // What MuJoCo's accelerometer computes: the site's linear acceleration minus gravity, in
    // its own axes (cacc carries -g; the plugin's SENSOR compute runs after mj_rnePostConstraint).
    mj_objectAcceleration(m, d, mjOBJ_SITE, site_[k], res, 1);
    ImuState& st = s.imu[k];
    for (int i = 0; i < 3; ++i) st.f[slot][i] = res[3 + i];
    st.f_step[slot] = step;
  }
}

void SensorSuite::true_specific_force(const mjModel* m, const mjData* d, int k, ImuState& st, double dt, bool first,
                                      double f_local[3]) const {
  mjtNum res[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, site_[k], res, 0);
  double v_prev[3];
  for (int i = 0; i < 3; ++i) {
    v_prev[i] = st.v_prev_W[i];
    st.v_prev_W[i] = res[3 + i];
  }
  // MuJoCo's accelerometer of the previous physics step (capture_accel), when it ran.
  const double prev = std::round(step_time(d->time, m->opt.timestep) / m->opt.timestep) - 1.0;
  const int slot = prev >= 0.0 ? static_cast<int>(std::fmod(prev, 2.0)) : 0;
  if (prev >= 0.0 && st.f_step[slot] == prev) {
    for (int i = 0; i < 3; ++i) f_local[i] = st.f[slot][i];
    return;
  }
  // Otherwise (the first sample, or a model stepped with sensors disabled): the site velocity
  // differenced over the sample interval (at rest for the first sample), minus gravity.
  double a_W[3];
  for (int i = 0; i < 3; ++i) a_W[i] = first ? 0.0 : (res[3 + i] - v_prev[i]) / dt;
  const mjtNum* R = d->site_xmat + 9 * site_[k];  // row-major, local -> world
  for (int j = 0; j < 3; ++j) {
    f_local[j] = 0.0;
    for (int i = 0; i < 3; ++i) f_local[j] += R[3 * i + j] * (a_W[i] - m->opt.gravity[i]);
  }
}

void SensorSuite::advance_rotor_phases(const mjData* d, double t, SensorState& s) const {
  if (!vibration_on_) return;
  if (s.phase_time >= 0.0 && t > s.phase_time)
    for (int i = 0; i < kSensorRotors; ++i)
      s.rotor_phase[i] = advance_rotor_phase(s.rotor_phase[i], std::max(0.0, d->act[rotor_act_[i]]), t - s.phase_time);
  s.phase_time = t;
}

void SensorSuite::add_vibration(const mjData* d, int k, const double phase[], double dt_s, double accel[3],
                                double gyro[3]) const {
  const VibrationParams& vp = config_.imu[k].vibration;
  if (!vp.on()) return;
  const int first = k == 2 ? 3 : 0, last = k == 1 ? 3 : kSensorRotors;  // top 1-3, bottom 4-6, fuselage all
  const mjtNum* Ri = d->site_xmat + 9 * site_[k];
  for (int i = first; i < last; ++i) {
    const double w = std::max(0.0, d->act[rotor_act_[i]]);
    const double phi = dt_s == 0.0 ? phase[i] : advance_rotor_phase(phase[i], w, dt_s);
    double a_r[3] = {0, 0, 0}, g_r[3] = {0, 0, 0};
    add_rotor_vibration(vp, w, phi, rotor_spin_[i], a_r, g_r);
    // Rotor axes -> world -> IMU axes: v_imu = Ri^T Rr v_r.
    const mjtNum* Rr = d->site_xmat + 9 * rotor_site_[i];
    double a_W[3], g_W[3];
    for (int r = 0; r < 3; ++r) {
      a_W[r] = Rr[3 * r] * a_r[0] + Rr[3 * r + 1] * a_r[1] + Rr[3 * r + 2] * a_r[2];
      g_W[r] = Rr[3 * r] * g_r[0] + Rr[3 * r + 1] * g_r[1] + Rr[3 * r + 2] * g_r[2];
    }
    for (int c = 0; c < 3; ++c) {
      accel[c] += Ri[c] * a_W[0] + Ri[3 + c] * a_W[1] + Ri[6 + c] * a_W[2];
      gyro[c] += Ri[c] * g_W[0] + Ri[3 + c] * g_W[1] + Ri[6 + c] * g_W[2];
    }
  }
}

void SensorSuite::read_imu(int k, ImuState& st, RngState& rng, const double rate[3], const double force[3],
                           double dt, bool settle, bool gyro_stuck, bool accel_stuck) const {
  const ImuParams& p = config_.imu[k];
  const double sg = noise_std(p.gyro_noise_density, p.rate_hz);
  const double sa = noise_std(p.accel_noise_density, p.rate_hz);
  for (int i = 0; i < 3; ++i) {
    st.gyro_drift[i] = gauss_markov(st.gyro_drift[i], p.gyro_bias_instability, p.gyro_bias_tau_s, dt, rng);
    st.accel_drift[i] = gauss_markov(st.accel_drift[i], p.accel_bias_instability, p.accel_bias_tau_s, dt, rng);
    // What the sensing element sees, then the part's filter, then its output register.
    const double w = rate[i] + st.gyro_bias[i] + st.gyro_drift[i] + sg * rng_normal(rng);
    const double a = force[i] + st.accel_bias[i] + st.accel_drift[i] + sa * rng_normal(rng);
    if (settle) {  // a filter starts settled on its first input: no start-up transient
      control::filter_settle(gyro_lpf_[k], st.gyro_lpf[i], w);
      control::filter_settle(accel_lpf_[k], st.accel_lpf[i], a);
    }
    const double wf = control::filter_step(gyro_lpf_[k], st.gyro_lpf[i], w);
    const double af = control::filter_step(accel_lpf_[k], st.accel_lpf[i], a);
    if (!gyro_stuck) st.gyro[i] = digitise(wf, p.gyro_range, p.bits);
    if (!accel_stuck) st.accel[i] = digitise(af, p.accel_range, p.bits);
  }
}

void SensorSuite::sample_imu(const mjModel* m, const mjData* d, int k, SensorState& s, control::ImuSample* out) const {
  const ImuParams& p = config_.imu[k];
  ImuState& st = s.imu[k];
  const double n = tick_index(step_time(d->time, m->opt.timestep), p.rate_hz);
  out->fresh = false;
  if (!(n > st.last_index)) return;
  const bool first = st.last_index < 0.0;
  const double dt = first ? 1.0 / p.rate_hz : (n - st.last_index) / p.rate_hz;
  st.last_index = n;
  double force[3];
  true_specific_force(m, d, k, st, dt, first, force);
  // Angular rate of the site in its own axes: what MuJoCo's gyro sensor computes, but from the
  // state now. (The sensors run in the PASSIVE compute, before MuJoCo's velocity-stage sensordata of
  // this step exists: sensordata would be one forward old.)
  mjtNum rate[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, site_[k], rate, 1);
  add_vibration(d, k, s.rotor_phase, 0.0, force, rate);
  // Stuck parts keep their last reading (the first one if they are stuck from the start).
  const double t_n = n / p.rate_hz;
  const bool gyro_stuck = !first && stuck_at(static_cast<StuckSensor>(k), t_n);
  const bool accel_stuck = !first && stuck_at(static_cast<StuckSensor>(3 + k), t_n);
  read_imu(k, st, s.rng, rate, force, dt, first && st.warm == 0.0, gyro_stuck, accel_stuck);
  out->fresh = true;
  out->t_s = t_n;
  out->dt_s = dt;
  out->gyro_rad_s = control::Vec3(st.gyro[0], st.gyro[1], st.gyro[2]);
  out->accel_m_s2 = control::Vec3(st.accel[0], st.accel[1], st.accel[2]);
}

void SensorSuite::align(const mjModel* m, const mjData* d, double t, SensorState& s, control::BootInput* boot) const {
  // Its own random stream: the run's (s.rng) is then the same whatever the window and whether
  // the IMUs vibrate, so that switching either changes the model, not the dice.
  RngState rng;
  rng_seed(rng, config_.seed ^ 0x9e3779b97f4a7c15ULL);
  // The rotors' angles now: independent (the ESCs do not synchronise them).
  for (int i = 0; i < kSensorRotors; ++i) s.rotor_phase[i] = 2.0 * kPi * rng_uniform(rng);
  const double T = config_.alignment_s;
  boot->t_s = t;
  const mjtNum* Rf = d->site_xmat + 9 * site_[0];
  boot->yaw_rad = std::atan2(Rf[3], Rf[0]);  // heading aligned at boot (no magnetometer)
  // The IMUs: the last T seconds of the steady flight, each at its rate, the rotors' angles run
  // back from their values now; the mean of the readings after the first fifth (the filters' start
  // has long decayed by then) is the alignment.
  for (int k = 0; k < 3; ++k) {
    const ImuParams& p = config_.imu[k];
    ImuState& st = s.imu[k];
    mjtNum rate_now[6];
    mj_objectVelocity(m, d, mjOBJ_SITE, site_[k], rate_now, 1);
    const mjtNum* R = d->site_xmat + 9 * site_[k];
    double force_now[3];  // steady: no acceleration, the specific force is -g
    for (int j = 0; j < 3; ++j) force_now[j] = -(R[j] * m->opt.gravity[0] + R[3 + j] * m->opt.gravity[1] + R[6 + j] * m->opt.gravity[2]);
    const long n = std::lround(T * p.rate_hz);
    const long skip = n / 5;
    control::Vec3 sum = control::Vec3::Zero();
    for (long j = n; j >= 1; --j) {
      double force[3] = {force_now[0], force_now[1], force_now[2]};
      double rate[3] = {rate_now[0], rate_now[1], rate_now[2]};
      add_vibration(d, k, s.rotor_phase, -static_cast<double>(j) / p.rate_hz, force, rate);
      read_imu(k, st, rng, rate, force, 1.0 / p.rate_hz, j == n, false, false);
      if (n - j >= skip) sum += control::Vec3(st.accel[0], st.accel[1], st.accel[2]);
    }
    st.warm = n > 0 ? 1.0 : 0.0;
    if (n - skip > 0) boot->accel_m_s2[k] = sum / static_cast<double>(n - skip);  // else: the first sample (sample())
  }
  // The UWB: the fixes measured in the window and delivered by now (at least latency old). The
  // position is their mean carried to now at their mean velocity.
  const UwbParams& u = config_.uwb;
  double p[3], v[3];
  uwb_truth(m, d, p, v);
  control::Vec3 sum_p = control::Vec3::Zero(), sum_v = control::Vec3::Zero();
  double sum_back = 0.0;
  int count = 0;
  for (long j = std::lround(std::floor(T * u.rate_hz)); j >= 1; --j) {
    const double back = static_cast<double>(j) / u.rate_hz;
    if (back + 1e-9 < u.latency_s) continue;
    for (int i = 0; i < 3; ++i) {
      sum_p[i] += p[i] - v[i] * back + s.uwb.bias[i] + u.position_std_m * rng_normal(rng);
      sum_v[i] += v[i] + u.velocity_std_m_s * rng_normal(rng);
    }
    sum_back += back;
    ++count;
  }
  if (count == 0) {  // no window: one fix now, the part's own noise
    for (int i = 0; i < 3; ++i) {
      boot->p_W[i] = p[i] + s.uwb.bias[i] + u.position_std_m * rng_normal(rng);
      boot->v_W[i] = v[i] + u.velocity_std_m_s * rng_normal(rng);
    }
    boot->p_std_m = std::hypot(u.position_std_m, u.bias_std_m);
    boot->v_std_m_s = u.velocity_std_m_s;
    return;
  }
  const double c = count, back = sum_back / c;
  boot->v_W = sum_v / c;
  boot->p_W = sum_p / c + boot->v_W * back;
  const double sv2 = u.velocity_std_m_s * u.velocity_std_m_s / c;
  boot->v_std_m_s = std::sqrt(sv2);
  boot->p_std_m = std::sqrt(u.position_std_m * u.position_std_m / c + u.bias_std_m * u.bias_std_m + back * back * sv2);
}

void SensorSuite::sample(const mjModel* m, const mjData* d, SensorState& s, control::EstimatorInput* in,
                         control::BootInput* boot, bool* booted) const {
  *booted = false;
  const UwbParams& u = config_.uwb;
  if (s.initialized == 0.0) {
    s = SensorState();
    rng_seed(s.rng, config_.seed);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) {
        s.imu[k].gyro_bias[i] = config_.imu[k].gyro_bias_turn_on * rng_normal(s.rng);
        s.imu[k].accel_bias[i] = config_.imu[k].accel_bias_turn_on * rng_normal(s.rng);
      }
    for (int i = 0; i < 3; ++i) s.uwb.bias[i] = u.bias_std_m * rng_normal(s.rng);
    s.initialized = 1.0;
    *booted = true;
  }
  const double t = step_time(d->time, m->opt.timestep);  // the schedule's time (loop_schedule.h)
  in->t_s = t;
  advance_rotor_phases(d, t, s);
  // A run starts in steady flight (or at rest on the ground): the parts have been sampling and
  // the estimator aligning before its first instant. align() replays that last stretch.
  if (*booted) align(m, d, t, s, boot);
  for (int k = 0; k < 3; ++k) {
    const bool cold = *booted && s.imu[k].warm == 0.0;  // no alignment window: the first sample itself
    sample_imu(m, d, k, s, &in->imu[k]);
    if (cold) boot->accel_m_s2[k] = in->imu[k].accel_m_s2;
  }
  // Before the alignment (issue 15) the boot took one UWB fix here, six draws of the run's stream.
  // They are still drawn, unused, so that a seed's noise from here on is the one it was: a
  // scenario's figures then move with the model, not with a re-rolled realisation.
  if (*booted)
    for (int i = 0; i < 6; ++i) (void)rng_normal(s.rng);

  // UWB: sample on schedule, queue, deliver after the latency.
  UwbState& us = s.uwb;
  const double n = tick_index(t, u.rate_hz);
  if (n > us.last_index) {
    const double dt = us.last_index < 0.0 ? 1.0 / u.rate_hz : (n - us.last_index) / u.rate_hz;
    us.last_index = n;
    for (int i = 0; i < 3; ++i) us.bias[i] = gauss_markov(us.bias[i], u.bias_std_m, u.bias_tau_s, dt, s.rng);
    const double t_n = n / u.rate_hz;
    if (!uwb_in_dropout(t_n)) {
      double p[3], v[3];
      uwb_truth(m, d, p, v);
      if (us.count >= kUwbQueue) {  // cannot happen with a validated configuration; drop the oldest
        for (int j = 1; j < kUwbQueue; ++j) us.queue[j - 1] = us.queue[j];
        us.count -= 1.0;
        us.dropped += 1.0;
      }
      UwbSample& q = us.queue[static_cast<int>(us.count)];
      q.t_s = t_n;
      for (int i = 0; i < 3; ++i) {
        q.p[i] = p[i] + us.bias[i] + u.position_std_m * rng_normal(s.rng);
        q.v[i] = v[i] + u.velocity_std_m_s * rng_normal(s.rng);
      }
      // A stuck tag reports its last fix again (with this fix's time stamp).
      if (us.have_last != 0.0 && stuck_at(StuckSensor::kUwb, t_n)) {
        for (int i = 0; i < 3; ++i) {
          q.p[i] = us.last_p[i];
          q.v[i] = us.last_v[i];
        }
      }
      for (int i = 0; i < 3; ++i) {
        us.last_p[i] = q.p[i];
        us.last_v[i] = q.v[i];
      }
      us.have_last = 1.0;
      us.count += 1.0;
    }
  }
  in->n_fixes = 0;
  while (us.count > 0.0 && us.queue[0].t_s + u.latency_s <= t + 1e-9 && in->n_fixes < control::kMaxFixesPerStep) {
    control::PositionFix& f = in->fixes[in->n_fixes++];
    f.t_s = us.queue[0].t_s;
    f.p_W = control::Vec3(us.queue[0].p[0], us.queue[0].p[1], us.queue[0].p[2]);
    f.v_W = control::Vec3(us.queue[0].v[0], us.queue[0].v[1], us.queue[0].v[2]);
    const int c = static_cast<int>(us.count);
    for (int j = 1; j < c; ++j) us.queue[j - 1] = us.queue[j];
    us.count -= 1.0;
    us.delivered += 1.0;
  }
}

}  // namespace dualhex::plugin
