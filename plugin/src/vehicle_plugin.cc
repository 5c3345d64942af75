#include "dualhex/plugin/mocap_pose.h"
#include "dualhex/plugin/vehicle_plugin.h"

#include <cstring>

#include <Eigen/Geometry>

#include "dualhex/plugin/ideal_measurement.h"
#include "dualhex/plugin/rotor_model.h"

namespace dualhex::plugin {
namespace {
using control::Vec3;
}

std::unique_ptr<VehiclePlugin> VehiclePlugin::create(const mjModel* m, std::string* error) {
  std::unique_ptr<VehiclePlugin> p(new VehiclePlugin());
  p->model_for_sensors_ = m;
  if (!read_vehicle_model(m, UserdataLayout::kTotal, &p->vehicle_, error)) return nullptr;
  if (m->nu > kMaxActuators) {
    *error = "model has " + std::to_string(m->nu) + " actuators; allowed: <= " + std::to_string(kMaxActuators);
    return nullptr;
  }
  for (int a = 0; a < kMaxActuators; ++a) p->rotor_of_actuator_[a] = -1;
  for (int i = 0; i < 6; ++i) p->rotor_of_actuator_[p->vehicle_.rotor_ids[i].actuator] = i;
  return p;
}

void VehiclePlugin::set_controller(std::shared_ptr<const control::Controller> controller,
                                   control::ReferenceSpec reference, MeasurementFn measurement) {
  controller_ = std::move(controller);
  reference_ = std::move(reference);
  measurement_ = std::move(measurement);
}

void VehiclePlugin::init_data(mjData* d) const {
  const control::ControllerState s;
  std::memcpy(d->userdata + UserdataLayout::kControllerOffset, &s, sizeof(s));
  const SensorState ss;
  std::memcpy(d->userdata + UserdataLayout::kSensorOffset, &ss, sizeof(ss));
  const control::EstimatorState es;
  std::memcpy(d->userdata + UserdataLayout::kEstimatorOffset, &es, sizeof(es));
}

bool VehiclePlugin::set_sensors(const SensorConfig& config, const control::EstimatorSettings& estimator,
                                std::string* error) {
  sensors_enabled_ = false;
  if (config.mode == SensingMode::kIdeal) return true;
  if (!sensors_.bind(model_for_sensors_, config, error)) return false;
  estimator_ = control::Estimator(estimator);
  sensors_enabled_ = true;
  return true;
}

SensorState VehiclePlugin::sensor_state(const mjData* d) const {
  SensorState s;
  std::memcpy(&s, d->userdata + UserdataLayout::kSensorOffset, sizeof(s));
  return s;
}

control::EstimatorState VehiclePlugin::estimator_state(const mjData* d) const {
  control::EstimatorState s;
  std::memcpy(&s, d->userdata + UserdataLayout::kEstimatorOffset, sizeof(s));
  return s;
}

control::Measurement VehiclePlugin::estimate(const mjModel* m, const mjData* d) const {
  const control::Measurement truth = ideal_measurement(m, d, vehicle_);
  if (!sensors_enabled_) return truth;
  const control::EstimatorState es = estimator_state(d);
  if (es.initialized == 0.0) return truth;
  control::Measurement out = estimator_.output(es);
  out.top.rotor_speed_sum_rad_s = truth.top.rotor_speed_sum_rad_s;  // ESC RPM telemetry
  out.bottom.rotor_speed_sum_rad_s = truth.bottom.rotor_speed_sum_rad_s;
  return out;
}

control::Measurement VehiclePlugin::sense(const mjModel* m, mjData* d) const {
  SensorState ss = sensor_state(d);
  control::EstimatorState es = estimator_state(d);
  control::EstimatorInput in;
  control::BootInput boot;
  bool booted = false;
  sensors_.sample(m, d, ss, &in, &boot, &booted);
  if (booted) estimator_.initialize(boot, es);
  estimator_.step(in, es);
  std::memcpy(d->userdata + UserdataLayout::kSensorOffset, &ss, sizeof(ss));
  std::memcpy(d->userdata + UserdataLayout::kEstimatorOffset, &es, sizeof(es));
  control::Measurement out = estimator_.output(es);
  for (int f = 0; f < 2; ++f) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += d->act[vehicle_.rotor_ids[3 * f + k].act_adr];
    (f == 0 ? out.top : out.bottom).rotor_speed_sum_rad_s = sum;  // ESC RPM telemetry
  }
  return out;
}

control::ControllerState VehiclePlugin::controller_state(const mjData* d) const {
  control::ControllerState s;
  std::memcpy(&s, d->userdata + UserdataLayout::kControllerOffset, sizeof(s));
  return s;
}

mjtNum VehiclePlugin::act_dyn(const mjModel*, const mjData* d, int actuator) const {
  const int i = rotor_of_actuator(actuator);
  if (i < 0) return 0.0;
  return rotor_acceleration(vehicle_.rotors[i], d->act[vehicle_.rotor_ids[i].act_adr], d->ctrl[actuator]);
}

mjtNum VehiclePlugin::act_gain(const mjModel*, const mjData* d, int actuator) const {
  // force = gain * act = C_L w * w: the thrust along the rotor site's z; the gear's sixth
  // component turns the same force into the drag torque -/+ kappa f about that axis.
  const int i = rotor_of_actuator(actuator);
  if (i < 0) return 0.0;
  const double scale = d->time >= fault_time_s_[i] ? fault_scale_[i] : 1.0;
  return scale * vehicle_.rotors[i].C_L * d->act[vehicle_.rotor_ids[i].act_adr];
}

void VehiclePlugin::set_rotor_faults(const std::array<double, 6>& t_fail_s, const std::array<double, 6>& thrust_scale) {
  fault_time_s_ = t_fail_s;
  fault_scale_ = thrust_scale;
}

void VehiclePlugin::passive(const mjModel* m, mjData* d) const {
  // The controller runs first, here: MuJoCo calls mjcb_passive before mjcb_control, and the
  // spin-up reaction below needs this instant's command. Run later (mjcb_control only), the
  // reaction would use whatever command the previous mj_forward left in d->ctrl, so an extra
  // mj_forward at the same time would change the next step (tests/plugin_test.cc guards it).
  // Position and velocity stages are complete at this point, which is all the controller reads.
  control(m, d);
  if (!vehicle_.gyroscopic || vehicle_.rotor_inertia_kgm2 == 0.0) return;
  // Each rotor carries spin momentum h = spin I_r w z_F. Turning it with the frame (w_F x h)
  // and spinning it up (I_r dw/dt z_F) takes a torque the rotor's reaction returns to the frame:
  // tau_F = -w_F x h - spin I_r (dw/dt) z_F, with dw/dt the motor model at the current command,
  // the same value mjcb_act_dyn returns for this state.
  for (int f = 0; f < 2; ++f) {
    const int b = vehicle_.frame(f).body;
    const Vec3 w_F_W(d->cvel[6 * b], d->cvel[6 * b + 1], d->cvel[6 * b + 2]);  // angular part, world axes
    const Vec3 z_W(d->xmat[9 * b + 2], d->xmat[9 * b + 5], d->xmat[9 * b + 8]);
    double momentum = 0.0, spin_up = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int i = 3 * f + k;
      const RotorParams& r = vehicle_.rotors[i];
      const double w = d->act[vehicle_.rotor_ids[i].act_adr];
      momentum += r.spin * vehicle_.rotor_inertia_kgm2 * w;
      spin_up += r.spin * vehicle_.rotor_inertia_kgm2 *
                 rotor_acceleration(r, w, d->ctrl[vehicle_.rotor_ids[i].actuator]);
    }
    const Vec3 torque_W = -w_F_W.cross(momentum * z_W) - spin_up * z_W;
    mjtNum force[3] = {0, 0, 0};
    mjtNum torque[3] = {torque_W.x(), torque_W.y(), torque_W.z()};
    mj_applyFT(m, d, force, torque, d->xipos + 3 * b, b, d->qfrc_passive);
  }
}

void VehiclePlugin::control(const mjModel* m, mjData* d) const {
  if (!controller_ && !sensors_enabled_) return;
  // A second call at one instant (mjcb_control after mjcb_passive, or a repeated mj_forward)
  // would compute the measurement only to find no loop due: d->ctrl and the mocap ghost already
  // hold this instant's values. (Sensors mode keeps its own idempotent sampling.)
  if (!sensors_enabled_ && !controller_->due(d->time, controller_state(d))) return;
  const control::Measurement meas = sensors_enabled_ ? sense(m, d)
                                    : measurement_   ? measurement_(m, d)
                                                     : ideal_measurement(m, d, vehicle_);
  if (!controller_) return;
  const control::ReferenceSample ref = control::evaluate_reference(reference_, d->time);
  control::ControllerState s = controller_state(d);
  if (controller_->step(d->time, meas, ref, s))
    std::memcpy(d->userdata + UserdataLayout::kControllerOffset, &s, sizeof(s));
  for (int i = 0; i < 6; ++i) d->ctrl[vehicle_.rotor_ids[i].actuator] = s.u[i];
  if (vehicle_.mocap_reference >= 0) set_mocap_pose(d, vehicle_.mocap_reference, ref.p_W, s.ref_euler_rad);
}

}  // namespace dualhex::plugin
