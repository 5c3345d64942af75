#include "dualhex/plugin/vehicle_plugin.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <Eigen/Geometry>

#include "dualhex/controller/loop_schedule.h"
#include "dualhex/controller/settings_fields.h"
#include "dualhex/plugin/ideal_measurement.h"
#include "dualhex/plugin/sensor_fields.h"
#include "dualhex/plugin/engine_plugin.h"
#include "dualhex/plugin/instance_names.h"
#include "dualhex/plugin/mocap_pose.h"

namespace dualhex::plugin {
namespace {
using control::Vec3;

std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

template <class T>
T load(const mjtNum* src) {
  T out;
  std::memcpy(static_cast<void*>(&out), src, sizeof(T));  // T is trivially copyable
  return out;
}
template <class T>
void store(mjtNum* dst, const T& value) {
  std::memcpy(dst, &value, sizeof(T));
}
static_assert(sizeof(RotorRunState) % sizeof(double) == 0 && sizeof(ReferenceFeedforward) == 12 * sizeof(double));
static_assert(sizeof(HeldPose) == 5 * sizeof(double) && sizeof(PropulsionState) % sizeof(double) == 0 &&
              sizeof(AeroState) % sizeof(double) == 0);
}  // namespace

std::unique_ptr<VehiclePlugin> VehiclePlugin::create(const mjModel* m, mjData* scratch, int instance,
                                                     std::string* error) {
  std::unique_ptr<VehiclePlugin> p(new VehiclePlugin());
  p->instance_ = instance;
  ConfigReader config(m, instance, kVehiclePluginName);
  RotorConfig rotor_config = default_rotor_config();
  int mode = 0;
  config.choice("mode", {"internal", "external"}, &mode);
  read_rotor_config(config, &rotor_config);
  control::ControllerSettings settings;
  config.number("position_rate", 0.0, 1e4, "Hz", &settings.position_rate_hz, true);
  config.number("attitude_rate", 0.0, 1e4, "Hz", &settings.attitude_rate_hz, true);
  config.number("frame_rate", 0.0, 1e4, "Hz", &settings.frame_rate_hz, true);
  // Every controller gain by its name (controller/settings_fields.h), with its range.
  for (const control::GainField& g : control::gain_fields()) {
    double v = std::nan("");
    const bool ok = g.integer ? config.whole_number(g.name.c_str(), g.min, g.max, g.unit.c_str(), &v)
                              : config.number(g.name.c_str(), g.min, g.max, g.unit.c_str(), &v, g.min_exclusive);
    if (!ok) break;
    if (!std::isnan(v)) control::set_gain(settings, g.name, v);  // given in the MJCF
  }
  int sensing = 0;
  double seed = 1;
  config.choice("sensing", {"ideal", "datasheet"}, &sensing);
  config.whole_number("sensor_seed", 0.0, 9007199254740992.0, "", &seed);
  rotor_config.telemetry_seed = seed;  // the ESC telemetry's jitter: its own stream of that seed
  AeroConfig aero_config;
  read_aero_config(config, &aero_config);
  // The sensor models' parameters (sensor_fields.h), in the units the scenarios use.
  SensorConfig sensor_config;
  sensor_config.mode = SensingMode::kSensors;
  sensor_config.seed = static_cast<std::uint64_t>(seed);
  config.number("noise_bandwidth", 0.0, 0.5, "(fraction of each sensor's rate)", &sensor_config.noise_bandwidth_fraction,
                true);
  for (const SensorField& f : sensor_fields()) {
    const bool uwb = f.group == SensorField::Group::kUwb;
    for (int k = uwb ? -1 : 0; k < (uwb ? 0 : 3); ++k) {
      const std::string key = uwb ? std::string("uwb.") + f.name : std::string("imu.") + kImuNames[k] + "." + f.name;
      double v = std::nan("");
      const bool ok = f.integer ? config.whole_number(key.c_str(), f.lo, f.hi, f.unit, &v)
                                : config.number(key.c_str(), f.lo, f.hi, f.unit, &v, f.lo_open);
      if (ok && !std::isnan(v)) f.set(sensor_config, k, v * f.to_si);
    }
  }
  // A loop cannot run faster than the physics it is stepped by.
  const double physics_hz = 1.0 / m->opt.timestep;
  const std::pair<const char*, double> rates[3] = {{"position_rate", settings.position_rate_hz},
                                                   {"attitude_rate", settings.attitude_rate_hz},
                                                   {"frame_rate", settings.frame_rate_hz}};
  for (const auto& [key, hz] : rates)
    if (config.ok() && hz * m->opt.timestep > 1.0 + 1e-9)
      config.reject(key, "(0, " + format_number(physics_hz) + "] Hz (at most one tick per physics step: timestep " +
                             format_number(m->opt.timestep) + " s)");
  if (!config.ok()) {
    *error = config.error();
    return nullptr;
  }
  p->mode_ = mode == 0 ? ControlMode::kInternal : ControlMode::kExternal;
  std::string why;
  if (!p->rotors_.bind(m, instance, rotor_config, 6, &why) ||
      !read_vehicle_model(m, p->rotors_, &p->vehicle_, &why, instance)) {
    *error = config.where() + ": " + why;
    return nullptr;
  }
  // plugin_state was sized when MuJoCo compiled the model (nstate); the timestep flown now must
  // not need longer delay lines than that.
  const DelayLines rows = p->rotors_.delay_lines();
  if (PluginStateLayout::kDelayLines + rows.doubles() > m->plugin_statenum[instance]) {
    *error = config.where() + ": config keys 'command_latency', 'telemetry_latency' need " +
             std::to_string(rows.command_rows) + " + " + std::to_string(rows.telemetry_rows) +
             " delay-line rows at timestep " + std::to_string(m->opt.timestep) +
             " s, more than the model was compiled with (its timestep then was coarser): compile it with the "
             "timestep it flies at (MJCF <option timestep>, or MjSpec option.timestep before compile)";
    return nullptr;
  }
  p->aero_.configure(m, p->vehicle_, aero_config);
  if (!p->bind_plugin_sensors(m, &why)) {
    *error = config.where() + ": " + why;
    return nullptr;
  }
  const control::VehicleParams nominal = controller_params_from_model(m, scratch, p->vehicle_);
  if (p->mode_ == ControlMode::kInternal)
    p->controller_ = std::make_shared<control::Controller>(nominal, settings);
  if (sensing == 1) {
    control::EstimatorSettings es = estimator_settings_for(sensor_config, control::EstimatorSettings{});
    es.gravity_m_s2 = nominal.gravity_m_s2;
    why = validate_sensor_config(sensor_config, es, m->opt.timestep);
    if (!why.empty() || !p->set_sensors(m, sensor_config, es, &why)) {
      *error = config.where() + ": sensing=\"datasheet\": " + why;
      return nullptr;
    }
  }
  return p;
}

VehiclePlugin* VehiclePlugin::of(const mjModel* m, mjData* d) { return plugin_object<VehiclePlugin>(m, d, kVehiclePluginName); }

const VehiclePlugin* VehiclePlugin::of(const mjModel* m, const mjData* d) { return of(m, const_cast<mjData*>(d)); }

VehiclePlugin* VehiclePlugin::of(const mjModel* m, mjData* d, int instance) {
  return plugin_object<VehiclePlugin>(m, d, kVehiclePluginName, instance);
}

const VehiclePlugin* VehiclePlugin::of(const mjModel* m, const mjData* d, int instance) {
  return of(m, const_cast<mjData*>(d), instance);
}

VehiclePlugin* VehiclePlugin::of(const mjModel* m, mjData* d, const std::string& instance_name) {
  return of(m, d, find_plugin_instance(m, kVehiclePluginName, instance_name.c_str()));
}

const VehiclePlugin* VehiclePlugin::of(const mjModel* m, const mjData* d, const std::string& instance_name) {
  return of(m, const_cast<mjData*>(d), instance_name);
}

namespace {
// A plugin sensor by its name without the instance's attach prefix ("a/uwb_position" of
// instance "a/dualhex" is uwb_position), or null.
const PluginSensorInfo* plugin_sensor_of_instance(const mjModel* m, int instance, const char* name) {
  if (!name) return nullptr;
  const std::string prefix = instance_prefix(m, instance);
  if (std::strncmp(name, prefix.c_str(), prefix.size()) != 0) return nullptr;
  return plugin_sensor_by_name(name + prefix.size());
}
}  // namespace

int VehiclePlugin::sensor_size(const mjModel* m, int instance, int sensor_id) {
  // Called by the compiler before init; an unknown name is reported by init (bind_plugin_sensors).
  const PluginSensorInfo* info = plugin_sensor_of_instance(m, instance, mj_id2name(m, mjOBJ_SENSOR, sensor_id));
  return info ? info->dim : 1;
}

bool VehiclePlugin::bind_plugin_sensors(const mjModel* m, std::string* error) {
  for (int k = 0; k < 3; ++k) imu_site_[k] = find_in_instance(m, instance_, mjOBJ_SITE, kImuSiteNames[k]);
  needs_estimate_ = false;
  n_plugin_sensors_ = 0;
  for (int i = 0; i < m->nsensor; ++i) {
    if (m->sensor_plugin[i] != instance_) continue;
    const char* name = mj_id2name(m, mjOBJ_SENSOR, i);
    const PluginSensorInfo* info = plugin_sensor_of_instance(m, instance_, name);
    if (!info) {
      const std::string pre = instance_prefix(m, instance_);
      std::string allowed;
      for (const PluginSensorInfo& s : kPluginSensors) allowed += (allowed.empty() ? "" : ", ") + pre + s.name;
      *error = "sensor '" + std::string(name ? name : "(unnamed)") + "': unknown plugin sensor; allowed names: " + allowed;
      return false;
    }
    for (int j = 0; j < n_plugin_sensors_; ++j)
      if (plugin_sensors_[j].kind == info->kind) {
        *error = "sensor '" + std::string(name) + "' is declared twice";
        return false;
      }
    const bool imu = info->kind <= PluginSensorKind::kBottomAccel, uwb = info->kind <= PluginSensorKind::kUwbVelocity;
    const int site = imu ? imu_site_[static_cast<int>(info->kind) / 2] : imu_site_[0];
    if ((imu || uwb) && site < 0) {
      const std::string pre = instance_prefix(m, instance_);
      *error = "sensor '" + std::string(name) + "' needs its site (" + pre + "imu_fuselage, " + pre + "imu_top, " + pre +
               "imu_bottom)";
      return false;
    }
    plugin_sensors_[n_plugin_sensors_++] = BoundPluginSensor{info->kind, m->sensor_adr[i]};
    needs_estimate_ |= info->kind >= PluginSensorKind::kEstimatePosition && info->kind <= PluginSensorKind::kEstimateTilts;
  }
  return true;
}

void VehiclePlugin::compute_sensors(const mjModel* m, mjData* d) const {
  // The IMU models' specific force: MuJoCo's accelerometer of each IMU site, kept (with the
  // tick, committed by advance) for the next step's samples (SensorSuite::capture_accel).
  ensure_tick(m, d);
  if (sensors_enabled_) sensors_.capture_accel(m, d, tick_.sensor);
  if (n_plugin_sensors_ == 0) return;
  const SensorState& ss = tick_.sensor;
  // The estimate only when an estimate sensor asks for it: it is a pass over every body.
  const control::Measurement est = needs_estimate_ ? estimate(m, d) : control::Measurement{};
  for (int j = 0; j < n_plugin_sensors_; ++j) {
    const BoundPluginSensor& s = plugin_sensors_[j];
    mjtNum* out = d->sensordata + s.adr;
    const int k = static_cast<int>(s.kind) / 2;  // IMU 0..2
    switch (s.kind) {
      case PluginSensorKind::kFuselageGyro:
      case PluginSensorKind::kTopGyro:
      case PluginSensorKind::kBottomGyro:
        if (sensors_enabled_) {
          for (int i = 0; i < 3; ++i) out[i] = ss.imu[k].gyro[i];
        } else {
          mjtNum v[6];
          mj_objectVelocity(m, d, mjOBJ_SITE, imu_site_[k], v, 1);
          for (int i = 0; i < 3; ++i) out[i] = v[i];
        }
        break;
      case PluginSensorKind::kFuselageAccel:
      case PluginSensorKind::kTopAccel:
      case PluginSensorKind::kBottomAccel:
        if (sensors_enabled_) {
          for (int i = 0; i < 3; ++i) out[i] = ss.imu[k].accel[i];
        } else {
          // Specific force in the site's axes, as MuJoCo's accelerometer (cacc includes -g).
          if (!d->flg_rnepost) mj_rnePostConstraint(m, d);
          mjtNum a[6];
          mj_objectAcceleration(m, d, mjOBJ_SITE, imu_site_[k], a, 1);
          for (int i = 0; i < 3; ++i) out[i] = a[3 + i];
        }
        break;
      case PluginSensorKind::kUwbPosition:
        for (int i = 0; i < 3; ++i) out[i] = sensors_enabled_ ? ss.uwb.last_p[i] : d->site_xpos[3 * imu_site_[0] + i];
        break;
      case PluginSensorKind::kUwbVelocity:
        if (sensors_enabled_) {
          for (int i = 0; i < 3; ++i) out[i] = ss.uwb.last_v[i];
        } else {
          mjtNum v[6];
          mj_objectVelocity(m, d, mjOBJ_SITE, imu_site_[0], v, 0);
          for (int i = 0; i < 3; ++i) out[i] = v[3 + i];
        }
        break;
      case PluginSensorKind::kEstimatePosition:
        for (int i = 0; i < 3; ++i) out[i] = est.p_W[i];
        break;
      case PluginSensorKind::kEstimateVelocity:
        for (int i = 0; i < 3; ++i) out[i] = est.v_W[i];
        break;
      case PluginSensorKind::kEstimateAttitude: {
        const Eigen::Quaterniond q(est.R_WB);
        out[0] = q.w(), out[1] = q.x(), out[2] = q.y(), out[3] = q.z();
        break;
      }
      case PluginSensorKind::kControllerStatus:
        controller_status(m, d, out);
        break;
      case PluginSensorKind::kEstimateTilts: {
        const control::EstimatorState es = estimator_state(m, d);
        if (sensors_enabled_ && es.initialized != 0.0) {
          estimator_.tilts(es, out);
        } else {
          const FrameIds* f[2] = {&vehicle_.top, &vehicle_.bottom};
          for (int i = 0; i < 2; ++i) {
            out[2 * i] = d->qpos[f[i]->roll_qpos];
            out[2 * i + 1] = d->qpos[f[i]->pitch_qpos];
          }
        }
        break;
      }
    }
  }
}

void VehiclePlugin::controller_status(const mjModel* m, const mjData* d, double out[kControllerStatusDim]) const {
  const control::ControllerState c = controller_state(m, d);
  out[0] = c.mixer_saturated;
  out[1] = c.attitude_ref_clamped;
  out[2] = c.lateral_scale;
  out[3] = c.torque_scale;
  const control::Measurement truth = vehicle_truth(m, d, vehicle_);
  const control::ReferenceSample ref = reference_sample(m, d);
  const control::Mat3 R_ref = control::rotation_from_euler_zyx(ref.euler_rad.x(), ref.euler_rad.y(), ref.euler_rad.z());
  const bool lost = (truth.p_W - ref.p_W).norm() > kLostControlPosition_m ||
                    control::attitude_error_B(truth.R_WB, R_ref).norm() > kLostControlAttitude_rad;
  out[4] = lost ? 1.0 : 0.0;
}

void VehiclePlugin::set_controller(std::shared_ptr<const control::Controller> controller) {
  controller_ = std::move(controller);
  mode_ = controller_ ? ControlMode::kInternal : ControlMode::kExternal;
}

bool VehiclePlugin::set_sensors(const mjModel* m, const SensorConfig& config,
                                const control::EstimatorSettings& estimator, std::string* error) {
  sensors_enabled_ = false;
  if (config.mode == SensingMode::kIdeal) return true;
  if (!sensors_.bind(m, config, error, instance_)) return false;
  estimator_ = control::Estimator(estimator);
  sensors_enabled_ = true;
  return true;
}

void VehiclePlugin::reset_state(mjtNum* s) const {
  store(s + PluginStateLayout::kRotorRun, rotors_.config().run);
  store(s + PluginStateLayout::kFeedforward, ReferenceFeedforward{});
  store(s + PluginStateLayout::kHeldPose, HeldPose{});
  PropulsionState ps;
  rotors_.reset(&ps);
  store_propulsion(ps, rotors_.delay_lines(), s + PluginStateLayout::kPropulsion, s + PluginStateLayout::kDelayLines);
  AeroState as;
  aero_.reset(&as);
  store(s + PluginStateLayout::kAero, as);
  store(s + PluginStateLayout::kController, control::ControllerState{});
  store(s + PluginStateLayout::kSensor, SensorState{});
  store(s + PluginStateLayout::kEstimator, control::EstimatorState{});
  // A reset mjData has evaluated nothing yet.
  tick_ = Tick{};
  clock_ = StepClock{};
}

RotorRunState VehiclePlugin::rotor_run(const mjModel* m, const mjData* d) const {
  return load<RotorRunState>(state(m, d) + PluginStateLayout::kRotorRun);
}
void VehiclePlugin::set_rotor_run(const mjModel* m, mjData* d, const RotorRunState& run) const {
  store(state(m, d) + PluginStateLayout::kRotorRun, run);
}
ReferenceFeedforward VehiclePlugin::feedforward(const mjModel* m, const mjData* d) const {
  return load<ReferenceFeedforward>(state(m, d) + PluginStateLayout::kFeedforward);
}
void VehiclePlugin::set_feedforward(const mjModel* m, mjData* d, const ReferenceFeedforward& ff) const {
  store(state(m, d) + PluginStateLayout::kFeedforward, ff);
}
PropulsionState VehiclePlugin::propulsion_state(const mjModel* m, const mjData* d) const {
  const mjtNum* s = state(m, d);
  return load_propulsion(s + PluginStateLayout::kPropulsion, s + PluginStateLayout::kDelayLines, rotors_.delay_lines());
}
void VehiclePlugin::set_propulsion_state(const mjModel* m, mjData* d, const PropulsionState& ps) const {
  mjtNum* s = state(m, d);
  store_propulsion(ps, rotors_.delay_lines(), s + PluginStateLayout::kPropulsion, s + PluginStateLayout::kDelayLines);
}
void VehiclePlugin::restart_wind(const mjModel* m, mjData* d) const {
  AeroState as;
  aero_.reset(&as);
  store(state(m, d) + PluginStateLayout::kAero, as);
}

control::ControllerState VehiclePlugin::committed_controller_state(const mjModel* m, const mjData* d) const {
  return load<control::ControllerState>(state(m, d) + PluginStateLayout::kController);
}
control::ControllerState VehiclePlugin::controller_state(const mjModel* m, const mjData* d) const {
  return tick_.valid ? tick_.controller : committed_controller_state(m, d);
}
SensorState VehiclePlugin::sensor_state(const mjModel* m, const mjData* d) const {
  return tick_.valid ? tick_.sensor : load<SensorState>(state(m, d) + PluginStateLayout::kSensor);
}
control::EstimatorState VehiclePlugin::estimator_state(const mjModel* m, const mjData* d) const {
  return tick_.valid ? tick_.estimator : load<control::EstimatorState>(state(m, d) + PluginStateLayout::kEstimator);
}

void VehiclePlugin::commands(const mjModel* m, const mjData* d, double u[6]) const {
  if (mode_ == ControlMode::kExternal || !controller_) {
    rotors_.commands_from_ctrl(m, d, u);
    return;
  }
  const control::ControllerState s = controller_state(m, d);
  for (int i = 0; i < 6; ++i) u[i] = s.u[i];
}

void VehiclePlugin::commands_before_actuation(const mjModel* m, const mjData* d, double u[6]) const {
  commands(m, d, u);
  rotors_.commands_before_actuation(ps_, mode_ == ControlMode::kExternal || !controller_, u);
}

control::ReferenceSample VehiclePlugin::reference_sample(const mjModel* m, const mjData* d) const {
  control::ReferenceSample ref;
  const auto ff = load<ReferenceFeedforward>(state(m, d) + PluginStateLayout::kFeedforward);
  if (vehicle_.mocap_reference < 0) {
    // No reference body: hold the pose of the first step after the reset.
    const HeldPose held = tick_.valid ? tick_.held : held_pose(m, d);
    ref.p_W = Vec3(held.p_W[0], held.p_W[1], held.p_W[2]);
    ref.euler_rad = Vec3(0.0, 0.0, held.yaw_rad);
  } else {
    const int k = vehicle_.mocap_reference;
    ref.p_W = Vec3(d->mocap_pos[3 * k], d->mocap_pos[3 * k + 1], d->mocap_pos[3 * k + 2]);
    const mjtNum* q = d->mocap_quat + 4 * k;
    const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    ref.euler_rad = control::euler_zyx_from_rotation(quat.normalized().toRotationMatrix());
  }
  ref.v_W = Vec3(ff.v_W[0], ff.v_W[1], ff.v_W[2]);
  ref.a_W = Vec3(ff.a_W[0], ff.a_W[1], ff.a_W[2]);
  // The controller takes the attitude's derivatives as Euler rates and maps them back with the
  // same matrix (body_controller.h), so the body rate and angular acceleration given here are
  // exactly the ones it feeds forward.
  ref.euler_rate_rad_s = control::euler_rates_from_body_rate(ref.euler_rad, Vec3(ff.w_B[0], ff.w_B[1], ff.w_B[2]));
  ref.euler_acc_rad_s2 =
      control::euler_rates_from_body_rate(ref.euler_rad, Vec3(ff.dw_B_rad_s2[0], ff.dw_B_rad_s2[1], ff.dw_B_rad_s2[2]));
  return ref;
}

HeldPose VehiclePlugin::held_pose(const mjModel* m, const mjData* d) const {
  HeldPose held = load<HeldPose>(state(m, d) + PluginStateLayout::kHeldPose);
  if (held.taken == 0.0) {
    const control::Measurement truth = vehicle_truth(m, d, vehicle_);
    held.taken = 1.0;
    for (int k = 0; k < 3; ++k) held.p_W[k] = truth.p_W[k];
    held.yaw_rad = control::euler_zyx_from_rotation(truth.R_WB).z();
  }
  return held;
}

void VehiclePlugin::write_reference(const mjModel* m, mjData* d, const control::ReferenceSample& ref) const {
  if (vehicle_.mocap_reference >= 0) {
    const double e[3] = {ref.euler_rad.x(), ref.euler_rad.y(), ref.euler_rad.z()};
    set_mocap_pose(d, vehicle_.mocap_reference, ref.p_W, e);
  }
  ReferenceFeedforward ff{};
  const Vec3 w_B = control::body_rate_from_euler_rates(ref.euler_rad, ref.euler_rate_rad_s);
  const Vec3 dw_B = control::body_rate_from_euler_rates(ref.euler_rad, ref.euler_acc_rad_s2);
  for (int k = 0; k < 3; ++k) {
    ff.v_W[k] = ref.v_W[k];
    ff.a_W[k] = ref.a_W[k];
    ff.w_B[k] = w_B[k];
    ff.dw_B_rad_s2[k] = dw_B[k];
  }
  set_feedforward(m, d, ff);
}

control::Measurement VehiclePlugin::estimate(const mjModel* m, const mjData* d) const {
  const control::Measurement ideal = ideal_measurement(m, d, vehicle_);
  if (!sensors_enabled_) return ideal;
  const control::EstimatorState es = estimator_state(m, d);
  if (es.initialized == 0.0) return ideal;
  control::Measurement out = estimator_.output(es);
  add_telemetry(m, d, &out);
  return out;
}

control::Measurement VehiclePlugin::sense(const mjModel* m, const mjData* d) const {
  control::EstimatorInput in;
  control::BootInput boot;
  bool booted = false;
  sensors_.sample(m, d, tick_.sensor, &in, &boot, &booted);
  if (booted) estimator_.initialize(boot, tick_.estimator);
  estimator_.step(in, tick_.estimator);
  control::Measurement out = estimator_.output(tick_.estimator);
  add_telemetry(m, d, &out);
  return out;
}

void VehiclePlugin::add_telemetry(const mjModel*, const mjData*, control::Measurement* out) const {
  for (int f = 0; f < 2; ++f) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += rotors_.telemetry_rad_s(ps_, 3 * f + k);
    (f == 0 ? out->top : out->bottom).rotor_speed_sum_rad_s = sum;  // the ESCs' eRPM telemetry
  }
}

void VehiclePlugin::tick(const mjModel* m, const mjData* d) const {
  tick_.controller = committed_controller_state(m, d);
  tick_.sensor = load<SensorState>(state(m, d) + PluginStateLayout::kSensor);
  tick_.estimator = load<control::EstimatorState>(state(m, d) + PluginStateLayout::kEstimator);
  if (vehicle_.mocap_reference < 0) tick_.held = held_pose(m, d);
  tick_.valid = true;
  if (mode_ == ControlMode::kExternal || !controller_) {
    if (sensors_enabled_) sense(m, d);  // the estimate is still made and readable
    return;
  }
  // The loops are scheduled on the step's time k dt (loop_schedule.h), free of d->time's
  // accumulated rounding.
  const double t = control::step_time(d->time, m->opt.timestep);
  if (!sensors_enabled_ && !controller_->due(t, tick_.controller)) return;
  const control::Measurement meas = sensors_enabled_ ? sense(m, d) : ideal_measurement(m, d, vehicle_);
  controller_->step(t, meas, reference_sample(m, d), tick_.controller);
}

void VehiclePlugin::ensure_tick(const mjModel* m, const mjData* d) const {
  if (!tick_.valid) {
    ps_ = rotors_.primed(d, rotor_run(m, d), propulsion_state(m, d));
    tick(m, d);
  }
}

void VehiclePlugin::compute_passive(const mjModel* m, mjData* d) const {
  const bool first = clock_.begin(m, d);
  const RotorRunState run = rotor_run(m, d);
  ps_ = rotors_.primed(d, run, propulsion_state(m, d));
  if (first) tick(m, d);
  BodyWrenches wrenches;  // summed per body, one mj_applyFT each (body_wrenches.h)
  // The air's factors on the thrusts, before they are solved.
  aero_.apply(m, d, rotors_, run, load<AeroState>(state(m, d) + PluginStateLayout::kAero), &air_, &now_, &wrenches);
  if (first) start_air_ = air_;
  // The spin-up reaction needs dw/dt: the same solve as the actuator stage's whenever the
  // command comes from the state (internal mode, or a latency of a step or more).
  double u[kMaxRotors];
  commands_before_actuation(m, d, u);
  rotors_.solve(d, u, run, ps_, &now_);
  rotors_.apply_reactions(m, d, run, now_, &wrenches);
  wrenches.apply(m, d);
}

void VehiclePlugin::compute_act_dot(const mjModel* m, mjData* d) const {
  const bool first = clock_.begin(m, d);
  const RotorRunState run = rotor_run(m, d);
  ps_ = rotors_.primed(d, run, propulsion_state(m, d));  // also after mj_forwardSkip past the passive stage
  ensure_tick(m, d);
  double u[kMaxRotors];
  commands(m, d, u);  // ctrl as MuJoCo has just checked it
  rotors_.solve(d, u, run, ps_, &now_);
  rotors_.act_dot(d, now_);
  if (first) start_now_ = now_;
}

void VehiclePlugin::compute_actuator(const mjModel* m, mjData* d) const { rotors_.thrust(d, rotor_run(m, d), now_); }

void VehiclePlugin::advance(const mjModel* m, mjData* d) const {
  mjtNum* s = state(m, d);
  if (tick_.valid) {
    store(s + PluginStateLayout::kController, tick_.controller);
    store(s + PluginStateLayout::kSensor, tick_.sensor);
    store(s + PluginStateLayout::kEstimator, tick_.estimator);
    if (vehicle_.mocap_reference < 0) store(s + PluginStateLayout::kHeldPose, tick_.held);
  }
  const RotorRunState run = rotor_run(m, d);
  PropulsionState ps = ps_;
  rotors_.advance(m, d, run, start_now_, &ps);
  set_propulsion_state(m, d, ps);
  AeroState as = load<AeroState>(s + PluginStateLayout::kAero);
  aero_.advance(m, start_air_, &as);
  store(s + PluginStateLayout::kAero, as);
  tick_.valid = false;
  clock_.end_step();
}

}  // namespace dualhex::plugin
