// The dual-frame hexacopter as a MuJoCo engine plugin, "dualhex.vehicle" (engine_plugin.cc
// registers it when libdualhex_plugin is loaded). One VehiclePlugin object exists per
// mjData (MuJoCo keeps it in d->plugin_data); it holds what does not evolve (the model's ids,
// the rotor constants, the controller and its settings, an optional reference trajectory, the
// sensor models' settings). Everything that evolves is in d->act (rotor speeds) and
// d->plugin_state (PluginStateLayout), so mj_copyData, mj_getState(mjSTATE_FULLPHYSICS) /
// mj_setState and mujoco.rollout continue a flight bit for bit.
//
// Where it runs inside mj_step (MuJoCo's stage contracts: compute writes derived values only,
// what evolves changes in advance; ctrl is read in the actuator stage):
//   PASSIVE compute  (position and velocity stages done) at the step's first evaluation
//                    (step_clock.h): the sensors, the estimator and the controller's tick, into
//                    the plugin object (derived; held through RK4's later stages); then the air
//                    and the rotors' gyroscopic and spin-up reactions.
//   actuator_act_dot the ESCs, motors and battery (rotor_set.h) at the controller's command
//                    (internal mode) or at d->ctrl as MuJoCo's actuator stage takes it
//                    (external mode), after the command latency; dw/dt into act_dot.
//   ACTUATOR compute thrust C_L w^2 into actuator_force (the gear adds the drag torque).
//   SENSOR compute   (acceleration stage) the plugin sensors' outputs (plugin_sensors.h) and
//                    the IMUs' specific force for the next sample.
//   advance          once per step: commits the tick (controller, sensors, estimator), the
//                    ESC integrators, battery, delay lines and turbulence with the values of the
//                    step's first evaluation; clamps the rotor speeds to [0, w_max].
//   visualize        the thrust arrows.
// It never writes xfrc_applied, qfrc_applied, ctrl or mocap: those stay the user's. A
// trajectory is flown by writing the reference mocap body and the feedforward before each step
// (write_reference below), as any user would.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/controller.h"
#include "dualhex/controller/estimator.h"
#include "dualhex/controller/reference.h"
#include "dualhex/plugin/plugin_sensors.h"
#include "dualhex/plugin/rotor_set.h"
#include "dualhex/plugin/sensors.h"
#include "dualhex/plugin/step_clock.h"
#include "dualhex/plugin/vehicle_aero.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

inline constexpr char kVehiclePluginName[] = "dualhex.vehicle";

enum class ControlMode { kInternal, kExternal };

// Feedforward that goes with the mocap reference (internal mode, no trajectory set): the
// derivatives of the reference pose, which a user's C or Python code writes each step into
// d->plugin_state at PluginStateLayout::kFeedforward (zero after a reset).
struct ReferenceFeedforward {
  double v_W[3];         // m/s, reference velocity of the composite centre of mass, world
  double a_W[3];         // m/s^2, its acceleration
  double w_B[3];         // rad/s, body rate of the reference attitude, in the reference's axes
  double dw_B_rad_s2[3]; // rad/s^2, its angular acceleration
};

// Without a reference mocap body the vehicle holds the pose it had at its first step after a
// reset (taken then, kept in plugin_state).
struct HeldPose {
  double taken;    // 0 until the first step after a reset
  double p_W[3];   // m
  double yaw_rad;
};

// Where the plugin's state sits in its plugin_state block (doubles).
struct PluginStateLayout {
  static constexpr int kRotorRun = 0;
  static constexpr int kFeedforward = kRotorRun + kRotorRunStateDoubles;
  static constexpr int kHeldPose = kFeedforward + sizeof(ReferenceFeedforward) / sizeof(double);
  static constexpr int kPropulsion = kHeldPose + sizeof(HeldPose) / sizeof(double);
  static constexpr int kAero = kPropulsion + kPropulsionCoreDoubles;
  static constexpr int kController = kAero + kAeroStateDoubles;
  static constexpr int kSensor = kController + control::kControllerStateDoubles;
  static constexpr int kEstimator = kSensor + kSensorStateDoubles;
  // Then the delay lines' used rows (DelayLines, rotor_set.h): their number depends on the
  // latencies and the timestep, so they come last and every offset above is the same in
  // every model.
  static constexpr int kDelayLines = kEstimator + control::kEstimatorStateDoubles;
};

class VehiclePlugin {
 public:
  // Reads and validates instance `instance` of m (config keys, bodies, hinges, rotors) and
  // builds the default controller for the compiled model. `scratch` is d being made (its
  // kinematics are used, then recomputed by MuJoCo). Null and *error on a bad model.
  static std::unique_ptr<VehiclePlugin> create(const mjModel* m, mjData* scratch, int instance, std::string* error);

  // The plugin object of the first dualhex.vehicle instance in d, or null.
  static VehiclePlugin* of(const mjModel* m, mjData* d);
  static const VehiclePlugin* of(const mjModel* m, const mjData* d);
  // Several vehicles in one model: the object of plugin instance `instance` (an id of
  // mjOBJ_PLUGIN), or of the instance named `instance_name` with its attach prefix
  // ("a/dualhex"); null when that instance is not a dualhex.vehicle.
  static VehiclePlugin* of(const mjModel* m, mjData* d, int instance);
  static const VehiclePlugin* of(const mjModel* m, const mjData* d, int instance);
  static VehiclePlugin* of(const mjModel* m, mjData* d, const std::string& instance_name);
  static const VehiclePlugin* of(const mjModel* m, const mjData* d, const std::string& instance_name);
  // The plugin instance this object serves (its id in m->plugin).
  int instance() const { return instance_; }

  // --- configuration (per mjData; copied by mj_copyData) ---------------------------------
  // Replaces the controller (settings, nominal vehicle); null: external mode.
  void set_controller(std::shared_ptr<const control::Controller> controller);
  // Sensors mode: the controller reads the estimator's output, computed just before it from
  // the sensor models. Ideal mode (config.mode == kIdeal): the truth. False and *error if the
  // model lacks the sensors.
  bool set_sensors(const mjModel* m, const SensorConfig& config, const control::EstimatorSettings& estimator,
                   std::string* error);

  // --- per-run settings, in d->plugin_state ---------------------------------------------
  // Rotor faults (from fault_time_s[i] on, rotor i makes fault_thrust_scale[i] of its thrust
  // and drag) and imperfection scales; a fresh or reset mjData starts from the config's.
  RotorRunState rotor_run(const mjModel* m, const mjData* d) const;
  void set_rotor_run(const mjModel* m, mjData* d, const RotorRunState& run) const;
  ReferenceFeedforward feedforward(const mjModel* m, const mjData* d) const;
  void set_feedforward(const mjModel* m, mjData* d, const ReferenceFeedforward& ff) const;
  // ESCs, motors and battery: their evolving state (plugin_state), and this instant's currents,
  // voltages and torques (derived at the last evaluation of d: mj_forward or mj_step).
  PropulsionState propulsion_state(const mjModel* m, const mjData* d) const;
  void set_propulsion_state(const mjModel* m, mjData* d, const PropulsionState& ps) const;
  const PropulsionNow& propulsion_now() const { return now_; }
  // The air at the last evaluation: the wind at the vehicle, the slipstreams' factors, the force.
  const AeroNow& aero_now() const { return air_; }
  // Wind and aerodynamic switches (per mjData, copied with it; the config keys' by default).
  // The turbulence state restarts from the wind's seed at the next mj_resetData (or call
  // restart_wind).
  const AeroConfig& aero_config() const { return aero_.config(); }
  void set_aero_config(const AeroConfig& config) { aero_.set_config(config); }
  void restart_wind(const mjModel* m, mjData* d) const;

  // --- what it is and sees ----------------------------------------------------------------
  ControlMode mode() const { return mode_; }
  const VehicleModel& vehicle() const { return vehicle_; }
  const RotorSet& rotors() const { return rotors_; }
  const control::Controller* controller() const { return controller_.get(); }
  // The reference the controller follows at d->time: the mocap pose with the feedforward
  // (the initial pose, held, in a model without a reference mocap body).
  control::ReferenceSample reference_sample(const mjModel* m, const mjData* d) const;
  // Writes a reference sample as a user would before a step: the mocap body's pose and the
  // feedforward (the attitude's rates as body rates). No-op on the pose without a mocap body.
  void write_reference(const mjModel* m, mjData* d, const control::ReferenceSample& ref) const;
  bool sensors_enabled() const { return sensors_enabled_; }
  const SensorSuite& sensors() const { return sensors_; }
  const control::Estimator& estimator() const { return estimator_; }
  // What the controller sees in d: the estimate (sensors mode, once booted) or the truth.
  control::Measurement estimate(const mjModel* m, const mjData* d) const;
  // The controller, sensors and estimator at the last evaluation of d, with this instant's
  // tick in (what advance commits); before any evaluation, the committed state.
  control::ControllerState controller_state(const mjModel* m, const mjData* d) const;
  SensorState sensor_state(const mjModel* m, const mjData* d) const;
  control::EstimatorState estimator_state(const mjModel* m, const mjData* d) const;
  // The controller_status sensor's values (plugin_sensors.h), also without that sensor.
  void controller_status(const mjModel* m, const mjData* d, double out[kControllerStatusDim]) const;
  // The committed controller state in plugin_state (the last step's tick).
  control::ControllerState committed_controller_state(const mjModel* m, const mjData* d) const;
  // The six commands the rotors follow now (the controller's, or d->ctrl in external mode).
  void commands(const mjModel* m, const mjData* d, double u[6]) const;
  // The same before the actuator stage, where ctrl may still change (mj_step1, then ctrl, then
  // mj_step2): with command_latency 0 in external mode, the command sent last step.
  void commands_before_actuation(const mjModel* m, const mjData* d, double u[6]) const;

  // --- engine callbacks (engine_plugin.cc) -------------------------------------------------
  // The mjDSBL_SPRING / mjDSBL_DAMPER flags already warned about for this mjData (engine_plugin.cc).
  mutable int passive_flags_warned = 0;
  static constexpr bool kHasSensors = true;
  static int state_size(const mjModel* m, int instance) {
    return PluginStateLayout::kDelayLines + delay_lines(m, instance).doubles();
  }
  static int sensor_size(const mjModel* m, int instance, int sensor_id);
  // The state of a fresh or reset mjData (the per-run rotor settings of the config).
  void reset_state(mjtNum* state) const;
  // The stages (engine_plugin.cc calls them; see the top of this file).
  void compute_passive(const mjModel* m, mjData* d) const;
  void compute_act_dot(const mjModel* m, mjData* d) const;
  void compute_actuator(const mjModel* m, mjData* d) const;
  void compute_sensors(const mjModel* m, mjData* d) const;
  void advance(const mjModel* m, mjData* d) const;

 private:
  VehiclePlugin() = default;
  bool bind_plugin_sensors(const mjModel* m, std::string* error);
  mjtNum* state(const mjModel* m, mjData* d) const { return d->plugin_state + m->plugin_stateadr[instance_]; }
  const mjtNum* state(const mjModel* m, const mjData* d) const { return d->plugin_state + m->plugin_stateadr[instance_]; }
  // The tick of this step's first evaluation into tick_ (from the committed state): the sensors,
  // the estimator and the controller. ensure_tick makes it if this evaluation has none yet.
  void tick(const mjModel* m, const mjData* d) const;
  void ensure_tick(const mjModel* m, const mjData* d) const;
  // The held pose: the stored one, or this instant's pose when none has been taken yet.
  HeldPose held_pose(const mjModel* m, const mjData* d) const;
  // Runs the sensors and the estimator on tick_ and returns the estimate.
  control::Measurement sense(const mjModel* m, const mjData* d) const;
  // The frames' rotor speed sums as the ESCs report them (sensors mode).
  void add_telemetry(const mjModel* m, const mjData* d, control::Measurement* out) const;

  int instance_ = -1;
  ControlMode mode_ = ControlMode::kInternal;
  RotorSet rotors_;
  VehicleModel vehicle_;
  VehicleAero aero_;
  std::shared_ptr<const control::Controller> controller_;
  bool sensors_enabled_ = false;
  SensorSuite sensors_;
  control::Estimator estimator_;
  std::array<BoundPluginSensor, kPluginSensors.size()> plugin_sensors_{};
  int n_plugin_sensors_ = 0;
  bool needs_estimate_ = false;     // an estimate_* sensor is bound
  int imu_site_[3] = {-1, -1, -1};  // imu_fuselage, imu_top, imu_bottom (ideal readings)

  // --- this evaluation: derived values, per mjData (plugin_data), copied by mj_copyData ------
  struct Tick {
    bool valid = false;  // made at this step's first evaluation, not yet committed
    control::ControllerState controller{};
    SensorState sensor{};
    control::EstimatorState estimator{};
    HeldPose held{};  // the pose held without a reference body
  };
  mutable StepClock clock_;
  mutable Tick tick_;
  mutable PropulsionState ps_{};                  // the propulsion state this evaluation uses (primed)
  mutable PropulsionNow now_ = free_air_propulsion_now(), start_now_ = free_air_propulsion_now();
  mutable AeroNow air_ = still_air_now(), start_air_ = still_air_now();
};

}  // namespace dualhex::plugin
