#include "dualhex/plugin/rotor_model.h"

#include <algorithm>
#include <cmath>

namespace dualhex::plugin {

double rotor_acceleration(const RotorParams& p, double w, double u) {
  const double w_cmd = std::clamp(u, 0.0, 1.0) * p.omega_max_rad_s;
  if (p.tau_closed_loop_s <= 0.0)
    return (w_cmd - w) / (w_cmd > w ? p.tau_up_s : p.tau_down_s);
  const double fastest_up = (p.omega_max_rad_s - w) / p.tau_up_s;
  const double fastest_down = (0.0 - w) / p.tau_down_s;
  return std::clamp((w_cmd - w) / p.tau_closed_loop_s, fastest_down, std::max(fastest_up, fastest_down));
}

double rotor_thrust(const RotorParams& p, double w) { return p.C_L * w * w; }

double rotor_drag_torque(const RotorParams& p, double w) { return -p.spin * p.kappa_m * p.C_L * w * w; }

}  // namespace dualhex::plugin
