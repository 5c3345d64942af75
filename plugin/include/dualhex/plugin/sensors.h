// Sensor models of the paper's vehicle (issue 5): UWB position/velocity, a BMI088 IMU on the
// fuselage and an MPU6050 on each frame. Readings come from MuJoCo's own quantities (the IMU
// site's angular velocity, MuJoCo's accelerometer of the site, framepos of the UWB tag site) plus,
// for an IMU, the rotor vibration (imu_vibration.h), bias, noise, the part's digital low-pass
// filter (digital_filter.h), saturation and quantisation; figures and their sources in
// plugin/README.md ("The sensor models").
//
// Every evolving quantity (biases, filter states, rotor angles, last sample indices, the UWB
// latency queue, the RNG) is in SensorState, plain doubles in mjData::plugin_state. Sampling is
// scheduled by the step time: sensor k samples when t passes k / rate, so repeated mj_forward at
// one time samples nothing new.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <mujoco/mujoco.h>

#include "dualhex/controller/digital_filter.h"
#include "dualhex/controller/estimator.h"
#include "dualhex/physics/random.h"
#include "dualhex/plugin/imu_vibration.h"

namespace dualhex::plugin {

// ---------------------------------------------------------------------------------------
// Random numbers: physics/random.h (one implementation for sensors, telemetry and wind).
using physics::RngState;
using physics::rng_next;
using physics::rng_normal;
using physics::rng_seed;
using physics::rng_uniform;

// ---------------------------------------------------------------------------------------
// Parameters (immutable, from the scenario).

struct ImuParams {
  std::string part;                     // for documentation: "BMI088", "MPU6050"
  double rate_hz = 1000.0;              // output data rate
  double gyro_noise_density = 0.0;      // rad/s/sqrt(Hz)
  double gyro_bias_turn_on = 0.0;       // rad/s, std of the constant offset left after the boot calibration
  double gyro_bias_instability = 0.0;   // rad/s, stationary std of the Gauss-Markov drift
  double gyro_bias_tau_s = 100.0;       // s, its correlation time
  double gyro_range = 0.0;              // rad/s, saturation
  double accel_noise_density = 0.0;     // m/s^2/sqrt(Hz)
  double accel_bias_turn_on = 0.0;      // m/s^2
  double accel_bias_instability = 0.0;  // m/s^2
  double accel_bias_tau_s = 100.0;      // s
  double accel_range = 0.0;             // m/s^2
  int bits = 16;                        // ADC resolution (both): LSB = 2 range / 2^bits
  // The part's digital low-pass filter: a Butterworth of dlpf_order at rate_hz, -3 dB at these
  // cutoffs (0: no filter). Noise, bias and vibration go in before it; saturation and the LSB after.
  int dlpf_order = 4;
  double dlpf_gyro_hz = 0.0;
  double dlpf_accel_hz = 0.0;
  // Rotor vibration at this IMU: the frames' from their own three rotors, the fuselage's from all
  // six (off by default: it sits on the fuselage, away from the motors).
  VibrationParams vibration;
};
ImuParams bmi088_defaults();
ImuParams mpu6050_defaults();

struct UwbParams {
  double rate_hz = 50.0;
  double position_std_m = 0.03;    // white noise per fix, each axis
  double velocity_std_m_s = 0.05;  // of the velocity the tag reports
  double latency_s = 0.02;         // fix delivered this long after its measurement time
  double bias_std_m = 0.01;        // stationary std of the slowly varying (Gauss-Markov) bias, each axis
  double bias_tau_s = 20.0;        // its correlation time
};

struct Dropout {
  double start_s = 0.0;
  double duration_s = 0.0;
};

// A stuck sensor: from start_s on, every sample the sensor takes repeats its last reading before
// start_s (a frozen output: the part keeps answering on schedule, with the old value). If it has
// not sampled yet at start_s, its first reading is the one repeated. The white-noise and drift
// draws are still made, so the other sensors' random streams do not change.
enum class StuckSensor { kFuselageGyro, kTopGyro, kBottomGyro, kFuselageAccel, kTopAccel, kBottomAccel, kUwb };
constexpr const char* kStuckSensorNames[7] = {"fuselage_gyro",  "top_gyro",     "bottom_gyro", "fuselage_accel",
                                              "top_accel",      "bottom_accel", "uwb"};
struct Stuck {
  StuckSensor sensor = StuckSensor::kUwb;
  double start_s = 0.0;
};

enum class SensingMode { kIdeal, kSensors };

// The three IMUs by index: their names in config keys, scenario files and messages, and the
// MJCF sites they sit on.
inline constexpr const char* kImuNames[3] = {"fuselage", "top", "bottom"};
inline constexpr const char* kImuSiteNames[3] = {"imu_fuselage", "imu_top", "imu_bottom"};

struct SensorConfig {
  SensingMode mode = SensingMode::kIdeal;
  std::uint64_t seed = 1;
  ImuParams imu[3] = {bmi088_defaults(), mpu6050_defaults(), mpu6050_defaults()};  // fuselage, top, bottom
  UwbParams uwb;
  std::vector<Dropout> uwb_dropouts;
  std::vector<Stuck> stuck;               // at most one per sensor (the parser checks)
  double noise_bandwidth_fraction = 0.5;  // white-noise bandwidth as a fraction of the rate (0.5: Nyquist)
  // A run starts in steady flight or at rest: at boot the models replay the last alignment_s of
  // that state (the IMUs at their rates through their filters, the UWB's delivered fixes) and the
  // estimator starts from the means (SensorSuite::sample). 0: from the first samples alone.
  double alignment_s = 0.5;
};

// Checks ranges that depend on the configuration as a whole (latency vs the estimator's history,
// rates vs the physics). Empty string when fine.
std::string validate_sensor_config(const SensorConfig& c, const control::EstimatorSettings& e, double timestep_s);

// The estimator's settings matched to the sensors (measurement noise of the UWB).
control::EstimatorSettings estimator_settings_for(const SensorConfig& c, control::EstimatorSettings base);

// ---------------------------------------------------------------------------------------
// State.

constexpr int kUwbQueue = 6;

struct ImuState {
  double last_index = -1.0;     // last sample index (t = index / rate)
  double gyro_bias[3] = {0, 0, 0};   // turn-on offset, rad/s
  double accel_bias[3] = {0, 0, 0};  // m/s^2
  double gyro_drift[3] = {0, 0, 0};  // Gauss-Markov drift, rad/s
  double accel_drift[3] = {0, 0, 0};
  double v_prev_W[3] = {0, 0, 0};    // site velocity at the last sample (the specific force's fallback)
  double gyro[3] = {0, 0, 0};        // last reading
  double accel[3] = {0, 0, 0};
  // MuJoCo's accelerometer of the site (site axes) at the acceleration stage of the physics steps
  // f_step[j] (slot j = step % 2), written by capture_accel(); -1: none.
  double f[2][3] = {{0, 0, 0}, {0, 0, 0}};
  double f_step[2] = {-1.0, -1.0};
  control::FilterState gyro_lpf[3];  // the DLPF, per axis
  control::FilterState accel_lpf[3];
  double warm = 0.0;                 // 1 once the alignment has run the filters (no settling at the first sample)
};

struct UwbSample {
  double t_s = 0.0;
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
};

struct UwbState {
  double last_index = -1.0;
  double bias[3] = {0, 0, 0};
  double count = 0.0;            // samples waiting in the queue
  UwbSample queue[kUwbQueue];    // oldest first
  double delivered = 0.0, dropped = 0.0;
  double have_last = 0.0;        // 1 once a fix has been measured (for a stuck UWB)
  double last_p[3] = {0, 0, 0};  // the last fix measured: what a stuck UWB repeats
  double last_v[3] = {0, 0, 0};
};

constexpr int kSensorRotors = 6;

struct SensorState {
  double initialized = 0.0;
  RngState rng;
  ImuState imu[3];
  UwbState uwb;
  double rotor_phase[kSensorRotors] = {0, 0, 0, 0, 0, 0};  // rotor angles (rad) for the vibration
  double phase_time = -1.0;                                // when they were last advanced
};
static_assert(std::is_trivially_copyable_v<SensorState>, "SensorState must be memcpy-able");
static_assert(sizeof(SensorState) % sizeof(double) == 0, "SensorState must be whole doubles");
constexpr int kSensorStateDoubles = sizeof(SensorState) / sizeof(double);

// ---------------------------------------------------------------------------------------
// The sensor suite bound to one model.

class SensorSuite {
 public:
  // Resolves the MJCF sensors and sites: gyros fuselage_gyro / top_gyro / bottom_gyro on sites
  // imu_fuselage / imu_top / imu_bottom, the UWB tag at site imu_fuselage (framepos fuselage_pos
  // if present), each under the attach prefix of plugin instance `instance` (instance_names.h;
  // -1: unprefixed names). False and *error if missing.
  bool bind(const mjModel* m, const SensorConfig& config, std::string* error, int instance = -1);
  const SensorConfig& config() const { return config_; }

  // Samples whatever is due at d->time into in (fresh flags, delivered fixes). On the first
  // call (state not initialised) it seeds the RNG, draws the turn-on biases and fills *boot.
  void sample(const mjModel* m, const mjData* d, SensorState& s, control::EstimatorInput* in,
              control::BootInput* boot, bool* booted) const;

  // Keeps MuJoCo's accelerometer value of each IMU site at this instant (call it at the
  // acceleration stage: the plugin's SENSOR compute, where cacc is current). The IMU sample of
  // the next physics step reads it: the sensor models run in the PASSIVE compute, before this
  // step's accelerations exist, so the specific force is one step late (1 ms) but exactly
  // MuJoCo's. Idempotent at one instant; slots keyed by the step index, so an extra mj_forward
  // never changes what a sample reads.
  void capture_accel(const mjModel* m, const mjData* d, SensorState& s) const;

  // The DLPF of IMU k (0 fuselage, 1 top, 2 bottom): gyro and accelerometer.
  const control::LowPassDesign& gyro_filter(int k) const { return gyro_lpf_[k]; }
  const control::LowPassDesign& accel_filter(int k) const { return accel_lpf_[k]; }

  bool uwb_in_dropout(double t_s) const;
  // When the sensor is stuck from (the earliest start given), or +inf if never.
  double stuck_start(StuckSensor which) const;
  bool stuck_at(StuckSensor which, double t_s) const { return t_s + 1e-9 >= stuck_start(which); }

 private:
  void sample_imu(const mjModel* m, const mjData* d, int k, SensorState& s, control::ImuSample* out) const;
  void true_specific_force(const mjModel* m, const mjData* d, int k, ImuState& st, double dt, bool first,
                           double f_local[3]) const;
  // Adds IMU k's rotor vibration, with each rotor's angle phase[i] carried dt_s on at its speed now.
  void add_vibration(const mjData* d, int k, const double phase[], double dt_s, double accel[3],
                     double gyro[3]) const;
  // The sensing chain of one IMU sample from the true rate and specific force (site axes).
  void read_imu(int k, ImuState& st, RngState& rng, const double rate[3], const double force[3], double dt,
                bool settle, bool gyro_stuck, bool accel_stuck) const;
  void align(const mjModel* m, const mjData* d, double t_s, SensorState& s, control::BootInput* boot) const;
  void advance_rotor_phases(const mjData* d, double t_s, SensorState& s) const;
  void uwb_truth(const mjModel* m, const mjData* d, double p[3], double v[3]) const;
  double noise_std(double density, double rate_hz) const;

  SensorConfig config_;
  int gyro_adr_[3] = {-1, -1, -1};
  int site_[3] = {-1, -1, -1};
  int uwb_site_ = -1;
  int uwb_pos_adr_ = -1;
  control::LowPassDesign gyro_lpf_[3], accel_lpf_[3];
  bool vibration_on_ = false;
  int rotor_act_[kSensorRotors] = {-1, -1, -1, -1, -1, -1};   // d->act index of each rotor's speed
  int rotor_site_[kSensorRotors] = {-1, -1, -1, -1, -1, -1};  // its site (z = spin axis)
  double rotor_spin_[kSensorRotors] = {1, 1, 1, -1, -1, -1};   // +1 counter-clockwise about the site's z
};

}  // namespace dualhex::plugin
