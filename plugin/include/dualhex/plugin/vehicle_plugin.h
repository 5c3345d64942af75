// The dual-frame hexacopter inside MuJoCo's step: rotor dynamics (activation = rotor speed),
// thrust (actuator gain C_L w), drag torque (actuator gear), the reaction torques of the
// spinning rotors (gyroscopic and spin-up, added in mjcb_passive), and the controller at its
// own rates. The controller runs at the start of mjcb_passive (position and velocity stages
// done; velocity-stage *sensordata* not yet), so the reactions see this instant's command;
// mjcb_control calls it again, which does nothing new (loops are scheduled by d->time).
//
// One VehiclePlugin serves one mjModel and any number of mjData of it; it holds no evolving
// state (that lives in mjData::userdata and act), so copied mjData continue bit for bit and
// several threads may step different mjData at once.
//
// It never writes xfrc_applied or qfrc_applied: those stay free for users and tests.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "dualhex/controller/controller.h"
#include "dualhex/controller/estimator.h"
#include "dualhex/controller/reference.h"
#include "dualhex/plugin/sensors.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

// Where the plugin's state sits in d->userdata (doubles).
// The sensor and estimator states follow the controller's (used in sensors mode; the space is
// always reserved so one model serves both modes).
struct UserdataLayout {
  static constexpr int kControllerOffset = 0;
  static constexpr int kSensorOffset = kControllerOffset + control::kControllerStateDoubles;
  static constexpr int kEstimatorOffset = kSensorOffset + kSensorStateDoubles;
  static constexpr int kTotal = kEstimatorOffset + control::kEstimatorStateDoubles;
};

// Source of the measurement the controller sees (ideal truth by default). Called where the
// controller runs (start of mjcb_passive); must be a pure function of (m, d) so repeated calls agree.
using MeasurementFn = std::function<control::Measurement(const mjModel*, const mjData*)>;

class VehiclePlugin {
 public:
  // Reads and validates the vehicle in m. Returns null and sets *error on a bad model.
  static std::unique_ptr<VehiclePlugin> create(const mjModel* m, std::string* error);

  // The seam for the controller: once set, the step asks it for rotor commands whenever a
  // loop is due (by d->time). Without one, d->ctrl is left to the caller.
  void set_controller(std::shared_ptr<const control::Controller> controller, control::ReferenceSpec reference,
                      MeasurementFn measurement = nullptr);

  // Sensors mode: the controller reads the estimator's output, computed just before it from
  // the sensor models (sensors.h) before the controller runs. Ideal mode (the default, or
  // config.mode == kIdeal): the truth. False and *error if the model lacks the sensors.
  bool set_sensors(const SensorConfig& config, const control::EstimatorSettings& estimator, std::string* error);
  bool sensors_enabled() const { return sensors_enabled_; }
  const SensorSuite& sensors() const { return sensors_; }
  const control::Estimator& estimator() const { return estimator_; }
  // What the controller sees in d: the estimate (sensors mode; valid once the step's callbacks ran)
  // or the truth (ideal mode).
  control::Measurement estimate(const mjModel* m, const mjData* d) const;
  SensorState sensor_state(const mjData* d) const;
  control::EstimatorState estimator_state(const mjData* d) const;

  // Rotor faults: from time t_fail_s[i] on, rotor i (0-based) makes thrust_scale[i] of its
  // thrust and drag (a lost or damaged propeller). A pure function of d->time: deterministic.
  void set_rotor_faults(const std::array<double, 6>& t_fail_s, const std::array<double, 6>& thrust_scale);

  const VehicleModel& vehicle() const { return vehicle_; }
  VehicleModel& mutable_vehicle() { return vehicle_; }
  const control::Controller* controller() const { return controller_.get(); }
  const control::ReferenceSpec& reference() const { return reference_; }

  // Writes the initial plugin state into d->userdata. Call after mj_makeData / mj_resetData.
  void init_data(mjData* d) const;
  // The controller state stored in d (a copy: the storage is a double array).
  control::ControllerState controller_state(const mjData* d) const;

  // Callback bodies (the 2.2.2 registration in mujoco222_callbacks.cc dispatches here).
  mjtNum act_dyn(const mjModel* m, const mjData* d, int actuator) const;
  mjtNum act_gain(const mjModel* m, const mjData* d, int actuator) const;
  void passive(const mjModel* m, mjData* d) const;
  void control(const mjModel* m, mjData* d) const;

  // Index 0..5 of the rotor driven by an actuator, or -1.
  int rotor_of_actuator(int actuator) const { return actuator >= 0 && actuator < kMaxActuators ? rotor_of_actuator_[actuator] : -1; }

 private:
  static constexpr int kMaxActuators = 64;
  VehiclePlugin() = default;
  VehicleModel vehicle_;
  int rotor_of_actuator_[kMaxActuators];
  std::shared_ptr<const control::Controller> controller_;
  control::ReferenceSpec reference_;
  MeasurementFn measurement_;
  std::array<double, 6> fault_time_s_{kNever, kNever, kNever, kNever, kNever, kNever};
  std::array<double, 6> fault_scale_{1, 1, 1, 1, 1, 1};
  static constexpr double kNever = 1e300;
  const mjModel* model_for_sensors_ = nullptr;  // the model create() validated (ids are resolved on it)
  bool sensors_enabled_ = false;
  SensorSuite sensors_;
  control::Estimator estimator_;
  // Runs the sensors and the estimator (idempotent at one time) and returns the estimate.
  control::Measurement sense(const mjModel* m, mjData* d) const;
};

// Registers p for m (and installs the process-wide callbacks once). The registration ends
// when the returned handle is destroyed; p and m must outlive it.
class Registration {
 public:
  Registration(const mjModel* m, const VehiclePlugin* p);
  ~Registration();
  Registration(const Registration&) = delete;
  Registration& operator=(const Registration&) = delete;

 private:
  const mjModel* model_;
};

}  // namespace dualhex::plugin
