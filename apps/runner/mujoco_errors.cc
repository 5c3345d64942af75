#include "runner/mujoco_errors.h"

#include <mutex>

#include <mujoco/mujoco.h>

namespace dualhex::runner {
namespace {

thread_local std::string last_warning;
thread_local int warning_count = 0;

void on_error(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }
void on_warning(const char* msg) {
  last_warning = msg;
  ++warning_count;
}

}  // namespace

void install_error_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_error;
    mju_user_warning = on_warning;
  });
}

std::string last_mujoco_warning() { return last_warning; }
int mujoco_warning_count() { return warning_count; }
void clear_mujoco_warnings() {
  last_warning.clear();
  warning_count = 0;
}

}  // namespace dualhex::runner
