// The vehicle's sensors as MuJoCo plugin sensors: <sensor><plugin name="bmi088_gyro"
// instance="dualhex"/> and the others below put what the vehicle's sensors read into
// d->sensordata, readable by name from C (mj_name2id + sensor_adr) and Python
// (data.sensor("bmi088_gyro").data) in every MuJoCo program.
//
// With the sensor models on (config key sensing="datasheet", or the runner's <sensors
// mode="sensors">) each IMU and UWB output is the model's last sample (noise, bias, range,
// quantisation, faults: sensors.h), and the estimate is the estimator's. With ideal sensing
// they are the truth: the IMU site's angular velocity and specific force in its own axes
// (what MuJoCo's gyro and accelerometer compute), the UWB tag's position and velocity, and
// the estimate is what the controller reads (plugin/README.md, "Sensors").
#pragma once

#include <array>

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

enum class PluginSensorKind {
  kFuselageGyro, kFuselageAccel, kTopGyro, kTopAccel, kBottomGyro, kBottomAccel,
  kUwbPosition, kUwbVelocity,
  kEstimatePosition, kEstimateVelocity, kEstimateAttitude, kEstimateTilts,
  kControllerStatus,
};

// controller_status, at the last control tick (0 or 1 unless said): a rotor's command at its
// limit (mixer saturated); the roll/pitch reference clamped to the attitude limit; the share
// of the lateral force the allocation could give (1: all of it); the share of the torque; and
// lost control: the vehicle more than 1 m from its reference or its attitude more than 45 deg
// from the reference's (the runner's FlightMonitor limits, taken at this instant).
inline constexpr int kControllerStatusDim = 5;
inline constexpr double kLostControlPosition_m = 1.0;
inline constexpr double kLostControlAttitude_rad = 45.0 * 3.14159265358979323846 / 180.0;

struct PluginSensorInfo {
  const char* name;  // the MJCF sensor's name
  PluginSensorKind kind;
  int dim;
  const char* unit;
};

inline constexpr std::array<PluginSensorInfo, 13> kPluginSensors = {{
    {"bmi088_gyro", PluginSensorKind::kFuselageGyro, 3, "rad/s"},
    {"bmi088_accel", PluginSensorKind::kFuselageAccel, 3, "m/s^2"},
    {"top_mpu6050_gyro", PluginSensorKind::kTopGyro, 3, "rad/s"},
    {"top_mpu6050_accel", PluginSensorKind::kTopAccel, 3, "m/s^2"},
    {"bottom_mpu6050_gyro", PluginSensorKind::kBottomGyro, 3, "rad/s"},
    {"bottom_mpu6050_accel", PluginSensorKind::kBottomAccel, 3, "m/s^2"},
    {"uwb_position", PluginSensorKind::kUwbPosition, 3, "m"},
    {"uwb_velocity", PluginSensorKind::kUwbVelocity, 3, "m/s"},
    {"estimate_position", PluginSensorKind::kEstimatePosition, 3, "m"},
    {"estimate_velocity", PluginSensorKind::kEstimateVelocity, 3, "m/s"},
    {"estimate_attitude", PluginSensorKind::kEstimateAttitude, 4, "quaternion w x y z"},
    {"estimate_tilts", PluginSensorKind::kEstimateTilts, 4, "rad"},
    {"controller_status", PluginSensorKind::kControllerStatus, kControllerStatusDim,
     "saturated, attitude reference clamped, lateral share, torque share, lost control"},
}};

// The entry for a sensor name, or null.
const PluginSensorInfo* plugin_sensor_by_name(const char* name);

// A sensor of the instance, resolved at init.
struct BoundPluginSensor {
  PluginSensorKind kind;
  int adr;  // in d->sensordata
};

}  // namespace dualhex::plugin
