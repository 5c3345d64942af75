#include "dualhex/plugin/rotor_set.h"

#include <cmath>

#include <Eigen/Geometry>

namespace dualhex::plugin {
namespace {
using Vec3 = Eigen::Vector3d;

bool fail(std::string* error, const std::string& what) {
  *error = what;
  return false;
}
}  // namespace

RotorRunState default_rotor_run_state() {
  RotorRunState s;
  for (int i = 0; i < kMaxRotors; ++i) {
    s.thrust_scale[i] = 1.0;
    s.motor_tau_scale[i] = 1.0;
    s.fault_time_s[i] = kNeverS;
    s.fault_thrust_scale[i] = 1.0;
  }
  return s;
}

bool read_rotor_config(ConfigReader& c, RotorConfig* out) {
  RotorParams& p = out->nominal;
  c.number("thrust_coefficient", 0.0, 1e-3, "N s^2", &p.C_L, true);
  c.number("omega_max", 0.0, 1e5, "rad/s", &p.omega_max_rad_s, true);
  c.number("tau_up", 0.0, 1.0, "s", &p.tau_up_s, true);
  c.number("tau_down", 0.0, 1.0, "s", &p.tau_down_s, true);
  c.number("tau_esc", 0.0, 1.0, "s (0: open loop)", &p.tau_closed_loop_s);
  c.number("rotor_inertia", 0.0, 1e-3, "kg m^2", &out->rotor_inertia_kgm2);
  c.boolean("gyroscopic", &out->gyroscopic);
  c.numbers("thrust_scale", kMaxRotors, 0.0, 10.0, "", out->run.thrust_scale, true);
  c.numbers("motor_tau_scale", kMaxRotors, 0.0, 10.0, "", out->run.motor_tau_scale, true);
  return c.ok();
}

bool RotorSet::bind(const mjModel* m, int instance, const RotorConfig& config, int count, std::string* error) {
  config_ = config;
  n_ = 0;
  int owned = 0;
  for (int a = 0; a < m->nu; ++a) owned += m->actuator_plugin[a] == instance;
  const int want = count > 0 ? count : owned;
  if (want < 1 || want > kMaxRotors)
    return fail(error, "the instance drives " + std::to_string(owned) + " actuators; allowed: 1 to " +
                           std::to_string(kMaxRotors) + " (<actuator><plugin instance=...> named rotor1..rotorN)");
  for (int i = 0; i < want; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    const std::string where = "actuator '" + name + "'";
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0) return fail(error, where + " not found: the plugin needs actuators rotor1..rotor" + std::to_string(want));
    if (m->actuator_plugin[a] != instance)
      return fail(error, where + " must be <actuator><plugin instance=\"" + plugin_instance_name(m, instance) + "\">");
    RotorIds& r = ids_[i];
    r.actuator = a;
    r.site = mj_name2id(m, mjOBJ_SITE, name.c_str());
    if (r.site < 0) return fail(error, "site '" + name + "' not found: each rotor actuator acts at the site of its name");
    if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_trnid[2 * a] != r.site)
      return fail(error, where + ": site must be \"" + name + "\"");
    r.body = m->site_bodyid[r.site];
    if (m->actuator_actnum[a] != 1 || m->actuator_dyntype[a] != mjDYN_NONE)
      return fail(error, where + ": needs actdim=\"1\" (the rotor speed) and no dyntype");
    r.act_adr = m->actuator_actadr[a];
    r.ctrl_adr = a;  // one control per plugin actuator (ctrlnum 1)
    if (!m->actuator_ctrllimited[a] || m->actuator_ctrlrange[2 * a] != 0.0 || m->actuator_ctrlrange[2 * a + 1] != 1.0)
      return fail(error, where + ": ctrllimited must be \"true\" with ctrlrange=\"0 1\" (normalised ESC command)");
    const double* gear = m->actuator_gear + 6 * a;
    if (std::fabs(gear[0]) + std::fabs(gear[1]) + std::fabs(gear[3]) + std::fabs(gear[4]) != 0.0 || gear[2] != 1.0)
      return fail(error, where + ": gear must be \"0 0 1 0 0 -/+kappa\" (thrust along the rotor site's z axis)");
    if (!(gear[5] != 0.0 && std::fabs(gear[5]) <= 1.0))
      return fail(error, where + ": gear[5] (signed kappa = C_T/C_L, m) = " + std::to_string(gear[5]) +
                             " is out of range; allowed: [-1, 0) counter-clockwise, (0, 1] clockwise");
    RotorParams p = config.nominal;
    p.kappa_m = std::fabs(gear[5]);
    p.spin = gear[5] < 0.0 ? 1.0 : -1.0;  // the reaction opposes the spin: CCW (+1) rotors get -kappa
    params_[i] = p;
  }
  if (count == 0 && want != owned)
    return fail(error, "the instance drives " + std::to_string(owned) + " actuators but only rotor1..rotor" +
                           std::to_string(want) + " are rotors");
  n_ = want;
  return true;
}

RotorParams RotorSet::effective(int i, const RotorRunState& run) const {
  RotorParams p = params_[i];
  p.C_L *= run.thrust_scale[i];
  const double s = run.motor_tau_scale[i];
  p.tau_up_s *= s;
  p.tau_down_s *= s;
  p.tau_closed_loop_s *= s;
  return p;
}

void RotorSet::act_dot(mjData* d, const double* u, const RotorRunState& run) const {
  for (int i = 0; i < n_; ++i)
    d->act_dot[ids_[i].act_adr] = rotor_acceleration(effective(i, run), speed(d, i), u[i]);
}

void RotorSet::thrust(mjData* d, const RotorRunState& run) const {
  for (int i = 0; i < n_; ++i) {
    const double fault = d->time >= run.fault_time_s[i] ? run.fault_thrust_scale[i] : 1.0;
    d->actuator_force[ids_[i].actuator] = fault * rotor_thrust(effective(i, run), speed(d, i));
  }
}

void RotorSet::apply_reactions(const mjModel* m, mjData* d, const double* u, const RotorRunState& run) const {
  if (!config_.gyroscopic || config_.rotor_inertia_kgm2 == 0.0) return;
  // Each rotor carries spin momentum h = spin I_r w z (z its axis). Turning it with its body
  // (w_b x h) and spinning it up (spin I_r dw/dt z) takes torques whose reactions act on that
  // body: tau = -w_b x h - spin I_r (dw/dt) z, with dw/dt the motor model at this command,
  // the value act_dot writes for this state. Summed per body, applied at its centre of mass.
  const double I_r = config_.rotor_inertia_kgm2;
  int done[kMaxRotors];
  int ndone = 0;
  for (int i = 0; i < n_; ++i) {
    const int b = ids_[i].body;
    bool seen = false;
    for (int k = 0; k < ndone; ++k) seen |= done[k] == b;
    if (seen) continue;
    done[ndone++] = b;
    const Vec3 w_W(d->cvel[6 * b], d->cvel[6 * b + 1], d->cvel[6 * b + 2]);  // angular part, world axes
    Vec3 torque_W = Vec3::Zero();
    for (int j = i; j < n_; ++j) {
      if (ids_[j].body != b) continue;
      const int s = ids_[j].site;
      const Vec3 z_W(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5], d->site_xmat[9 * s + 8]);
      const RotorParams p = effective(j, run);
      const double w = speed(d, j);
      torque_W += -w_W.cross(p.spin * I_r * w * z_W) - p.spin * I_r * rotor_acceleration(p, w, u[j]) * z_W;
    }
    mjtNum force[3] = {0, 0, 0};
    mjtNum torque[3] = {torque_W.x(), torque_W.y(), torque_W.z()};
    mj_applyFT(m, d, force, torque, d->xipos + 3 * b, b, d->qfrc_passive);
  }
}

void RotorSet::clamp_speeds(mjData* d) const {
  for (int i = 0; i < n_; ++i) {
    double& w = d->act[ids_[i].act_adr];
    w = std::fmin(std::fmax(w, 0.0), params_[i].omega_max_rad_s);
  }
}

void RotorSet::commands_from_ctrl(const mjData* d, double* u) const {
  for (int i = 0; i < n_; ++i) u[i] = d->ctrl[ids_[i].ctrl_adr];
}

}  // namespace dualhex::plugin
