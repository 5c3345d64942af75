// A PID for one axis, the paper's eq. (9)/(11) building block:
//   u = kp e + ki \int e - kd d(measurement)/dt
// with the derivative taken on the measurement (no kick on reference steps) and
// low-pass filtered, the output clamped, and the integrator clamped and frozen
// (conditional integration) while the output saturates or the caller says the
// actuator downstream saturated. Stateless object: the evolving state is a PidState
// the caller owns (the plugin keeps it in mjData).
#pragma once

namespace dualhex::control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double derivative_cutoff_hz = 50.0;  // first-order low-pass on the derivative
  double integral_limit = 1e9;         // |ki * integral| <= this (output units)
  double output_limit = 1e9;           // |u| <= this
};

struct PidState {
  double integral = 0.0;           // \int e dt
  double derivative = 0.0;         // filtered d(measurement)/dt
  double prev_measurement = 0.0;
  double initialized = 0.0;        // 1 after the first update (a double so the state is all doubles)
};

struct PidResult {
  double output = 0.0;
  bool saturated = false;  // output clamped by output_limit
};

// One update. error = reference - measurement (the project's one sign convention).
// freeze_integrator: do not integrate this step (downstream saturation). dt_s > 0.
PidResult pid_update(const PidGains& g, PidState& s, double error, double measurement, double dt_s,
                     bool freeze_integrator = false, double feedforward = 0.0);

}  // namespace dualhex::control
