#include "dualhex/plugin/rotor_set.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <Eigen/Geometry>

#include "dualhex/physics/propulsion_data.h"
#include "dualhex/plugin/instance_names.h"

namespace dualhex::plugin {
namespace {
using Vec3 = Eigen::Vector3d;

bool fail(std::string* error, const std::string& what) {
  *error = what;
  return false;
}

// The battery's terminal voltage is set by the power every ESC draws, and each ESC's draw by
// that voltage (its duty bound and the battery-side current). Three fixed-point passes from
// the open-circuit voltage settle it to rounding: each pass shrinks the error by about
// R_b P / v^2 (< 2 % at full power for this pack).
constexpr int kBatteryPasses = 3;
}  // namespace

RotorRunState default_rotor_run_state() {
  RotorRunState s;
  for (int i = 0; i < kMaxRotors; ++i) {
    s.thrust_scale[i] = 1.0;
    s.motor_tau_scale[i] = 1.0;
    s.inertia_scale[i] = 1.0;
    s.fault_time_s[i] = kNeverS;
    s.fault_thrust_scale[i] = 1.0;
    s.fault_kind[i] = static_cast<double>(RotorFaultKind::kThrust);
  }
  return s;
}

RotorConfig default_rotor_config() {
  const physics::PropulsionDataSet& data = physics::propulsion_data();
  RotorConfig c;
  RotorParams& p = c.nominal;
  p.C_L = data.C_L();
  p.kappa_m = data.kappa_m();
  p.omega_max_rad_s = data.omega_max_rad_s();
  p.motor = data.motor;
  p.motor.current_limit_A = data.esc_current_limit_A;
  p.tau_esc_s = 0.006;  // DESIGN.md: the speed loop the frame control needs against the gyroscopic coupling
  p.inertia_kgm2 = data.rotor_inertia_kgm2();
  p.prop_inertia_kgm2 = data.prop_inertia_kgm2;
  p.active_braking = data.esc_active_braking;
  c.battery = data.battery;
  c.motor_pole_pairs = data.motor_pole_pairs;
  return c;
}

bool read_rotor_config(ConfigReader& c, RotorConfig* out) {
  RotorParams& p = out->nominal;
  physics::MotorConstants& mc = p.motor;
  physics::BatteryConstants& b = out->battery;
  c.number("thrust_coefficient", 0.0, 1e-3, "N s^2", &p.C_L, true);
  c.number("omega_max", 0.0, 1e5, "rad/s", &p.omega_max_rad_s, true);
  c.number("tau_esc", 0.0, 1.0, "s (0: open loop, duty = command)", &p.tau_esc_s);
  c.number("rotor_inertia", 0.0, 1e-3, "kg m^2", &p.inertia_kgm2, true);
  c.number("prop_inertia", 0.0, 1e-3, "kg m^2", &p.prop_inertia_kgm2);
  c.number("motor_kv", 0.0, 1e5, "rpm/V", &mc.kv_rpm_per_V, true);
  c.number("motor_resistance", 0.0, 10.0, "ohm", &mc.resistance_ohm, true);
  c.number("motor_no_load_current", 0.0, 100.0, "A", &mc.no_load_current_A);
  c.number("motor_no_load_voltage", 0.0, 100.0, "V", &mc.no_load_voltage_V, true);
  c.number("current_limit", 0.0, 1000.0, "A", &mc.current_limit_A, true);
  double pole_pairs = out->motor_pole_pairs;
  c.whole_number("motor_pole_pairs", 1.0, 50.0, "", &pole_pairs);
  out->motor_pole_pairs = static_cast<int>(pole_pairs);
  c.boolean("active_braking", &p.active_braking);
  c.number("command_latency", 0.0, 1.0, "s", &out->command_latency_s);
  c.number("telemetry_latency", 0.0, 1.0, "s", &out->telemetry_latency_s);
  c.number("telemetry_jitter", 0.0, 1000.0, "us", &out->telemetry_jitter_us);
  double cells = b.cells;
  c.whole_number("battery_cells", 1.0, 24.0, "", &cells);
  b.cells = static_cast<int>(cells);
  c.number("battery_capacity", 0.0, 1000.0, "Ah", &b.capacity_Ah, true);
  c.number("battery_resistance", 0.0, 10.0, "ohm", &b.resistance_ohm);
  c.numbers("battery_cell_ocv", 11, 0.0, 10.0, "V", b.cell_ocv_V.data(), true);
  c.number("battery_soc", 0.0, 1.0, "", &out->battery_initial_soc);
  c.boolean("gyroscopic", &out->gyroscopic);
  c.numbers("thrust_scale", kMaxRotors, 0.0, 10.0, "", out->run.thrust_scale, true);
  c.numbers("motor_tau_scale", kMaxRotors, 0.0, 10.0, "", out->run.motor_tau_scale, true);
  if (!c.ok()) return false;
  if (p.prop_inertia_kgm2 >= p.inertia_kgm2)
    return c.reject("prop_inertia", "[0, rotor_inertia) kg m^2 (the prop is part of the rotor)");
  for (int k = 0; k < 10; ++k)
    if (b.cell_ocv_V[k + 1] < b.cell_ocv_V[k])
      return c.reject("battery_cell_ocv", "11 voltages (soc 0, 0.1, ..., 1), each >= the one before");
  return true;
}

bool RotorSet::bind(const mjModel* m, int instance, const RotorConfig& config, int count, std::string* error) {
  config_ = config;
  n_ = 0;
  const double dt = m->opt.timestep;
  command_delay_ = static_cast<int>(std::lround(config.command_latency_s / dt));
  telemetry_delay_ = static_cast<int>(std::lround(config.telemetry_latency_s / dt));
  if (command_delay_ > kMaxDelaySteps || telemetry_delay_ > kMaxDelaySteps)
    return fail(error, "config keys 'command_latency' = " + std::to_string(config.command_latency_s) +
                           " s, 'telemetry_latency' = " + std::to_string(config.telemetry_latency_s) +
                           " s: allowed: up to " + std::to_string(kMaxDelaySteps) + " physics steps (" +
                           std::to_string(kMaxDelaySteps * dt) + " s at this timestep)");
  int owned = 0;
  for (int a = 0; a < m->nu; ++a) owned += m->actuator_plugin[a] == instance;
  const int want = count > 0 ? count : owned;
  if (want < 1 || want > kMaxRotors)
    return fail(error, "the instance drives " + std::to_string(owned) + " actuators; allowed: 1 to " +
                           std::to_string(kMaxRotors) + " (<actuator><plugin instance=...> named rotor1..rotorN)");
  const std::string prefix = instance_prefix(m, instance);  // the vehicle's attach prefix
  for (int i = 0; i < want; ++i) {
    const std::string rotor = "rotor" + std::to_string(i + 1);
    const std::string name = prefix + rotor;
    const std::string where = "actuator '" + name + "'";
    const int a = find_in_instance(m, instance, mjOBJ_ACTUATOR, rotor.c_str());
    if (a < 0)
      return fail(error, where + " not found: the plugin needs actuators " + prefix + "rotor1.." + prefix + "rotor" +
                             std::to_string(want));
    if (m->actuator_plugin[a] != instance)
      return fail(error, where + " must be <actuator><plugin instance=\"" + plugin_instance_name(m, instance) + "\">");
    RotorIds& r = ids_[i];
    r.actuator = a;
    r.site = find_in_instance(m, instance, mjOBJ_SITE, rotor.c_str());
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

RotorCondition RotorSet::condition(int i, const RotorRunState& run, double t) const {
  RotorCondition c;
  c.thrust_scale = run.thrust_scale[i];
  c.inertia_scale = run.inertia_scale[i];
  if (t >= run.fault_time_s[i]) {
    switch (static_cast<RotorFaultKind>(static_cast<int>(run.fault_kind[i]))) {
      case RotorFaultKind::kThrust: c.thrust_scale *= run.fault_thrust_scale[i]; break;
      case RotorFaultKind::kPropLoss: c.thrust_scale = 0.0; c.prop_lost = true; break;
      case RotorFaultKind::kStall: c.stalled = true; break;
    }
  }
  return c;
}

DelayLines delay_lines(const mjModel* m, int instance) {
  // The same rule as bind (lround of latency / timestep), from the raw config strings: a bad
  // value is init's to report, so here it falls back to the default.
  const RotorConfig defaults = default_rotor_config();
  auto seconds = [&](const char* key, double fallback) {
    const char* text = mj_getPluginConfig(m, instance, key);
    if (!text || !*text) return fallback;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    return end != text && std::isfinite(v) && v >= 0.0 ? v : fallback;
  };
  const double dt = m->opt.timestep > 0.0 ? m->opt.timestep : 0.002;
  const auto steps = [&](double s) {
    return static_cast<int>(std::clamp(std::lround(s / dt), 0L, static_cast<long>(kMaxDelaySteps)));
  };
  DelayLines rows;
  rows.command_rows = std::max(steps(seconds("command_latency", defaults.command_latency_s)), 1);
  rows.telemetry_rows = steps(seconds("telemetry_latency", defaults.telemetry_latency_s)) + 1;
  return rows;
}

PropulsionState load_propulsion(const mjtNum* core, const mjtNum* lines, const DelayLines& rows) {
  PropulsionState ps{};
  std::memcpy(static_cast<void*>(&ps), core, kPropulsionCoreDoubles * sizeof(double));
  std::memcpy(&ps.command_history[0][0], lines, rows.command_rows * kMaxRotors * sizeof(double));
  std::memcpy(&ps.telemetry_history[0][0], lines + rows.command_rows * kMaxRotors,
              rows.telemetry_rows * kMaxRotors * sizeof(double));
  return ps;
}

void store_propulsion(const PropulsionState& ps, const DelayLines& rows, mjtNum* core, mjtNum* lines) {
  std::memcpy(core, &ps, kPropulsionCoreDoubles * sizeof(double));
  std::memcpy(lines, &ps.command_history[0][0], rows.command_rows * kMaxRotors * sizeof(double));
  std::memcpy(lines + rows.command_rows * kMaxRotors, &ps.telemetry_history[0][0],
              rows.telemetry_rows * kMaxRotors * sizeof(double));
}

PropulsionNow free_air_propulsion_now() {
  PropulsionNow now{};
  for (int i = 0; i < kMaxRotors; ++i) now.aero_thrust_factor[i] = now.aero_torque_factor[i] = 1.0;
  return now;
}

void RotorSet::reset(PropulsionState* ps) const {
  *ps = PropulsionState{};
  ps->battery_soc = config_.battery_initial_soc;
  rng_seed(ps->telemetry_rng, static_cast<std::uint64_t>(config_.telemetry_seed) ^ 0x7e1e3e7ULL);
}

PropulsionState RotorSet::primed(const mjData* d, const RotorRunState& run, const PropulsionState& ps) const {
  if (ps.primed != 0.0) return ps;
  PropulsionState out = ps;
  // A rotor at rest keeps the reset's zeros (an idle ESC); a spinning one its steady state.
  for (int i = 0; i < n_; ++i)
    if (speed(d, i) > 0.0) hold_values(d, i, speed(d, i), run, &out);
  out.primed = 1.0;
  return out;
}

void RotorSet::hold_speed(mjData* d, int i, double w, const RotorRunState& run, PropulsionState* ps) const {
  d->act[ids_[i].act_adr] = w;
  hold_values(d, i, w, run, ps);
  ps->primed = 1.0;
}

void RotorSet::hold_values(const mjData* d, int i, double w, const RotorRunState& run, PropulsionState* ps) const {
  ps->esc_integral_A[i] = esc_integral_steady(params_[i], condition(i, run, d->time), w);
  const double u = dshot_command(w / params_[i].omega_max_rad_s);
  for (int k = 0; k < kMaxDelaySteps; ++k) ps->command_history[k][i] = u;
  for (int k = 0; k <= kMaxDelaySteps; ++k)
    ps->telemetry_history[k][i] = erpm_telemetry_rad_s(w, config_.motor_pole_pairs, 0.0);
}

void RotorSet::start_at_speed(mjData* d, double w, const RotorRunState& run, PropulsionState* ps) const {
  for (int i = 0; i < n_; ++i) hold_speed(d, i, w, run, ps);
}

void RotorSet::solve(const mjData* d, const double* u, const RotorRunState& run, const PropulsionState& state,
                     PropulsionNow* ps) const {
  RotorCondition cond[kMaxRotors];
  EscGains gain[kMaxRotors];
  double thrust[kMaxRotors];
  for (int i = 0; i < n_; ++i) {
    cond[i] = condition(i, run, d->time);
    gain[i] = gains(i, run);
    thrust[i] = static_thrust_N(d, i, run) * ps->aero_torque_factor[i];  // what the drag torque scales with
    ps->command[i] = dshot_command(u[i]);
    const double sent = command_delay_ == 0 ? ps->command[i] : state.command_history[command_delay_ - 1][i];
    ps->omega_ref_rad_s[i] = sent * params_[i].omega_max_rad_s;
    ps->speed_error_rad_s[i] = ps->omega_ref_rad_s[i] - speed(d, i);
  }
  double v_bat = physics::battery_open_circuit_V(config_.battery, state.battery_soc);
  double power = 0.0;
  RotorDrive drive[kMaxRotors];
  for (int pass = 0; pass < kBatteryPasses; ++pass) {
    power = 0.0;
    for (int i = 0; i < n_; ++i) {
      drive[i] = rotor_drive(params_[i], gain[i], cond[i], speed(d, i), ps->omega_ref_rad_s[i],
                             state.esc_integral_A[i], v_bat, thrust[i]);
      power += drive[i].voltage_V * drive[i].current_A;
    }
    if (pass + 1 < kBatteryPasses) v_bat = physics::battery_terminal_V(config_.battery, state.battery_soc, power);
  }
  // The drives are those of v_bat; report the battery at that voltage (its current is the
  // power the ESCs draw at it: the energy balance closes exactly).
  for (int i = 0; i < n_; ++i) {
    const RotorDrive& r = drive[i];
    ps->omega_dot_rad_s2[i] = r.omega_dot_rad_s2;
    ps->voltage_V[i] = r.voltage_V;
    ps->current_A[i] = r.current_A;
    ps->motor_torque_Nm[i] = r.motor_torque_Nm;
    ps->drag_torque_Nm[i] = r.drag_torque_Nm;
    ps->saturation[i] = r.saturation;
    ps->current_limited[i] = r.current_limited ? 1.0 : 0.0;
  }
  ps->battery_V = v_bat;
  ps->battery_power_W = power;
  ps->battery_current_A = v_bat > 0.0 ? power / v_bat : 0.0;
}

void RotorSet::act_dot(mjData* d, const PropulsionNow& ps) const {
  for (int i = 0; i < n_; ++i) d->act_dot[ids_[i].act_adr] = ps.omega_dot_rad_s2[i];
}

double RotorSet::static_thrust_N(const mjData* d, int i, const RotorRunState& run) const {
  const RotorCondition c = condition(i, run, d->time);
  return c.stalled ? 0.0 : rotor_thrust(params_[i], speed(d, i), c.thrust_scale);
}

double RotorSet::thrust_N(const mjData* d, int i, const RotorRunState& run, const PropulsionNow& ps) const {
  return static_thrust_N(d, i, run) * ps.aero_thrust_factor[i];
}

void RotorSet::thrust(mjData* d, const RotorRunState& run, const PropulsionNow& ps) const {
  for (int i = 0; i < n_; ++i) d->actuator_force[ids_[i].actuator] = thrust_N(d, i, run, ps);
}

void RotorSet::apply_reactions(const mjModel* m, mjData* d, const RotorRunState& run, const PropulsionNow& ps,
                               BodyWrenches* wrenches) const {
  if (!config_.gyroscopic) return;
  // Each rotor carries spin momentum h = spin I_r w z (z its axis). Turning it with its body
  // (w_b x h) and spinning it up (spin I_r dw/dt z) takes torques whose reactions act on that
  // body: tau = -w_b x h - spin I_r (dw/dt) z, with dw/dt as solved for this state. Summed
  // per body, applied at its centre of mass. A lost prop takes its share of I_r with it.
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
      const RotorParams& p = params_[j];
      const double I_r = rotor_inertia_kgm2(p, condition(j, run, d->time));
      const int s = ids_[j].site;
      const Vec3 z_W(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5], d->site_xmat[9 * s + 8]);
      torque_W += -w_W.cross(p.spin * I_r * speed(d, j) * z_W) - p.spin * I_r * ps.omega_dot_rad_s2[j] * z_W;
    }
    wrenches->add_torque(m, d, b, torque_W.data());
  }
}

void RotorSet::advance(const mjModel* m, mjData* d, const RotorRunState& run, const PropulsionNow& start,
                       PropulsionState* ps) const {
  const double dt = m->opt.timestep;
  // MuJoCo has integrated w; the ESC integrators and the battery step (Euler) with the values of
  // the step's first evaluation, the ones MuJoCo's Euler step used for w.
  for (int i = 0; i < n_; ++i) {
    ps->esc_integral_A[i] = esc_integral_next(params_[i], gains(i, run), static_cast<int>(start.saturation[i]),
                                              ps->esc_integral_A[i], start.speed_error_rad_s[i], dt);
  }
  const double I = start.battery_current_A;
  ps->battery_soc = std::clamp(ps->battery_soc - I * dt / (3600.0 * config_.battery.capacity_Ah), 0.0, 1.0);
  ps->battery_charge_used_C += I * dt;
  ps->battery_energy_J += start.battery_power_W * dt;
  // The delay lines move down one row (whole rows: the same values as a per-rotor copy, in one
  // memmove instead of 200 scalar copies).
  std::memmove(&ps->command_history[1][0], &ps->command_history[0][0],
               sizeof(ps->command_history[0]) * (kMaxDelaySteps - 1));
  std::memmove(&ps->telemetry_history[1][0], &ps->telemetry_history[0][0],
               sizeof(ps->telemetry_history[0]) * kMaxDelaySteps);
  for (int i = 0; i < n_; ++i) {
    ps->command_history[0][i] = start.command[i];
    double& w = d->act[ids_[i].act_adr];
    if (w < 0.0 || condition(i, run, d->time).stalled) w = 0.0;
    const double jitter = config_.telemetry_jitter_us * rng_normal(ps->telemetry_rng);  // drawn always: a fixed stream
    ps->telemetry_history[0][i] = erpm_telemetry_rad_s(w, config_.motor_pole_pairs, jitter);
  }
  ps->primed = 1.0;
}

void RotorSet::commands_before_actuation(const PropulsionState& ps, bool from_ctrl, double* u) const {
  if (!from_ctrl || command_delay_ != 0) return;
  for (int i = 0; i < n_; ++i) u[i] = ps.command_history[0][i];
}

void RotorSet::commands_from_ctrl(const mjModel* m, const mjData* d, double* u) const {
  // MuJoCo zeroes every control when one is bad (mj_fwdActuation, mjWARN_BADCTRL), and the
  // plugin reads d->ctrl itself, so it applies the same rule to the same numbers.
  for (int j = 0; j < m->nu; ++j)
    if (mju_isBad(d->ctrl[j])) {
      for (int i = 0; i < n_; ++i) u[i] = 0.0;
      return;
    }
  const bool clamp = !mjDISABLED(mjDSBL_CLAMPCTRL);
  for (int i = 0; i < n_; ++i) {
    const int a = ids_[i].actuator;
    double c = d->ctrl[ids_[i].ctrl_adr];
    if (clamp && m->actuator_ctrllimited[a]) c = std::clamp(c, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
    u[i] = c;
  }
}

}  // namespace dualhex::plugin
