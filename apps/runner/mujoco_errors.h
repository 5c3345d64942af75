// MuJoCo's default error handler prints and waits for Enter: a batch job would hang.
// install_error_handlers() replaces it (process-wide, idempotent): mju_error throws
// MujocoError, which the caller catches (the mjData it was working on must then be discarded,
// MuJoCo did not finish its step). Warnings are counted per thread and kept for the report.
#pragma once

#include <stdexcept>
#include <string>

namespace dualhex::runner {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void install_error_handlers();

// The last MuJoCo text warning on this thread ("" if none) and how many there were.
std::string last_mujoco_warning();
int mujoco_warning_count();
void clear_mujoco_warnings();

}  // namespace dualhex::runner
