// The rotors of one vehicle inside MuJoCo's step: the one implementation shared by the
// dual-frame vehicle (dualhex.vehicle) and the rigid comparison multirotors (dualhex.rigid).
//
// Each rotor is an actuator of the plugin instance, <actuator><plugin instance=...>, on a
// site whose z axis is the rotor axis, with actdim="1": its activation is the rotor speed
// w (rad/s). Per step:
//   act_dot      dw/dt from the motor and ESC model (rotor_model.h) at command u;
//   thrust       actuator_force = C_L w^2 (times a fault's thrust scale), along the site z;
//                the gear "0 0 1 0 0 -/+kappa" turns the same force into the drag torque
//                -/+kappa f about the axis, so MuJoCo's qfrc_actuator holds the whole
//                rotor wrench (kappa = C_T/C_L is a transmission ratio: the gear is its place);
//   reactions    the gyroscopic -w_F x h and spin-up -spin I_r dw/dt z reactions of the
//                spinning rotors on the body that carries them, into qfrc_passive;
//   clamp        w to [0, w_max] after integration (actrange does not clamp plugin states).
// Constants come from the instance's <config> (plugin/README.md, table of keys); the
// per-run values that may differ between two mjData of one model (imperfection scales,
// faults) live in RotorRunState, inside mjData::plugin_state.
#pragma once

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/plugin/plugin_config.h"
#include "dualhex/plugin/rotor_model.h"

namespace dualhex::plugin {

inline constexpr int kMaxRotors = 6;

struct RotorIds {
  int actuator = -1;
  int site = -1;
  int body = -1;     // the body that carries the rotor (its site's body)
  int act_adr = -1;  // the rotor speed in d->act
  int ctrl_adr = -1; // the ESC command in d->ctrl (external mode)
};

// Per-run rotor settings, stored in plugin_state (plain doubles).
struct RotorRunState {
  double thrust_scale[kMaxRotors];     // multiplies C_L (an imperfection)
  double motor_tau_scale[kMaxRotors];  // multiplies every motor and ESC time constant
  double fault_time_s[kMaxRotors];     // from this time on the rotor makes fault_thrust_scale of its thrust
  double fault_thrust_scale[kMaxRotors];
};
constexpr int kRotorRunStateDoubles = sizeof(RotorRunState) / sizeof(double);
inline constexpr double kNeverS = 1e300;
RotorRunState default_rotor_run_state();

// The instance's rotor constants (config keys; defaults are models/README.md's 4-inch rotor).
struct RotorConfig {
  RotorParams nominal;               // C_L, tau_up, tau_down, tau_esc, w_max (kappa and spin from each gear)
  double rotor_inertia_kgm2 = 4e-6;
  bool gyroscopic = true;
  // The per-run scales a fresh or reset mjData starts from (config keys thrust_scale,
  // motor_tau_scale: an imperfect vehicle declared in the MJCF); the runner may overwrite them.
  RotorRunState run = default_rotor_run_state();
};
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
  // The parameters of rotor i in this run (time constants scaled; C_L scaled).
  RotorParams effective(int i, const RotorRunState& run) const;

  double speed(const mjData* d, int i) const { return d->act[ids_[i].act_adr]; }
  // Writes dw/dt of every rotor into d->act_dot for commands u[0..N-1].
  void act_dot(mjData* d, const double* u, const RotorRunState& run) const;
  // Writes every rotor's thrust into d->actuator_force.
  void thrust(mjData* d, const RotorRunState& run) const;
  // Adds the gyroscopic and spin-up reactions to d->qfrc_passive (needs the velocity stage).
  void apply_reactions(const mjModel* m, mjData* d, const double* u, const RotorRunState& run) const;
  // Clamps every speed to [0, w_max].
  void clamp_speeds(mjData* d) const;
  // External mode: the commands in d->ctrl.
  void commands_from_ctrl(const mjData* d, double* u) const;

 private:
  int n_ = 0;
  std::array<RotorIds, kMaxRotors> ids_{};
  std::array<RotorParams, kMaxRotors> params_{};
  RotorConfig config_;
};

}  // namespace dualhex::plugin
