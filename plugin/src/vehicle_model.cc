#include "dualhex/plugin/vehicle_model.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "dualhex/plugin/instance_names.h"

namespace dualhex::plugin {
namespace {

using control::Mat3;
using control::Vec3;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A check that fails with a message naming the element, the field and what is allowed.
struct Checker {
  std::string* error;
  bool ok = true;
  bool require(bool cond, const std::string& where, const std::string& field, double value,
               const std::string& allowed) {
    if (!cond && ok) {
      *error = where + ": " + field + " = " + fmt(value) + " is out of range; allowed: " + allowed;
      ok = false;
    }
    return cond;
  }
  bool fail(const std::string& msg) {
    if (ok) *error = msg;
    ok = false;
    return false;
  }
};

// An element of the instance's vehicle: `name` under its attach prefix (instance_names.h).
int find(const mjModel* m, int instance, int type, const std::string& name) {
  return find_in_instance(m, instance, static_cast<mjtObj>(type), name.c_str());
}

bool read_frame(const mjModel* m, int instance, Checker& c, const std::string& prefix, int fuselage, FrameIds& f) {
  const std::string pre = instance_prefix(m, instance);  // the vehicle's attach prefix
  const std::string body = pre + prefix + "_frame";
  f.body = find(m, instance, mjOBJ_BODY, prefix + "_frame");
  if (f.body < 0)
    return c.fail("body '" + body + "' not found: the plugin needs bodies " + pre + "fuselage, " + pre + "top_frame, " +
                  pre + "bottom_frame");
  if (m->body_parentid[f.body] != fuselage)
    return c.fail("body '" + body + "' must be a child of body '" + pre + "fuselage'");
  const std::string local[2] = {prefix + "_roll", prefix + "_pitch"};
  const std::string jn[2] = {pre + local[0], pre + local[1]};
  const Vec3 axes[2] = {Vec3::UnitX(), Vec3::UnitY()};
  int* ids[2] = {&f.roll_joint, &f.pitch_joint};
  if (m->body_jntnum[f.body] != 2)
    return c.fail("body '" + body + "' must have exactly two hinges, " + jn[0] + " then " + jn[1] + " (paper eq. 1)");
  for (int k = 0; k < 2; ++k) {
    const int j = find(m, instance, mjOBJ_JOINT, local[k]);
    if (j < 0) return c.fail("joint '" + jn[k] + "' not found in body '" + body + "'");
    if (j != m->body_jntadr[f.body] + k)
      return c.fail("joint '" + jn[k] + "' must be hinge number " + std::to_string(k + 1) + " of body '" + body +
                    "' (roll first, then pitch: R = Rx(phi) Ry(theta))");
    if (m->jnt_type[j] != mjJNT_HINGE) return c.fail("joint '" + jn[k] + "': type must be hinge");
    const Vec3 axis(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2]);
    if ((axis - axes[k]).norm() > 1e-9)
      return c.fail("joint '" + jn[k] + "': axis must be " + (k == 0 ? "1 0 0" : "0 1 0"));
    if (!m->jnt_limited[j]) return c.fail("joint '" + jn[k] + "': limited must be \"true\" (the 20 deg sleeves)");
    const double lim = std::fmax(std::fabs(m->jnt_range[2 * j]), std::fabs(m->jnt_range[2 * j + 1]));
    if (!c.require(lim > 0.0 && lim < M_PI / 2, "joint '" + jn[k] + "'", "range (rad)", lim, "(0, pi/2)")) return false;
    *ids[k] = j;
  }
  f.roll_qpos = m->jnt_qposadr[f.roll_joint];
  f.pitch_qpos = m->jnt_qposadr[f.pitch_joint];
  f.roll_dof = m->jnt_dofadr[f.roll_joint];
  f.pitch_dof = m->jnt_dofadr[f.pitch_joint];
  return true;
}

}  // namespace

bool read_vehicle_model(const mjModel* m, const RotorSet& rotors, VehicleModel* out, std::string* error, int instance) {
  Checker c{error};
  VehicleModel v;
  const std::string pre = instance_prefix(m, instance);  // the vehicle's attach prefix
  v.fuselage_body = find(m, instance, mjOBJ_BODY, "fuselage");
  if (v.fuselage_body < 0)
    return c.fail("body '" + pre + "fuselage' not found: the plugin needs bodies " + pre + "fuselage, " + pre +
                  "top_frame, " + pre + "bottom_frame");
  const int root = m->body_jntadr[v.fuselage_body];
  if (m->body_jntnum[v.fuselage_body] != 1 || m->jnt_type[root] != mjJNT_FREE)
    return c.fail("body '" + pre + "fuselage' must have exactly one joint, a freejoint");
  v.root_qpos = m->jnt_qposadr[root];
  v.root_dof = m->jnt_dofadr[root];
  if (!read_frame(m, instance, c, "top", v.fuselage_body, v.top)) return false;
  if (!read_frame(m, instance, c, "bottom", v.fuselage_body, v.bottom)) return false;
  if (rotors.count() != 6) return c.fail("the vehicle needs six rotor actuators, rotor1..rotor6");
  for (int i = 0; i < 6; ++i) {
    v.rotor_ids[i] = rotors.ids(i);
    v.rotors[i] = rotors.nominal(i);
    const bool top = i < 3;
    const std::string name = pre + "rotor" + std::to_string(i + 1);
    if (rotors.ids(i).body != v.frame(VehicleModel::frame_of_rotor(i)).body)
      return c.fail("site '" + name + "' must be in body '" + pre + (top ? "top_frame" : "bottom_frame") + "'");
    // Paper: top rotors counter-clockwise (reaction -C_T w^2), bottom clockwise (+C_T w^2).
    if (v.rotors[i].spin != (top ? 1.0 : -1.0))
      return c.fail("actuator '" + name + "': gear[5] = " + fmt(m->actuator_gear[6 * rotors.ids(i).actuator + 5]) +
                    " has the wrong sign; allowed: " + (top ? "[-1, 0) for top rotors (counter-clockwise)"
                                                             : "(0, 1] for bottom rotors (clockwise)"));
  }
  v.rotor_inertia_kgm2 = rotors.nominal(0).inertia_kgm2;
  const int ref_body = find(m, instance, mjOBJ_BODY, "reference");
  v.mocap_reference = ref_body >= 0 ? m->body_mocapid[ref_body] : -1;
  *out = v;
  return true;
}

control::VehicleParams controller_params_from_model(const mjModel* m, const VehicleModel& v) {
  mjData* d = mj_makeData(m);
  const control::VehicleParams p = controller_params_from_model(m, d, v);
  mj_deleteData(d);
  return p;
}

control::VehicleParams controller_params_from_model(const mjModel* m, mjData* d, const VehicleModel& v) {
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i];  // zero tilt
  mj_kinematics(m, d);
  control::VehicleParams p = control::default_vehicle_params();
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != v.fuselage_body) continue;
    mass += m->body_mass[b];
    com += m->body_mass[b] * Vec3(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
  }
  com /= mass;
  Mat3 J = Mat3::Zero();
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat + 9 * v.fuselage_body);
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != v.fuselage_body) continue;
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->ximat + 9 * b);
    const Vec3 I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    const Vec3 r = Vec3(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]) - com;
    J += R * I.asDiagonal() * R.transpose() + m->body_mass[b] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  p.mass_kg = mass;
  p.J_B = R_WB.transpose() * J * R_WB;
  const double* g = m->opt.gravity;
  p.gravity_m_s2 = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const Vec3 fus(d->xpos[3 * v.fuselage_body], d->xpos[3 * v.fuselage_body + 1], d->xpos[3 * v.fuselage_body + 2]);
  const Vec3 com_B = R_WB.transpose() * (com - fus);
  control::FrameGeometry* frames[2] = {&p.top, &p.bottom};
  for (int f = 0; f < 2; ++f) {
    const int b = v.frame(f).body;
    frames[f]->p_pivot_B = Vec3(m->body_pos[3 * b], m->body_pos[3 * b + 1], m->body_pos[3 * b + 2]) - com_B;
    Eigen::Quaterniond q(m->body_iquat[4 * b], m->body_iquat[4 * b + 1], m->body_iquat[4 * b + 2], m->body_iquat[4 * b + 3]);
    const Mat3 Ri = q.toRotationMatrix();
    const Vec3 I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    frames[f]->J_F = Ri * I.asDiagonal() * Ri.transpose();
    for (int k = 0; k < 3; ++k) {
      const int s = v.rotor_ids[3 * f + k].site;
      frames[f]->r_rotor_F[k] = control::Vec2(m->site_pos[3 * s], m->site_pos[3 * s + 1]);
    }
    frames[f]->spin = v.rotors[3 * f].spin;
  }
  double C_L = 0.0, kappa = 0.0;
  for (const RotorParams& r : v.rotors) {
    C_L += r.C_L / 6.0;
    kappa += r.kappa_m / 6.0;
  }
  p.C_L = C_L;
  p.kappa_m = kappa;
  p.omega_max_rad_s = v.rotors[0].omega_max_rad_s;
  p.rotor_inertia_kgm2 = v.rotor_inertia_kgm2;
  p.tilt_limit_rad = m->jnt_range[2 * v.top.roll_joint + 1];
  return p;
}

}  // namespace dualhex::plugin
