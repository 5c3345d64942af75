// When a loop of a given rate is due: the one scheduler of the controller, the estimator and
// the sensor models (they all run inside a physics step whose time MuJoCo accumulates).
//
// MuJoCo advances d->time by t += dt, so after k steps the time is k dt plus accumulated
// rounding (at 1 ms steps the 1 kHz loops used to skip the tick at t = 11.621 s, where
// t * 1000 fell 1.1e-9 short of 11621). step_time() recovers k dt from the integer step
// count, and tick_index() then tolerates a millionth of a period, so a loop ticks exactly
// once per period over any realistic run (tests/controller_test.cc checks an hour at 1 ms).
#pragma once

#include <cmath>

namespace dualhex::control {

// The time of the physics step that t_s belongs to: k dt with k = the step count. A time up
// to a thousandth of a step early (accumulated rounding) counts as that step; RK4's
// intermediate stages (t + dt/2) count as the step they start from.
inline double step_time(double t_s, double dt_s) { return std::floor(t_s / dt_s + 1e-3) * dt_s; }

// Index n of the period [n T, (n + 1) T), T = 1 / rate, that holds t_s; a time a millionth
// of a period short of a boundary counts as on it.
inline double tick_index(double t_s, double rate_hz) { return std::floor(t_s * rate_hz + 1e-6); }

}  // namespace dualhex::control
