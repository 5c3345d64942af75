// The flight metrics of summary.json, accumulated sample by sample (no stored history).
// Errors are reference minus measured; "after settle" metrics use samples with t >= settle_time.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "runner/metric_names.h"
#include "runner/simulation.h"

namespace dualhex::runner {

class MetricsAccumulator {
 public:
  MetricsAccumulator(double settle_time_s, double mass_kg, double gravity_m_s2, double tilt_limit_rad);

  // UWB dropout windows (start, end) for the dropout metrics.
  void set_dropouts(const std::vector<std::pair<double, double>>& windows) { dropouts_ = windows; }

  // Every sample at the trace rate.
  void add(const Sample& s);
  // Every physics step: hinge angles only (cheap, from qpos), for limit contact and max tilt.
  void add_hinges(const double tilt_rad[4], double dt_s);
  // The propulsion state before the first step (the battery's energy counter at the start),
  // then after every physics step (t_s: the time after it): peak current, time at the ESC
  // current limit and the battery, at every step rather than at the trace rate, so that a
  // one-step current spike or sag is not missed.
  void start_propulsion(const plugin::PropulsionState& ps, double t_s);
  void add_propulsion(const plugin::PropulsionState& ps, const plugin::PropulsionNow& now, double t_s, double dt_s);

  // name -> value; documented in scenarios/README.md.
  std::map<std::string, double> finish(double wall_time_s, double sim_time_s) const;

 private:
  double settle_, mg_, limit_;
  long n_ = 0, n_all_ = 0;
  double pos_sq_ = 0, pos_max_ = 0, att_sq_ = 0, att_max_ = 0, rp_max_ = 0, yaw_max_ = 0;
  double thrust_ratio_sum_ = 0, axis_tilt_max_ = 0;
  long rotor_sat_ = 0, lateral_sat_ = 0, att_clamped_ = 0;
  double max_tilt_ = 0, hinge_limit_time_ = 0, max_speed_ = 0;
  double final_pos_err_ = 0;
  // Estimation (the controller's view against the truth) and dropouts.
  double est_pos_sq_ = 0, est_pos_max_ = 0, est_att_sq_ = 0, est_tilt_sq_ = 0;
  std::vector<std::pair<double, double>> dropouts_;
  double dropout_pos_max_ = 0, last_exceed_after_dropout_ = -1;
  // Electrical power of the applied thrusts (physics/power_model.h, issue 8).
  double power_sum_ = 0, energy_J_ = 0, last_t_ = -1;
  // The plugin's propulsion and battery (issue 13).
  double peak_current_A_ = 0, current_limit_time_ = 0, min_battery_V_ = HUGE_VAL, battery_soc_ = 0;
  double battery_energy_start_J_ = 0, battery_energy_J_ = 0;
  double settle_energy_J_ = 0, settle_t_ = -1, end_t_ = 0;  // the battery's counter once settled
  // The air (issue 14), at the trace rate.
  double min_interference_ = 1.0, max_aero_force_N_ = 0, max_wind_m_s_ = 0;
  // Frame loops: hinge angle against the frame controller's reference, after settle.
  double tilt_err_max_ = 0, tilt_err_sq_ = 0;
};

}  // namespace dualhex::runner
