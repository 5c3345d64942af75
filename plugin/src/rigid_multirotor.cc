#include "dualhex/plugin/mocap_pose.h"
#include "dualhex/plugin/rigid_multirotor.h"

#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

namespace dualhex::plugin {
namespace {
using control::Mat3;
using control::Vec3;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Mat3 quat_to_mat(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix(); }

bool fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

bool numeric(const mjModel* m, const char* name, double lo, double hi, double* out, std::string* error) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0) return true;
  if (m->numeric_size[id] < 1) return fail(error, std::string("custom numeric '") + name + "': no data");
  const double v = m->numeric_data[m->numeric_adr[id]];
  if (!(v >= lo && v <= hi))
    return fail(error, std::string("custom numeric '") + name + "': data " + std::to_string(v) + " out of range; allowed: [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
  *out = v;
  return true;
}
}  // namespace

std::unique_ptr<RigidMultirotor> RigidMultirotor::create(const mjModel* m, std::string* error) {
  std::unique_ptr<RigidMultirotor> p(new RigidMultirotor());
  for (int& a : p->rotor_of_actuator_) a = -1;
  p->body_ = mj_name2id(m, mjOBJ_BODY, "airframe");
  if (p->body_ < 0) return fail(error, "body 'airframe' not found: the rigid multirotor needs it"), nullptr;
  const int j = m->body_jntadr[p->body_];
  if (m->body_jntnum[p->body_] != 1 || m->jnt_type[j] != mjJNT_FREE)
    return fail(error, "body 'airframe' must have exactly one joint, a freejoint"), nullptr;
  p->root_qpos_ = m->jnt_qposadr[j];
  p->root_dof_ = m->jnt_dofadr[j];
  if (m->nu > kMaxActuators) return fail(error, "too many actuators; allowed: <= 64"), nullptr;
  for (int i = 0; i < control::kMaxRotors; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0) break;
    if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_dyntype[a] != mjDYN_USER || m->actuator_gaintype[a] != mjGAIN_USER)
      return fail(error, "actuator '" + name + "': needs site transmission, dyntype=\"user\", gaintype=\"user\""), nullptr;
    const int site = m->actuator_trnid[2 * a];
    if (m->site_bodyid[site] != p->body_) return fail(error, "actuator '" + name + "': its site must be on body 'airframe'"), nullptr;
    // MuJoCo 2.2.2: the actuators with activation are the last na, in order.
    const int act_adr = a - (m->nu - m->na);
    if (act_adr < 0 || act_adr >= m->na) return fail(error, "actuator '" + name + "': needs one activation (the rotor speed)"), nullptr;
    RotorIds ids;
    ids.actuator = a;
    ids.site = site;
    ids.act_adr = act_adr;
    p->ids_[i] = ids;
    p->rotors_[i] = rotor_params_from_model(m, ids);
    const RotorParams& r = p->rotors_[i];
    if (!(r.C_L > 0.0) || !(r.omega_max_rad_s > 0.0) || !(r.tau_up_s > 0.0) || !(r.tau_down_s > 0.0) || r.tau_closed_loop_s < 0.0)
      return fail(error, "actuator '" + name + "': gainprm[0] (C_L), actrange max, dynprm[0..1] must be > 0, dynprm[2] >= 0"),
             nullptr;
    p->rotor_of_actuator_[a] = i;
    p->n_ = i + 1;
  }
  if (p->n_ == 0) return fail(error, "no actuator 'rotor1': the rigid multirotor needs rotor1..rotorN (N <= 6)"), nullptr;
  if (m->nuserdata < control::kRigidControllerStateDoubles)
    return fail(error, "size nuserdata = " + std::to_string(m->nuserdata) + " is too small; allowed: >= " +
                           std::to_string(control::kRigidControllerStateDoubles)),
           nullptr;
  double gyro = 1.0;
  if (!numeric(m, "dualhex_rotor_inertia", 0.0, 1e-3, &p->rotor_inertia_kgm2_, error)) return nullptr;
  if (!numeric(m, "dualhex_gyroscopic", 0.0, 1.0, &gyro, error)) return nullptr;
  p->gyroscopic_ = gyro == 1.0;
  const int ref = mj_name2id(m, mjOBJ_BODY, "reference");
  p->mocap_reference_ = ref >= 0 ? m->body_mocapid[ref] : -1;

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
  cp.rotor_count = p->n_;
  double cl = 0.0, wmax = 1e30;
  for (int i = 0; i < p->n_; ++i) {
    const int s = p->ids_[i].site;
    control::RotorGeometry& g = cp.rotors[i];
    g.p_B = Vec3(m->site_pos[3 * s], m->site_pos[3 * s + 1], m->site_pos[3 * s + 2]) - c_B;
    g.axis_B = quat_to_mat(m->site_quat + 4 * s).col(2);
    g.spin = p->rotors_[i].spin;
    g.kappa_m = p->rotors_[i].kappa_m;
    cl += p->rotors_[i].C_L / p->n_;
    wmax = std::fmin(wmax, p->rotors_[i].omega_max_rad_s);
  }
  cp.C_L = cl;
  cp.omega_max_rad_s = wmax;
  return p;
}

void RigidMultirotor::set_controller(std::shared_ptr<const control::RigidController> controller,
                                     control::ReferenceSpec reference) {
  controller_ = std::move(controller);
  reference_ = std::move(reference);
}

void RigidMultirotor::init_data(mjData* d) const {
  const control::RigidControllerState s;
  std::memcpy(d->userdata, &s, sizeof(s));
}

control::RigidControllerState RigidMultirotor::controller_state(const mjData* d) const {
  control::RigidControllerState s;
  std::memcpy(&s, d->userdata, sizeof(s));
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

mjtNum RigidMultirotor::act_dyn(const mjModel*, const mjData* d, int actuator) const {
  const int i = rotor_of_actuator(actuator);
  if (i < 0) return 0.0;
  return rotor_acceleration(rotors_[i], d->act[ids_[i].act_adr], d->ctrl[actuator]);
}

mjtNum RigidMultirotor::act_gain(const mjModel*, const mjData* d, int actuator) const {
  const int i = rotor_of_actuator(actuator);
  if (i < 0) return 0.0;
  return rotors_[i].C_L * d->act[ids_[i].act_adr];  // force = gain * act = C_L w^2
}

void RigidMultirotor::passive(const mjModel* m, mjData* d) const {
  control(m, d);  // first, as VehiclePlugin: the spin-up reaction needs this instant's command
  if (!gyroscopic_ || rotor_inertia_kgm2_ == 0.0) return;
  // Each rotor carries h_i = s_i I_r w_i a_i; the body turning it (w x h) and the motor
  // spinning it up (s_i I_r dw_i/dt a_i) take torques whose reactions act on the airframe.
  const int b = body_;
  const Vec3 w_W(d->cvel[6 * b], d->cvel[6 * b + 1], d->cvel[6 * b + 2]);
  const Mat3 R = Eigen::Map<const RowMat3>(d->xmat + 9 * b);
  Vec3 torque_W = Vec3::Zero();
  for (int i = 0; i < n_; ++i) {
    const Vec3 a_W = R * params_.rotors[i].axis_B;
    const double w = d->act[ids_[i].act_adr];
    const double dw = rotor_acceleration(rotors_[i], w, d->ctrl[ids_[i].actuator]);
    torque_W += -w_W.cross(rotors_[i].spin * rotor_inertia_kgm2_ * w * a_W) - rotors_[i].spin * rotor_inertia_kgm2_ * dw * a_W;
  }
  mjtNum force[3] = {0, 0, 0};
  mjtNum torque[3] = {torque_W.x(), torque_W.y(), torque_W.z()};
  mj_applyFT(m, d, force, torque, d->xipos + 3 * b, b, d->qfrc_passive);
}

void RigidMultirotor::control(const mjModel* m, mjData* d) const {
  if (!controller_) return;
  const control::Measurement meas = measurement(m, d);
  const control::ReferenceSample ref = control::evaluate_reference(reference_, d->time);
  control::RigidControllerState s = controller_state(d);
  if (controller_->step(d->time, meas, ref, s)) std::memcpy(d->userdata, &s, sizeof(s));
  for (int i = 0; i < n_; ++i) d->ctrl[ids_[i].actuator] = s.u[i];
  if (mocap_reference_ >= 0) set_mocap_pose(d, mocap_reference_, ref.p_W, s.ref_euler_rad);
}

}  // namespace dualhex::plugin
