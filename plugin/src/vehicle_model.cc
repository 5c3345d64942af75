#include "dualhex/plugin/vehicle_model.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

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

int find(const mjModel* m, int type, const std::string& name) { return mj_name2id(m, type, name.c_str()); }

bool read_frame(const mjModel* m, Checker& c, const std::string& prefix, int fuselage, FrameIds& f) {
  const std::string body = prefix + "_frame";
  f.body = find(m, mjOBJ_BODY, body);
  if (f.body < 0) return c.fail("body '" + body + "' not found: the plugin needs bodies fuselage, top_frame, bottom_frame");
  if (m->body_parentid[f.body] != fuselage) return c.fail("body '" + body + "' must be a child of body 'fuselage'");
  const std::string jn[2] = {prefix + "_roll", prefix + "_pitch"};
  const Vec3 axes[2] = {Vec3::UnitX(), Vec3::UnitY()};
  int* ids[2] = {&f.roll_joint, &f.pitch_joint};
  if (m->body_jntnum[f.body] != 2)
    return c.fail("body '" + body + "' must have exactly two hinges, " + jn[0] + " then " + jn[1] + " (paper eq. 1)");
  for (int k = 0; k < 2; ++k) {
    const int j = find(m, mjOBJ_JOINT, jn[k]);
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

bool read_rotor(const mjModel* m, Checker& c, int index, const VehicleModel& v, RotorIds& r) {
  const std::string name = "rotor" + std::to_string(index + 1);
  const std::string where = "actuator '" + name + "'";
  r.actuator = find(m, mjOBJ_ACTUATOR, name);
  if (r.actuator < 0) return c.fail(where + " not found: the plugin needs actuators rotor1..rotor6");
  r.site = find(m, mjOBJ_SITE, name);
  if (r.site < 0) return c.fail("site '" + name + "' not found: the plugin needs rotor sites rotor1..rotor6");
  const int a = r.actuator;
  if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_trnid[2 * a] != r.site)
    return c.fail(where + ": site must be \"" + name + "\"");
  const int frame_body = v.frame(VehicleModel::frame_of_rotor(index)).body;
  if (m->site_bodyid[r.site] != frame_body)
    return c.fail("site '" + name + "' must be in body '" + std::string(index < 3 ? "top_frame" : "bottom_frame") + "'");
  if (m->actuator_dyntype[a] != mjDYN_USER) return c.fail(where + ": dyntype must be \"user\" (rotor speed as activation)");
  if (m->actuator_gaintype[a] != mjGAIN_USER) return c.fail(where + ": gaintype must be \"user\" (thrust C_L w^2)");
  if (m->actuator_biastype[a] != mjBIAS_NONE) return c.fail(where + ": biastype must be \"none\"");
  // MuJoCo 2.2.2 keeps the activations of stateful actuators, which come last, in order.
  r.act_adr = a - (m->nu - m->na);
  if (r.act_adr < 0 || r.act_adr >= m->na) return c.fail(where + ": needs one activation (the rotor speed)");
  const double* dyn = m->actuator_dynprm + mjNDYN * a;
  const double* gear = m->actuator_gear + 6 * a;
  if (!c.require(dyn[0] > 0.0 && dyn[0] <= 1.0, where, "dynprm[0] (spin-up time constant, s)", dyn[0], "(0, 1]")) return false;
  if (!c.require(dyn[1] > 0.0 && dyn[1] <= 1.0, where, "dynprm[1] (spin-down time constant, s)", dyn[1], "(0, 1]")) return false;
  if (!c.require(dyn[2] >= 0.0 && dyn[2] <= 1.0, where, "dynprm[2] (closed-loop ESC time constant, s; 0 = open loop)", dyn[2], "[0, 1]")) return false;
  const double C_L = m->actuator_gainprm[mjNGAIN * a];
  if (!c.require(C_L > 0.0 && C_L <= 1e-3, where, "gainprm[0] (C_L, N s^2)", C_L, "(0, 1e-3]")) return false;
  if (std::fabs(gear[0]) + std::fabs(gear[1]) + std::fabs(gear[3]) + std::fabs(gear[4]) != 0.0 || gear[2] != 1.0)
    return c.fail(where + ": gear must be \"0 0 1 0 0 kappa\" (thrust along the rotor site's z axis)");
  const double want_sign = index < 3 ? -1.0 : 1.0;  // top CCW: reaction -C_T w^2; bottom CW: +C_T w^2
  if (!c.require(gear[5] * want_sign > 0.0 && std::fabs(gear[5]) <= 1.0, where, "gear[5] (signed kappa = C_T/C_L, m)",
                 gear[5], index < 3 ? "[-1, 0) for top rotors (counter-clockwise)" : "(0, 1] for bottom rotors (clockwise)"))
    return false;
  if (!m->actuator_actlimited[a] || m->actuator_actrange[2 * a] != 0.0)
    return c.fail(where + ": actlimited must be \"true\" with actrange=\"0 w_max\" (rotor speed, rad/s)");
  const double w_max = m->actuator_actrange[2 * a + 1];
  if (!c.require(w_max > 0.0 && w_max <= 1e5, where, "actrange[1] (w_max, rad/s)", w_max, "(0, 1e5]")) return false;
  if (!m->actuator_ctrllimited[a] || m->actuator_ctrlrange[2 * a] != 0.0 || m->actuator_ctrlrange[2 * a + 1] != 1.0)
    return c.fail(where + ": ctrllimited must be \"true\" with ctrlrange=\"0 1\" (normalised ESC command)");
  return true;
}

bool read_numeric(const mjModel* m, Checker& c, const char* name, double lo, double hi, const std::string& unit,
                  double* value) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0) return true;  // optional: keep the default
  if (m->numeric_size[id] != 1)
    return c.fail(std::string("custom numeric '") + name + "': size must be 1, got " + std::to_string(m->numeric_size[id]));
  const double x = m->numeric_data[m->numeric_adr[id]];
  if (!c.require(std::isfinite(x) && x >= lo && x <= hi, std::string("custom numeric '") + name + "'", "data (" + unit + ")",
                 x, "[" + fmt(lo) + ", " + fmt(hi) + "]"))
    return false;
  *value = x;
  return true;
}

}  // namespace

RotorParams rotor_params_from_model(const mjModel* m, const RotorIds& ids) {
  const int a = ids.actuator;
  RotorParams p;
  const double* dyn = m->actuator_dynprm + mjNDYN * a;
  p.tau_up_s = dyn[0];
  p.tau_down_s = dyn[1];
  p.tau_closed_loop_s = dyn[2];
  p.C_L = m->actuator_gainprm[mjNGAIN * a];
  const double g5 = m->actuator_gear[6 * a + 5];
  p.kappa_m = std::fabs(g5);
  p.spin = g5 < 0.0 ? 1.0 : -1.0;  // reaction opposes the spin
  p.omega_max_rad_s = m->actuator_actrange[2 * a + 1];
  return p;
}

bool read_vehicle_model(const mjModel* m, int userdata_needed, VehicleModel* out, std::string* error) {
  Checker c{error};
  VehicleModel v;
  v.fuselage_body = find(m, mjOBJ_BODY, "fuselage");
  if (v.fuselage_body < 0) return c.fail("body 'fuselage' not found: the plugin needs bodies fuselage, top_frame, bottom_frame");
  const int root = m->body_jntadr[v.fuselage_body];
  if (m->body_jntnum[v.fuselage_body] != 1 || m->jnt_type[root] != mjJNT_FREE)
    return c.fail("body 'fuselage' must have exactly one joint, a freejoint");
  v.root_qpos = m->jnt_qposadr[root];
  v.root_dof = m->jnt_dofadr[root];
  if (!read_frame(m, c, "top", v.fuselage_body, v.top)) return false;
  if (!read_frame(m, c, "bottom", v.fuselage_body, v.bottom)) return false;
  for (int i = 0; i < 6; ++i) {
    if (!read_rotor(m, c, i, v, v.rotor_ids[i])) return false;
    v.rotors[i] = rotor_params_from_model(m, v.rotor_ids[i]);
  }
  double gyro = 1.0;
  if (!read_numeric(m, c, "dualhex_rotor_inertia", 0.0, 1e-3, "kg m^2", &v.rotor_inertia_kgm2)) return false;
  if (!read_numeric(m, c, "dualhex_gyroscopic", 0.0, 1.0, "0 or 1", &gyro)) return false;
  if (gyro != 0.0 && gyro != 1.0) return c.fail("custom numeric 'dualhex_gyroscopic': data must be 0 or 1");
  v.gyroscopic = gyro == 1.0;
  const int ref_body = find(m, mjOBJ_BODY, "reference");
  v.mocap_reference = ref_body >= 0 ? m->body_mocapid[ref_body] : -1;
  v.userdata_needed = userdata_needed;
  if (m->nuserdata < userdata_needed)
    return c.fail("size nuserdata = " + std::to_string(m->nuserdata) + " is too small; allowed: >= " +
                  std::to_string(userdata_needed) + " (write <size nuserdata=\"" + std::to_string(userdata_needed) +
                  "\"/>: the controller state lives in mjData)");
  *out = v;
  return true;
}

control::VehicleParams controller_params_from_model(const mjModel* m, const VehicleModel& v) {
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);  // qpos0: zero tilt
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
  mj_deleteData(d);
  return p;
}

}  // namespace dualhex::plugin
