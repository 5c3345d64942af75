// The plugins' visualize callback: one arrow per rotor along its axis, 0.05 m per newton of
// the thrust applied in the last step, starting just above the propeller disc. Every MuJoCo
// viewer that calls mjv_updateScene shows them (the offscreen renderer included). Hidden
// with the rotors' actuator group (opt->actuatorgroup), like MuJoCo's own actuator decor.
#pragma once

#include <mujoco/mujoco.h>

#include "dualhex/plugin/rotor_set.h"

namespace dualhex::plugin {

inline constexpr double kThrustArrowMetresPerNewton = 0.05;

void add_thrust_arrows(const mjModel* m, const mjData* d, const RotorSet& rotors, const mjvOption* opt, mjvScene* scn);

}  // namespace dualhex::plugin
