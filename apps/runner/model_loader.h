// Loading an MJCF for a run. MuJoCo's XML compiler is not documented as thread-safe, so
// every loader in the process (dual-frame and rigid-multirotor simulations alike) goes through
// this one function and its one lock; MuJoCo errors become a message instead of the default
// handler that waits on stdin.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace dualhex::runner {

// The compiled model with its timestep set, or nullptr and *error naming the file.
mjModel* load_model(const std::string& path, double timestep_s, std::string* error);

}  // namespace dualhex::runner
