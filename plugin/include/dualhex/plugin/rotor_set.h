// The rotors of one vehicle inside MuJoCo's step: the one implementation shared by the
// dual-frame vehicle (dualhex.vehicle) and the rigid comparison multirotors (dualhex.rigid).
//
// Each rotor is an actuator of the plugin instance, <actuator><plugin instance=...>, on a
// site whose z axis is the rotor axis, with actdim="1": its activation is the rotor speed
// w (rad/s). The rotors share one battery. Per evaluation of the step (engine_plugin.cc):
//   solve        every rotor's ESC, motor and the battery at this instant (rotor_model.h):
//                voltage, current, torque, dw/dt, battery voltage and current, into
//                PropulsionNow (derived, in the plugin object). In the actuator stage
//                (actuator_act_dot) for act_dot, after MuJoCo has clamped and checked ctrl;
//                also in the passive stage for the spin-up reaction (the same value whenever
//                the command comes from the state: internal mode, or any latency >= 1 step);
//   reactions    the gyroscopic -w_F x h and spin-up -spin I_r dw/dt z reactions of the
//                spinning rotors on the body that carries them, into qfrc_passive;
//   act_dot      dw/dt as solved;
//   thrust       actuator_force = C_L w^2 (times the rotor's condition), along the site z;
//                the gear "0 0 1 0 0 -/+kappa" turns the same force into the drag torque
//                -/+kappa f about the axis, so MuJoCo's qfrc_actuator holds the whole
//                rotor wrench (kappa = C_T/C_L is a transmission ratio: the gear is its place);
//   advance      once per step: the ESC integrators and the battery's charge with the
//                values of the step's first evaluation (so RK4's later stages do not leak
//                in), the command and telemetry delay lines; w kept >= 0 and at 0 for a
//                stalled rotor.
// Constants come from the instance's <config> (plugin/README.md, table of keys); the
// per-run values that may differ between two mjData of one model (imperfection scales,
// faults) live in RotorRunState, the evolving ones in PropulsionState, both in plugin_state.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/plugin/body_wrenches.h"
#include "dualhex/plugin/plugin_config.h"
#include "dualhex/plugin/rotor_model.h"
#include "dualhex/plugin/sensors.h"

namespace dualhex::plugin {

inline constexpr int kMaxRotors = 6;
inline constexpr int kMaxDelaySteps = 16;  // command and telemetry latency, whole physics steps

struct RotorIds {
  int actuator = -1;
  int site = -1;
  int body = -1;     // the body that carries the rotor (its site's body)
  int act_adr = -1;  // the rotor speed in d->act
  int ctrl_adr = -1; // the ESC command in d->ctrl (external mode)
};

enum class RotorFaultKind { kThrust = 0, kPropLoss = 1, kStall = 2 };

// Per-run rotor settings, stored in plugin_state (plain doubles).
struct RotorRunState {
  double thrust_scale[kMaxRotors];     // multiplies C_L (an imperfection)
  double motor_tau_scale[kMaxRotors];  // multiplies the ESC speed loop's time constant
  double inertia_scale[kMaxRotors];    // multiplies the rotor's inertia (an imperfection the ESC is not tuned for)
  double fault_time_s[kMaxRotors];     // from this time on the rotor has its fault
  double fault_thrust_scale[kMaxRotors];  // kThrust: thrust and drag scale (a damaged prop)
  double fault_kind[kMaxRotors];          // RotorFaultKind
};
constexpr int kRotorRunStateDoubles = sizeof(RotorRunState) / sizeof(double);
inline constexpr double kNeverS = 1e300;
RotorRunState default_rotor_run_state();

// The evolving propulsion state, stored in plugin_state (mjData): only what evolves.
// In plugin_state the delay lines keep only the rows the latencies use (DelayLines): the core
// (everything before command_history) is stored whole, then the used rows at the state's end.
struct PropulsionState {
  // 0 after a reset: the next evaluation takes each spinning rotor to have run at its speed in
  // d->act (ESC integrator and delay lines in its steady state, hold_speed), so that a keyframe
  // or a hand-set act starts without a transient; advance stores the primed values and sets 1.
  double primed;
  double esc_integral_A[kMaxRotors];
  double battery_soc;
  double battery_charge_used_C;   // integral of the battery current (for the energy balance)
  double battery_energy_J;        // integral of v_bat i_bat
  RngState telemetry_rng;
  double command_history[kMaxDelaySteps][kMaxRotors];        // DShot commands sent, [0] the last step's
  double telemetry_history[kMaxDelaySteps + 1][kMaxRotors];  // eRPM readings, [0] of the present speed
};
// The doubles of PropulsionState stored whole (all but the delay lines).
inline constexpr int kPropulsionCoreDoubles = static_cast<int>(offsetof(PropulsionState, command_history) / sizeof(double));

// The delay lines' rows in plugin_state: command_latency / timestep of them for the DShot
// commands (at least 1: with no latency the passive stage reads the last command sent), and
// telemetry_latency / timestep + 1 for the eRPM readings; 6 doubles a row (one per rotor slot).
struct DelayLines {
  int command_rows = 1, telemetry_rows = 2;
  int doubles() const { return kMaxRotors * (command_rows + telemetry_rows); }
};
// The rows instance `instance` of m needs at m->opt.timestep, from its config keys (defaults
// where absent). MuJoCo sizes plugin_state with it when it compiles (nstate); init checks that
// the timestep flown then still fits.
DelayLines delay_lines(const mjModel* m, int instance);
// A PropulsionState from plugin_state (core at `core`, delay-line rows at `lines`) and back.
PropulsionState load_propulsion(const mjtNum* core, const mjtNum* lines, const DelayLines& rows);
void store_propulsion(const PropulsionState& ps, const DelayLines& rows, mjtNum* core, mjtNum* lines);

// This instant's propulsion, derived from the state and the command (never stored in
// plugin_state: it lives in the plugin's per-mjData object, which mj_copyData copies).
struct PropulsionNow {
  // the air's factor on each rotor's thrust (1 in free air; vehicle_aero.h sets it before solve)
  double aero_thrust_factor[kMaxRotors];
  double aero_torque_factor[kMaxRotors];  // on the prop's drag torque (a slipstream changes it unlike the thrust)
  double command[kMaxRotors];         // the DShot command sent now (the controller's or ctrl)
  double omega_ref_rad_s[kMaxRotors]; // the speed the ESC follows now (after the latency)
  double speed_error_rad_s[kMaxRotors];
  double omega_dot_rad_s2[kMaxRotors];
  double voltage_V[kMaxRotors];
  double current_A[kMaxRotors];
  double motor_torque_Nm[kMaxRotors];
  double drag_torque_Nm[kMaxRotors];
  double saturation[kMaxRotors];
  double current_limited[kMaxRotors];
  double battery_V, battery_current_A, battery_power_W;
};
PropulsionNow free_air_propulsion_now();
constexpr int kPropulsionStateDoubles = sizeof(PropulsionState) / sizeof(double);

// The instance's rotor constants (config keys; defaults are propulsion_data.h's).
struct RotorConfig {
  RotorParams nominal;               // kappa and spin come from each gear
  bool gyroscopic = true;
  physics::BatteryConstants battery;
  double battery_initial_soc = 1.0;
  int motor_pole_pairs = 7;
  double command_latency_s = 0.001;  // one control period: measurement to command (DShot600 frame + ESC ~30 us on top)
  double telemetry_latency_s = 0.001;  // the reply is read at the next frame
  double telemetry_jitter_us = 0.5;  // RMS jitter of the measured electrical period
  double telemetry_seed = 1.0;
  // The per-run scales a fresh or reset mjData starts from (config keys thrust_scale,
  // motor_tau_scale: an imperfect vehicle declared in the MJCF); the runner may overwrite them.
  RotorRunState run = default_rotor_run_state();
};
RotorConfig default_rotor_config();
bool read_rotor_config(ConfigReader& config, RotorConfig* out);

class RotorSet {
 public:
  // Binds the actuators of plugin instance `instance`: they must be named rotor1..rotorN
  // (N = `count`, or 1..6 when count is 0), each on the site of the same name, with the
  // transmission and sizes the model needs. False and *error naming the actuator otherwise.
  bool bind(const mjModel* m, int instance, const RotorConfig& config, int count, std::string* error);

  int count() const { return n_; }
  const RotorIds& ids(int i) const { return ids_[i]; }
  const RotorParams& nominal(int i) const { return params_[i]; }  // before per-run scales
  const RotorConfig& config() const { return config_; }
  // Rotor i's condition at time t (imperfection and fault).
  RotorCondition condition(int i, const RotorRunState& run, double t_s) const;

  double speed(const mjData* d, int i) const { return d->act[ids_[i].act_adr]; }
  // The state of a fresh or reset mjData.
  void reset(PropulsionState* ps) const;
  // The state as the step uses it: ps, primed from d->act when a reset left it unprimed.
  PropulsionState primed(const mjData* d, const RotorRunState& run, const PropulsionState& ps) const;
  // Puts rotor i at speed w in its steady state (act, ESC integrator, command and telemetry
  // delay lines), as if it had run there for a while; start_at_speed does it for all.
  void hold_speed(mjData* d, int i, double omega_rad_s, const RotorRunState& run, PropulsionState* ps) const;
  void start_at_speed(mjData* d, double omega_rad_s, const RotorRunState& run, PropulsionState* ps) const;
  // ESCs, motors and battery at this instant for commands u[0..N-1] (the PASSIVE compute).
  // u: the newest command (the controller's or ctrl); the ESC follows it after the latency.
  void solve(const mjData* d, const double* u, const RotorRunState& run, const PropulsionState& ps,
             PropulsionNow* now) const;
  // Adds the gyroscopic and spin-up reactions to *wrenches (after solve; the caller applies them).
  void apply_reactions(const mjModel* m, mjData* d, const RotorRunState& run, const PropulsionNow& now,
                       BodyWrenches* wrenches) const;
  // dw/dt of every rotor into d->act_dot (as solved).
  void act_dot(mjData* d, const PropulsionNow& now) const;
  // Every rotor's thrust into d->actuator_force.
  void thrust(mjData* d, const RotorRunState& run, const PropulsionNow& now) const;
  // Rotor i's thrust at this instant: C_L w^2, its condition and the air's factor; static_thrust_N
  // without the air's factor (what sets its slipstream and, times the torque factor, its drag).
  double thrust_N(const mjData* d, int i, const RotorRunState& run, const PropulsionNow& now) const;
  double static_thrust_N(const mjData* d, int i, const RotorRunState& run) const;
  // After MuJoCo's integration: ESC integrators and battery with the values of the step's start
  // (`start`, the solve at the step's first evaluation), delay lines, speed bounds.
  void advance(const mjModel* m, mjData* d, const RotorRunState& run, const PropulsionNow& start,
               PropulsionState* ps) const;
  int command_delay_steps() const { return command_delay_; }
  // The delay-line rows these latencies use at this timestep.
  DelayLines delay_lines() const { return DelayLines{std::max(command_delay_, 1), telemetry_delay_ + 1}; }
  // The speed the flight controller reads for rotor i (eRPM telemetry after its latency).
  double telemetry_rad_s(const PropulsionState& ps, int i) const { return ps.telemetry_history[telemetry_delay_][i]; }
  // The commands the passive stage solves with, before MuJoCo's actuator stage (where a user may
  // still set ctrl: mj_step1, ctrl, mj_step2): `u` as given, except with ctrl and no latency,
  // when it is the command sent last step (a state): the spin-up reaction is then a step late.
  void commands_before_actuation(const PropulsionState& ps, bool from_ctrl, double* u) const;
  // External mode: the commands in d->ctrl as MuJoCo's actuator stage takes them: clamped to
  // ctrlrange (unless mjDSBL_CLAMPCTRL), and all zero when any control of the model is NaN or
  // infinite (MuJoCo's mjWARN_BADCTRL rule for its own actuators).
  void commands_from_ctrl(const mjModel* m, const mjData* d, double* u) const;

 private:
  // Rotor i's ESC integrator and delay lines as if it had run at speed w (act untouched).
  void hold_values(const mjData* d, int i, double omega_rad_s, const RotorRunState& run, PropulsionState* ps) const;
  EscGains gains(int i, const RotorRunState& run) const { return esc_gains(params_[i], run.motor_tau_scale[i]); }
  int n_ = 0;
  std::array<RotorIds, kMaxRotors> ids_{};
  std::array<RotorParams, kMaxRotors> params_{};
  RotorConfig config_;
  int command_delay_ = 0, telemetry_delay_ = 1;  // in steps
};

}  // namespace dualhex::plugin
