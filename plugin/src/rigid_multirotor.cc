#include "dualhex/plugin/rigid_multirotor.h"

#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "dualhex/controller/loop_schedule.h"
#include "dualhex/plugin/engine_plugin.h"
#include "dualhex/plugin/instance_names.h"
#include "dualhex/plugin/mocap_pose.h"

namespace dualhex::plugin {
namespace {
using control::Mat3;
using control::Vec3;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Mat3 quat_to_mat(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix(); }
}  // namespace

std::unique_ptr<RigidMultirotor> RigidMultirotor::create(const mjModel* m, mjData*, int instance, std::string* error) {
  std::unique_ptr<RigidMultirotor> p(new RigidMultirotor());
  p->instance_ = instance;
  ConfigReader config(m, instance, kRigidPluginName);
  RotorConfig rotor_config = default_rotor_config();
  if (!read_rotor_config(config, &rotor_config)) {
    *error = config.error();
    return nullptr;
  }
  auto fail = [&](const std::string& what) {
    *error = config.where() + ": " + what;
    return nullptr;
  };
  const std::string pre = instance_prefix(m, instance);  // the vehicle's attach prefix
  p->body_ = find_in_instance(m, instance, mjOBJ_BODY, "airframe");
  if (p->body_ < 0) return fail("body '" + pre + "airframe' not found: the rigid multirotor needs it");
  const int j = m->body_jntadr[p->body_];
  if (m->body_jntnum[p->body_] != 1 || m->jnt_type[j] != mjJNT_FREE)
    return fail("body '" + pre + "airframe' must have exactly one joint, a freejoint");
  p->root_qpos_ = m->jnt_qposadr[j];
  p->root_dof_ = m->jnt_dofadr[j];
  std::string why;
  if (!p->rotors_.bind(m, instance, rotor_config, 0, &why)) return fail(why);
  for (int i = 0; i < p->rotors_.count(); ++i)
    if (p->rotors_.ids(i).body != p->body_)
      return fail("actuator '" + pre + "rotor" + std::to_string(i + 1) + "': its site must be on body '" + pre +
                  "airframe'");

  // Controller parameters from the compiled model. B is the body frame; the inertial frame
  // sits at body_ipos with orientation body_iquat.
  control::RigidVehicleParams& cp = p->params_;
  const int b = p->body_;
  cp.mass_kg = m->body_mass[b];
  const Vec3 c_B(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]);
  const Mat3 R_I = quat_to_mat(m->body_iquat + 4 * b);
  const Vec3 I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
  cp.J_B = R_I * I.asDiagonal() * R_I.transpose();
  cp.gravity_m_s2 = -m->opt.gravity[2];
  cp.rotor_count = p->rotors_.count();
  double cl = 0.0, wmax = 1e30;
  for (int i = 0; i < cp.rotor_count; ++i) {
    const int s = p->rotors_.ids(i).site;
    const RotorParams& r = p->rotors_.nominal(i);
    control::RotorGeometry& g = cp.rotors[i];
    g.p_B = Vec3(m->site_pos[3 * s], m->site_pos[3 * s + 1], m->site_pos[3 * s + 2]) - c_B;
    g.axis_B = quat_to_mat(m->site_quat + 4 * s).col(2);
    g.spin = r.spin;
    g.kappa_m = r.kappa_m;
    cl += r.C_L / cp.rotor_count;
    wmax = std::fmin(wmax, r.omega_max_rad_s);
  }
  cp.C_L = cl;
  cp.omega_max_rad_s = wmax;
  p->controller_ = std::make_shared<control::RigidController>(cp, control::RigidControllerSettings{});
  return p;
}

RigidMultirotor* RigidMultirotor::of(const mjModel* m, mjData* d) { return plugin_object<RigidMultirotor>(m, d, kRigidPluginName); }
const RigidMultirotor* RigidMultirotor::of(const mjModel* m, const mjData* d) { return of(m, const_cast<mjData*>(d)); }

void RigidMultirotor::set_controller(std::shared_ptr<const control::RigidController> controller,
                                     control::ReferenceSpec reference) {
  controller_ = std::move(controller);
  reference_ = std::move(reference);
}

void RigidMultirotor::reset_state(mjtNum* s) const {
  std::memcpy(s, &rotors_.config().run, sizeof(RotorRunState));
  PropulsionState ps;
  rotors_.reset(&ps);
  store_propulsion(ps, rotors_.delay_lines(), s + kPropulsionOffset, s + kDelayLines);
  const control::RigidControllerState c;
  std::memcpy(s + kControllerOffset, &c, sizeof(c));
  tick_valid_ = false;
  clock_ = StepClock{};
}

RotorRunState RigidMultirotor::rotor_run(const mjModel* m, const mjData* d) const {
  RotorRunState run;
  std::memcpy(static_cast<void*>(&run), state(m, d), sizeof(run));
  return run;
}

PropulsionState RigidMultirotor::propulsion_state(const mjModel* m, const mjData* d) const {
  return load_propulsion(state(m, d) + kPropulsionOffset, state(m, d) + kDelayLines, rotors_.delay_lines());
}

void RigidMultirotor::set_propulsion_state(const mjModel* m, mjData* d, const PropulsionState& ps) const {
  store_propulsion(ps, rotors_.delay_lines(), state(m, d) + kPropulsionOffset, state(m, d) + kDelayLines);
}

control::RigidControllerState RigidMultirotor::controller_state(const mjModel* m, const mjData* d) const {
  if (tick_valid_) return tick_;
  control::RigidControllerState s;
  std::memcpy(static_cast<void*>(&s), state(m, d) + kControllerOffset, sizeof(s));
  return s;
}

control::Measurement RigidMultirotor::measurement(const mjModel*, const mjData* d) const {
  control::Measurement meas;
  const int b = body_;
  meas.R_WB = Eigen::Map<const RowMat3>(d->xmat + 9 * b);
  const Vec3 x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  meas.p_W = Vec3(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
  // Free joint: linear velocity of the body origin in W, angular velocity in the body axes.
  const double* qv = d->qvel + root_dof_;
  meas.w_B = Vec3(qv[3], qv[4], qv[5]);
  meas.v_W = Vec3(qv[0], qv[1], qv[2]) + (meas.R_WB * meas.w_B).cross(meas.p_W - x);
  return meas;
}

void RigidMultirotor::commands(const mjModel* m, const mjData* d, double* u) const {
  if (!controller_) return rotors_.commands_from_ctrl(m, d, u);
  const control::RigidControllerState s = controller_state(m, d);
  for (int i = 0; i < rotors_.count(); ++i) u[i] = s.u[i];
}

void RigidMultirotor::tick(const mjModel* m, const mjData* d) const {
  tick_valid_ = false;
  tick_ = controller_state(m, d);
  tick_valid_ = true;
  if (!controller_) return;
  const control::ReferenceSample ref = control::evaluate_reference(reference_, d->time);
  controller_->step(control::step_time(d->time, m->opt.timestep), measurement(m, d), ref, tick_);
}

// The stages, as the dual-frame vehicle's (vehicle_plugin.h), without its air and sensors.
void RigidMultirotor::compute_passive(const mjModel* m, mjData* d) const {
  const RotorRunState run = rotor_run(m, d);
  ps_ = rotors_.primed(d, run, propulsion_state(m, d));
  if (clock_.begin(m, d)) tick(m, d);
  double u[kMaxRotors];
  commands(m, d, u);
  rotors_.commands_before_actuation(ps_, !controller_, u);
  rotors_.solve(d, u, run, ps_, &now_);
  BodyWrenches wrenches;
  rotors_.apply_reactions(m, d, run, now_, &wrenches);
  wrenches.apply(m, d);
}

void RigidMultirotor::compute_act_dot(const mjModel* m, mjData* d) const {
  const bool first = clock_.begin(m, d);
  const RotorRunState run = rotor_run(m, d);
  ps_ = rotors_.primed(d, run, propulsion_state(m, d));
  if (!tick_valid_) tick(m, d);
  double u[kMaxRotors];
  commands(m, d, u);
  rotors_.solve(d, u, run, ps_, &now_);
  rotors_.act_dot(d, now_);
  if (first) start_now_ = now_;
}

void RigidMultirotor::compute_actuator(const mjModel* m, mjData* d) const { rotors_.thrust(d, rotor_run(m, d), now_); }

void RigidMultirotor::advance(const mjModel* m, mjData* d) const {
  if (tick_valid_) std::memcpy(state(m, d) + kControllerOffset, &tick_, sizeof(tick_));
  PropulsionState ps = ps_;
  rotors_.advance(m, d, rotor_run(m, d), start_now_, &ps);
  set_propulsion_state(m, d, ps);
  tick_valid_ = false;
  clock_.end_step();
}

}  // namespace dualhex::plugin
