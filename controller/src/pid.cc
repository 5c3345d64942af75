#include "dualhex/controller/pid.h"

#include <cmath>

namespace dualhex::control {
namespace {
double clamp(double v, double lim) { return std::fmax(-lim, std::fmin(lim, v)); }
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

PidResult pid_update(const PidGains& g, PidState& s, double error, double measurement, double dt_s,
                     bool freeze_integrator, double feedforward) {
  // Derivative on measurement, first-order low-pass (bilinear-free exact discretisation
  // of a 1/(tau s + 1) filter: alpha = dt / (tau + dt)).
  if (s.initialized == 0.0) {
    s.prev_measurement = measurement;
    s.derivative = 0.0;
    s.initialized = 1.0;
  }
  const double raw_derivative = (measurement - s.prev_measurement) / dt_s;
  s.prev_measurement = measurement;
  const double tau = g.derivative_cutoff_hz > 0.0 ? 1.0 / (kTwoPi * g.derivative_cutoff_hz) : 0.0;
  const double alpha = dt_s / (tau + dt_s);
  s.derivative += alpha * (raw_derivative - s.derivative);

  const double unclamped_wo_i = feedforward + g.kp * error - g.kd * s.derivative;
  double u = unclamped_wo_i + g.ki * s.integral;
  const bool saturated_before = std::fabs(u) > g.output_limit;

  // Conditional integration: integrate unless the output is saturated in the direction
  // the error would push it further, or the caller reports downstream saturation.
  const bool pushes_further = saturated_before && (u * error > 0.0);
  if (g.ki != 0.0 && !freeze_integrator && !pushes_further) {
    s.integral += error * dt_s;
    const double i_max = g.integral_limit / std::fabs(g.ki);
    s.integral = clamp(s.integral, i_max);
  }
  u = unclamped_wo_i + g.ki * s.integral;
  PidResult r;
  r.saturated = std::fabs(u) > g.output_limit;
  r.output = clamp(u, g.output_limit);
  return r;
}

}  // namespace dualhex::control
