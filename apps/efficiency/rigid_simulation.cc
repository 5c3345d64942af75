#include "rigid_simulation.h"

#include <cmath>

#include <Eigen/Geometry>

#include "runner/mujoco_errors.h"
#include "runner/model_loader.h"

namespace dualhex::efficiency {

std::unique_ptr<RigidSimulation> RigidSimulation::create(const runner::Scenario& sc, const std::string& model_path,
                                                         std::string* error) {
  runner::install_error_handlers();
  std::unique_ptr<RigidSimulation> s(new RigidSimulation());
  s->sc_ = sc;
  s->m_ = runner::load_model(model_path, sc.timestep_s, error);
  if (!s->m_) return nullptr;
  s->d_ = mj_makeData(s->m_);
  s->plugin_ = s->d_ ? plugin::RigidMultirotor::of(s->m_, s->d_) : nullptr;
  if (!s->plugin_) {
    *error = model_path + ": the model has no dualhex.rigid plugin instance (models/coplanar_hex.xml)";
    return nullptr;
  }
  control::RigidControllerSettings cs;
  cs.body = sc.controller.body;
  cs.position_rate_hz = sc.controller.position_rate_hz;
  cs.attitude_rate_hz = sc.controller.attitude_rate_hz;
  cs.allocation.thrust_min_N = sc.controller.mixer.thrust_min_N;
  s->controller_ = std::make_shared<control::RigidController>(s->plugin_->params(), cs);
  s->plugin_->set_controller(s->controller_, sc.reference);
  s->set_initial_state();
  return s;
}

RigidSimulation::~RigidSimulation() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

long RigidSimulation::total_steps() const { return std::lround(sc_.duration_s / sc_.timestep_s); }

void RigidSimulation::set_initial_state() {
  const plugin::RigidMultirotor& v = *plugin_;
  const Eigen::Quaterniond q(control::rotation_from_euler_zyx(sc_.initial_euler_rad.x(), sc_.initial_euler_rad.y(),
                                                              sc_.initial_euler_rad.z()));
  double* qpos = d_->qpos + v.root_qpos();
  qpos[3] = q.w(); qpos[4] = q.x(); qpos[5] = q.y(); qpos[6] = q.z();
  for (int k = 0; k < 3; ++k) qpos[k] = 0.0;
  mj_kinematics(m_, d_);
  const int b = v.body();
  for (int k = 0; k < 3; ++k) qpos[k] = sc_.initial_position_W[k] - d_->xipos[3 * b + k];
  if (sc_.start_on_ground) {
    mj_kinematics(m_, d_);
    double lowest = 1e9;
    for (int g = 0; g < m_->ngeom; ++g) {
      if (m_->body_rootid[m_->geom_bodyid[g]] != b || m_->geom_contype[g] == 0) continue;
      lowest = std::fmin(lowest, d_->geom_xpos[3 * g + 2] - m_->geom_rbound[g]);
    }
    if (lowest < 1e9) qpos[2] -= lowest;
  }
  double* qvel = d_->qvel + v.root_dof();
  for (int k = 0; k < 3; ++k) qvel[k] = sc_.initial_velocity_W[k];
  if (!sc_.start_on_ground && sc_.start_rotors_at_hover) {
    // Rotor speeds of the allocation for hover at the initial attitude.
    const control::RigidVehicleParams& p = v.params();
    const control::Mat3 R = q.toRotationMatrix();
    control::Vec6 w = control::Vec6::Zero();
    w.head<3>() = R.transpose() * control::Vec3(0.0, 0.0, p.mass_kg * p.gravity_m_s2);
    if (!controller_->fully_actuated()) w.head<2>().setZero();
    const control::GeneralAllocationResult r = controller_->allocator().allocate(w);
    for (int i = 0; i < v.rotor_count(); ++i) d_->act[v.rotor_ids(i).act_adr] = std::sqrt(r.thrust_N[i] / v.rotor(i).C_L);
  }
  mj_forward(m_, d_);
}

bool RigidSimulation::step() {
  if (divergence_) return false;
  double* xfrc = d_->xfrc_applied + 6 * plugin_->body();
  for (int k = 0; k < 6; ++k) xfrc[k] = 0.0;
  for (const runner::Push& push : sc_.pushes) {
    if (d_->time + 1e-12 >= push.t_start_s && d_->time + 1e-12 < push.t_start_s + push.duration_s) {
      for (int k = 0; k < 3; ++k) {
        xfrc[k] += push.force_W_N[k];
        xfrc[3 + k] += push.torque_W_Nm[k];
      }
    }
  }
  try {
    mj_step(m_, d_);
  } catch (const runner::MujocoError& e) {
    divergence_ = e.what();
    return false;
  }
  for (int i = 0; i < m_->nq; ++i)
    if (!std::isfinite(d_->qpos[i])) divergence_ = "NaN or inf in the state";
  if (d_->warning[mjWARN_BADQACC].number > 0) divergence_ = "MuJoCo reported a bad qacc";
  const double* vel = d_->qvel + plugin_->root_dof();
  if (std::sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]) > 100.0) divergence_ = "speed above 100 m/s";
  return !divergence_;
}

std::array<double, 6> RigidSimulation::applied_thrust_N() const {
  std::array<double, 6> f{};
  for (int i = 0; i < plugin_->rotor_count(); ++i) f[i] = d_->actuator_force[plugin_->rotor_ids(i).actuator];
  return f;
}

control::Measurement RigidSimulation::measure() {
  try {
    mj_forward(m_, d_);
  } catch (const runner::MujocoError& e) {
    if (!divergence_) divergence_ = e.what();
  }
  return plugin_->measurement(m_, d_);
}

}  // namespace dualhex::efficiency
