#include "runner/simulation.h"
#include "runner/model_loader.h"

#include <cmath>

#include <Eigen/Geometry>

#include "dualhex/plugin/ideal_measurement.h"
#include "dualhex/plugin/imperfections.h"
#include "runner/mujoco_errors.h"

namespace dualhex::runner {
namespace {
using control::Mat3;
using control::Vec3;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

constexpr double kMaxSpeed_m_s = 100.0;   // beyond this the vehicle is lost, not flying
constexpr double kMaxDistance_m = 1e4;
}  // namespace

std::unique_ptr<Simulation> Simulation::create(const Scenario& sc, VehicleVariant variant, std::string* error) {
  runner::install_error_handlers();
  std::unique_ptr<Simulation> s(new Simulation());
  s->sc_ = sc;
  s->variant_ = variant;
  s->m_ = load_model(sc.model_path, sc.timestep_s, error);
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
  const plugin::Imperfections none;
  const plugin::Imperfections& imp = variant != VehicleVariant::kNominal ? sc.imperfections : none;
  if (!plugin::apply_model_imperfections(s->m_, vehicle, imp, &why)) {
    *error = sc.file + ": " + why;
    return nullptr;
  }
  s->d_ = mj_makeData(s->m_);
  s->plugin_ = plugin::VehiclePlugin::of(s->m_, s->d_);
  s->controller_ = std::make_shared<control::Controller>(nominal, sc.controller);
  s->plugin_->set_controller(s->controller_);
  s->plugin_->set_reference(sc.reference);
  control::EstimatorSettings est = plugin::estimator_settings_for(sc.sensors, sc.estimator);
  est.gravity_m_s2 = nominal.gravity_m_s2;
  if (!s->plugin_->set_sensors(s->m_, sc.sensors, est, &why)) {
    *error = sc.model_path + ": " + why;
    return nullptr;
  }
  s->set_initial_state();
  return s;
}

Simulation::~Simulation() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

long Simulation::total_steps() const { return std::lround(sc_.duration_s / sc_.timestep_s); }

void Simulation::set_initial_state() {
  const plugin::VehicleModel& v = plugin_->vehicle();
  // Per-run settings in plugin_state: the variant's rotor imperfections and the faults.
  plugin::RotorRunState& run = plugin_->rotor_run(m_, d_);
  if (variant_ != VehicleVariant::kNominal) plugin::apply_rotor_imperfections(sc_.imperfections, &run);
  for (const RotorFault& f : sc_.faults) {
    run.fault_time_s[f.rotor - 1] = f.t_start_s;
    run.fault_thrust_scale[f.rotor - 1] = f.thrust_scale;
  }
  const Eigen::Quaterniond q(control::rotation_from_euler_zyx(sc_.initial_euler_rad.x(), sc_.initial_euler_rad.y(),
                                                              sc_.initial_euler_rad.z()));
  double* qpos = d_->qpos + v.root_qpos;
  qpos[3] = q.w(); qpos[4] = q.x(); qpos[5] = q.y(); qpos[6] = q.z();
  for (int k = 0; k < 3; ++k) qpos[k] = 0.0;
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  // Place the composite centre of mass where the scenario says.
  double p[3], vel[3];
  plugin::vehicle_com_W(m_, d_, v, p, vel);
  for (int k = 0; k < 3; ++k) qpos[k] = sc_.initial_position_W[k] - p[k];
  if (sc_.start_on_ground) {
    // Lowest point of the vehicle's colliding geoms (the feet) just touching z = 0.
    mj_kinematics(m_, d_);
    double lowest = 1e9;
    for (int g = 0; g < m_->ngeom; ++g) {
      if (m_->body_rootid[m_->geom_bodyid[g]] != v.fuselage_body || m_->geom_contype[g] == 0) continue;
      lowest = std::fmin(lowest, d_->geom_xpos[3 * g + 2] - m_->geom_rbound[g]);
    }
    if (lowest < 1e9) qpos[2] -= lowest;
  }
  double* qvel = d_->qvel + v.root_dof;
  for (int k = 0; k < 3; ++k) qvel[k] = sc_.initial_velocity_W[k];
  if (!sc_.start_on_ground && sc_.start_rotors_at_hover) {
    const control::VehicleParams& pn = controller_->params();
    const double w_hover = std::sqrt(pn.mass_kg * pn.gravity_m_s2 / 6.0 / pn.C_L);
    for (const auto& r : v.rotor_ids) d_->act[r.act_adr] = w_hover;
  }
  mj_forward(m_, d_);
}

void Simulation::apply_pushes() {
  const int b = plugin_->vehicle().fuselage_body;
  double* xfrc = d_->xfrc_applied + 6 * b;
  for (int k = 0; k < 6; ++k) xfrc[k] = 0.0;
  for (const Push& push : sc_.pushes) {
    if (d_->time + 1e-12 >= push.t_start_s && d_->time + 1e-12 < push.t_start_s + push.duration_s) {
      for (int k = 0; k < 3; ++k) {
        xfrc[k] += push.force_W_N[k];
        xfrc[3 + k] += push.torque_W_Nm[k];
      }
    }
  }
}

bool Simulation::check_divergence(double t_step_start_s) {
  auto finite = [](const double* x, int n) {
    for (int i = 0; i < n; ++i) if (!std::isfinite(x[i])) return false;
    return true;
  };
  std::string cause;
  if (d_->warning[mjWARN_BADQACC].number > 0) cause = "MuJoCo reported a bad qacc (it resets the state; stopped instead)";
  else if (d_->warning[mjWARN_BADQPOS].number > 0 || d_->warning[mjWARN_BADQVEL].number > 0)
    cause = "MuJoCo reported a bad qpos/qvel";
  else if (!finite(d_->qpos, m_->nq) || !finite(d_->qvel, m_->nv) || !finite(d_->act, m_->na))
    cause = "NaN or inf in the state";
  else {
    const plugin::VehicleModel& v = plugin_->vehicle();
    const double* vel = d_->qvel + v.root_dof;
    const double* pos = d_->qpos + v.root_qpos;
    if (std::sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]) > kMaxSpeed_m_s)
      cause = "speed above " + std::to_string(int(kMaxSpeed_m_s)) + " m/s";
    else if (std::fabs(pos[0]) > kMaxDistance_m || std::fabs(pos[1]) > kMaxDistance_m || std::fabs(pos[2]) > kMaxDistance_m)
      cause = "position beyond 10 km";
  }
  if (cause.empty()) return true;
  // MuJoCo answers a bad state by resetting mjData (time 0) and stepping on: report the time
  // of the step that went wrong, not the reset one.
  divergence_ = Divergence{t_step_start_s, cause};
  return false;
}

bool Simulation::step() {
  if (divergence_) return false;
  apply_pushes();
  const double t0 = d_->time;
  try {
    mj_step(m_, d_);
  } catch (const runner::MujocoError& e) {
    divergence_ = Divergence{t0, e.what()};
    return false;
  }
  return check_divergence(t0);
}

Sample Simulation::sample() {
  try {
    mj_forward(m_, d_);
  } catch (const runner::MujocoError& e) {
    if (!divergence_) divergence_ = Divergence{d_->time, e.what()};
  }
  const plugin::VehicleModel& v = plugin_->vehicle();
  const control::Measurement truth = plugin::ideal_measurement(m_, d_, v);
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
