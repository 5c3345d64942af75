// The flight metrics of summary.json, accumulated sample by sample (no stored history).
// Errors are reference minus measured; "after settle" metrics use samples with t >= settle_time.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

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
  // Electrical power of the applied thrusts (controller/power_model.h, issue 8).
  double power_sum_ = 0, energy_J_ = 0, last_t_ = -1;
};

}  // namespace dualhex::runner
