#include "runner/simulation.h"
#include "runner/flight_core.h"
#include "runner/model_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <Eigen/Geometry>

#include "dualhex/plugin/ideal_measurement.h"
#include "dualhex/plugin/imperfections.h"
#include "runner/mujoco_errors.h"

namespace dualhex::runner {
namespace {
using control::Mat3;
using control::Vec3;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

}  // namespace

std::unique_ptr<Simulation> Simulation::create(const Scenario& sc, VehicleVariant variant, std::string* error,
                                               ModelCache* models) {
  runner::install_error_handlers();
  std::unique_ptr<Simulation> s(new Simulation());
  s->sc_ = sc;
  s->variant_ = variant;
  // The instance is compiled with the loop rates of the controller the scenario flies (unless
  // --config names them): the plugin rejects config rates above the physics rate, and the
  // scenario's own were checked against its timestep when it was parsed.
  std::map<std::string, std::string> config = sc.plugin_config;
  const std::pair<const char*, double> rates[3] = {{"position_rate", sc.controller.position_rate_hz},
                                                   {"attitude_rate", sc.controller.attitude_rate_hz},
                                                   {"frame_rate", sc.controller.frame_rate_hz}};
  for (const auto& [key, hz] : rates) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", hz);
    config.emplace(key, text);
  }
  s->m_ = models ? models->load(sc.model_path, sc.timestep_s, error, config)
                 : load_model(sc.model_path, sc.timestep_s, error, config);
  if (!s->m_) return nullptr;
  std::string why;
  // The controller gets the nominal vehicle, read from an mjData made before any imperfection
  // is applied to the model.
  mjData* nominal_data = mj_makeData(s->m_);
  if (!nominal_data) {
    *error = sc.model_path + ": mj_makeData failed";
    return nullptr;
  }
  const plugin::VehiclePlugin* probe = plugin::VehiclePlugin::of(s->m_, nominal_data);
  if (!probe) {
    mj_deleteData(nominal_data);
    *error = sc.model_path + ": the model has no dualhex.vehicle plugin instance (models/dualhex.xml)";
    return nullptr;
  }
  const plugin::VehicleModel vehicle = probe->vehicle();
  const control::VehicleParams nominal = plugin::controller_params_from_model(s->m_, nominal_data, vehicle);
  mj_deleteData(nominal_data);
  if (variant != VehicleVariant::kNominal &&
      !plugin::apply_model_imperfections(s->m_, vehicle, sc.imperfections, &why)) {
    *error = sc.file + ": " + why;
    return nullptr;
  }
  s->d_ = mj_makeData(s->m_);
  s->plugin_ = plugin::VehiclePlugin::of(s->m_, s->d_);
  s->controller_ = std::make_shared<control::Controller>(nominal, sc.controller);
  s->plugin_->set_controller(s->controller_);
  control::EstimatorSettings est = plugin::estimator_settings_for(sc.sensors, sc.estimator);
  est.gravity_m_s2 = nominal.gravity_m_s2;
  if (!s->plugin_->set_sensors(s->m_, sc.sensors, est, &why)) {
    *error = sc.model_path + ": " + why;
    return nullptr;
  }
  // The air: the scenario's <wind>, <gust>s and <aerodynamics> over the model's config.
  plugin::AeroConfig air = s->plugin_->aero_config();
  const AirSettings& a = sc.air;
  air.interference = a.interference.value_or(air.interference);
  air.rotor_drag = a.rotor_drag.value_or(air.rotor_drag);
  air.inflow = a.inflow.value_or(air.inflow);
  air.ground_effect = a.ground_effect.value_or(air.ground_effect);
  air.airframe_drag = a.airframe_drag.value_or(air.airframe_drag);
  if (a.wind) air.wind = *a.wind;
  s->plugin_->set_aero_config(air);
  s->set_initial_state();
  return s;
}

Simulation::~Simulation() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

long Simulation::total_steps() const { return std::lround(sc_.duration_s / sc_.timestep_s); }

void Simulation::set_initial_state() {
  // Per-run settings in plugin_state: the variant's rotor imperfections and the faults.
  plugin::RotorRunState run = plugin_->rotor_run(m_, d_);
  if (variant_ != VehicleVariant::kNominal) plugin::apply_rotor_imperfections(sc_.imperfections, &run);
  for (const RotorFault& f : sc_.faults) {
    run.fault_time_s[f.rotor - 1] = f.t_start_s;
    run.fault_kind[f.rotor - 1] = static_cast<double>(f.kind);
    // Only kThrust reads the scale; the others keep the default (1) so that a stray value
    // cannot leak into them.
    if (f.kind == plugin::RotorFaultKind::kThrust) run.fault_thrust_scale[f.rotor - 1] = f.thrust_scale;
  }
  plugin_->set_rotor_run(m_, d_, run);
  place_vehicle(m_, d_, root(), sc_);
  plugin_->restart_wind(m_, d_);  // the turbulence from the scenario's seed
  if (!sc_.start_on_ground && sc_.start_rotors_at_hover) {
    const control::VehicleParams& pn = controller_->params();
    const double w_hover = std::sqrt(pn.mass_kg * pn.gravity_m_s2 / 6.0 / pn.C_L);
    plugin::PropulsionState ps = plugin_->propulsion_state(m_, d_);
    plugin_->rotors().start_at_speed(d_, w_hover, run, &ps);
    plugin_->set_propulsion_state(m_, d_, ps);
  }
  // The plugin's reset set the pack to its config's state of charge; the scenario's <battery>
  // may start it lower (before mj_forward, so that the first solve sees this voltage).
  if (sc_.battery.initial_soc) {
    plugin::PropulsionState ps = plugin_->propulsion_state(m_, d_);
    ps.battery_soc = *sc_.battery.initial_soc;
    plugin_->set_propulsion_state(m_, d_, ps);
  }
  write_reference();
  mj_forward(m_, d_);
}

FreeRoot Simulation::root() const {
  const plugin::VehicleModel& v = plugin_->vehicle();
  return FreeRoot{v.fuselage_body, v.root_qpos, v.root_dof};
}

bool Simulation::step() {
  if (divergence_) return false;
  const int body = plugin_->vehicle().fuselage_body;
  apply_pushes(d_, body, sc_.pushes);
  write_reference();
  const double t0 = d_->time;
  std::string cause = guarded_step(m_, d_);
  if (cause.empty()) cause = divergence_cause(m_, d_, root());
  if (cause.empty()) return true;
  // MuJoCo answers a bad state by resetting mjData (time 0) and stepping on: report the time
  // of the step that went wrong, not the reset one.
  divergence_ = Divergence{t0, cause};
  return false;
}

void Simulation::write_reference() {
  plugin_->write_reference(m_, d_, control::evaluate_reference(sc_.reference, d_->time));
}

Sample Simulation::sample() {
  write_reference();
  const std::string error = guarded_forward(m_, d_);
  if (!error.empty() && !divergence_) divergence_ = Divergence{d_->time, error};
  const plugin::VehicleModel& v = plugin_->vehicle();
  const control::Measurement truth = plugin::vehicle_truth(m_, d_, v);
  const control::ControllerState cs = plugin_->controller_state(m_, d_);
  const control::ReferenceSample ref = control::evaluate_reference(sc_.reference, d_->time);
  Sample s;
  s.t_s = d_->time;
  s.p_W = truth.p_W;
  s.v_W = truth.v_W;
  s.euler_rad = control::euler_zyx_from_rotation(truth.R_WB);
  s.ref_p_W = ref.p_W;
  s.ref_euler_rad = ref.euler_rad;
  const plugin::FrameIds* frames[2] = {&v.top, &v.bottom};
  for (int f = 0; f < 2; ++f) {
    s.tilt_rad[2 * f] = d_->qpos[frames[f]->roll_qpos];
    s.tilt_rad[2 * f + 1] = d_->qpos[frames[f]->pitch_qpos];
    s.rotor_axis_tilt_rad[f] = std::acos(std::fmin(1.0, d_->xmat[9 * frames[f]->body + 8]));
  }
  for (int k = 0; k < 4; ++k) s.tilt_ref_rad[k] = cs.tilt_ref_rad[k];
  for (int i = 0; i < 6; ++i) {
    const int a = v.rotor_ids[i].actuator;
    s.omega_rad_s[i] = d_->act[v.rotor_ids[i].act_adr];
    s.thrust_N[i] = d_->actuator_force[a];
    s.u[i] = cs.u[i];
    s.thrust_sum_N += s.thrust_N[i];
  }
  const plugin::PropulsionNow& ps = plugin_->propulsion_now();
  for (int i = 0; i < 6; ++i) {
    s.drag_torque_Nm[i] = ps.drag_torque_Nm[i];
    s.motor_torque_Nm[i] = ps.motor_torque_Nm[i];
    s.motor_current_A[i] = ps.current_A[i];
  }
  s.battery_V = ps.battery_V;
  s.battery_current_A = ps.battery_current_A;
  const plugin::AeroNow& air = plugin_->aero_now();
  for (int i = 0; i < 6; ++i) s.interference[i] = air.interference[i];
  s.wind_W = control::Vec3(air.wind_W[0], air.wind_W[1], air.wind_W[2]);
  s.aero_force_W = control::Vec3(air.force_W[0], air.force_W[1], air.force_W[2]);
  s.battery_soc = plugin_->propulsion_state(m_, d_).battery_soc;
  const control::Measurement est = plugin_->estimate(m_, d_);
  s.est_p_W = est.p_W;
  s.est_v_W = est.v_W;
  s.est_euler_rad = control::euler_zyx_from_rotation(est.R_WB);
  if (plugin_->sensors_enabled() && plugin_->estimator_state(m_, d_).initialized != 0.0) {
    double q[4];
    plugin_->estimator().tilts(plugin_->estimator_state(m_, d_), q);
    for (int k = 0; k < 4; ++k) s.est_tilt_rad[k] = q[k];
    s.uwb_dropout = plugin_->sensors().uwb_in_dropout(d_->time);
  } else {
    for (int k = 0; k < 4; ++k) s.est_tilt_rad[k] = s.tilt_rad[k];
  }
  s.lateral_scale = cs.lateral_scale;
  s.torque_scale = cs.torque_scale;
  s.attitude_ref_clamped = cs.attitude_ref_clamped != 0.0;
  s.mixer_saturated = cs.mixer_saturated != 0.0;
  return s;
}

}  // namespace dualhex::runner
