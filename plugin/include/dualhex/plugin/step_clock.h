// Which evaluation of a physics step this is: the step's first (its start state), or one of
// RK4's later stages.
//
// MuJoCo evaluates the whole pipeline (passive, actuator, and with sensors the acceleration
// stage) once per step for Euler and the implicit integrators, and four times for RK4: at the
// start state, twice at t + h/2 and at t + h (mj_RungeKutta, with skipsensor). A discrete
// controller, the sensor samples and the ESC's and battery's Euler steps belong to the step's
// start only; at RK4's later stages the plugin must hold them, not take t + h for the next
// tick. The plugin object (per mjData) keeps the time of the step's first evaluation and
// whether advance has closed that step since.
//
// An evaluation is a later RK4 stage when the model integrates with RK4, the step is still
// open, and its time lies within (start, start + h]. Anything else is a new first evaluation:
// every mj_forward, mj_step's first stage, mj_step1/mj_step2, mj_forwardSkip of the
// derivatives at the step's time, and any evaluation after mj_setState or mj_resetData moved
// the time back. (The one case it cannot tell apart: under RK4, after an mj_forward and no
// step, a state set to a time up to one step later and evaluated; it is then held like an
// RK4 stage until the next advance.)
#pragma once

#include <limits>

#include <mujoco/mujoco.h>

namespace dualhex::plugin {

class StepClock {
 public:
  // True at the step's first evaluation (and then it becomes the open step's start).
  bool begin(const mjModel* m, const mjData* d) {
    const double since = d->time - start_time_s_;
    const bool later_stage =
        m->opt.integrator == mjINT_RK4 && open_ && since > 0.0 && since <= 1.0001 * m->opt.timestep;
    if (!later_stage) {
      start_time_s_ = d->time;
      open_ = true;
    }
    return !later_stage;
  }
  // advance has run: the next evaluation starts a new step.
  void end_step() { open_ = false; }

 private:
  double start_time_s_ = -std::numeric_limits<double>::infinity();
  bool open_ = false;
};

}  // namespace dualhex::plugin
