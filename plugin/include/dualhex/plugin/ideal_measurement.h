// The measurement interface filled with the truth from mjData (ideal sensing). A sensor
// model fills the same struct from noisy readings.
#pragma once

#include <mujoco/mujoco.h>

#include "dualhex/controller/controller.h"
#include "dualhex/plugin/vehicle_model.h"

namespace dualhex::plugin {

// Composite centre of mass position and velocity of the vehicle, in W.
void vehicle_com_W(const mjModel* m, const mjData* d, const VehicleModel& v, double p_W[3], double v_W[3]);

// Needs mj_kinematics, mj_comPos and mj_comVel to have run (true inside the plugin's PASSIVE compute).
control::Measurement ideal_measurement(const mjModel* m, const mjData* d, const VehicleModel& v);

}  // namespace dualhex::plugin
