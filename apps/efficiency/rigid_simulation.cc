#include "rigid_simulation.h"

#include <cmath>

#include <Eigen/Geometry>

#include "runner/mujoco_errors.h"
#include "runner/flight_core.h"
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
  runner::place_vehicle(m_, d_, root(), sc_);
  const control::Mat3 R = control::rotation_from_euler_zyx(sc_.initial_euler_rad.x(), sc_.initial_euler_rad.y(),
                                                           sc_.initial_euler_rad.z());
  if (!sc_.start_on_ground && sc_.start_rotors_at_hover) {
    // Rotor speeds of the allocation for hover at the initial attitude.
    const control::RigidVehicleParams& p = v.params();
    control::Vec6 w = control::Vec6::Zero();
    w.head<3>() = R.transpose() * control::Vec3(0.0, 0.0, p.mass_kg * p.gravity_m_s2);
    if (!controller_->fully_actuated()) w.head<2>().setZero();
    const control::GeneralAllocationResult r = controller_->allocator().allocate(w);
    // Each rotor in its steady state at that speed (ESC integrator and delay lines too), as
    // runner::Simulation starts the dual-frame vehicle: no start transient of the ESC loops.
    plugin::PropulsionState ps = v.propulsion_state(m_, d_);
    for (int i = 0; i < v.rotor_count(); ++i)
      v.rotors().hold_speed(d_, i, std::sqrt(r.thrust_N[i] / v.rotor(i).C_L), v.rotor_run(m_, d_), &ps);
    v.set_propulsion_state(m_, d_, ps);
  }
  mj_forward(m_, d_);
}

runner::FreeRoot RigidSimulation::root() const {
  return runner::FreeRoot{plugin_->body(), plugin_->root_qpos(), plugin_->root_dof()};
}

bool RigidSimulation::step() {
  if (divergence_) return false;
  runner::apply_pushes(d_, plugin_->body(), sc_.pushes);
  std::string cause = runner::guarded_step(m_, d_);
  if (cause.empty()) cause = runner::divergence_cause(m_, d_, root());
  if (!cause.empty()) divergence_ = cause;
  return !divergence_;
}

std::array<double, 6> RigidSimulation::applied_thrust_N() const {
  std::array<double, 6> f{};
  for (int i = 0; i < plugin_->rotor_count(); ++i) f[i] = d_->actuator_force[plugin_->rotor_ids(i).actuator];
  return f;
}

control::Measurement RigidSimulation::measure() {
  const std::string error = runner::guarded_forward(m_, d_);
  if (!error.empty() && !divergence_) divergence_ = error;
  return plugin_->measurement(m_, d_);
}

}  // namespace dualhex::efficiency
