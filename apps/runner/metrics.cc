#include "runner/metrics.h"

#include <algorithm>
#include <cmath>

#include "dualhex/controller/body_controller.h"
#include "dualhex/physics/power_model.h"

namespace dualhex::runner {

namespace {
constexpr double kDeg = 57.29577951308232;
// A hinge counts as on its stop within 0.01 deg of the range: the tightened limit holds a
// pressed frame at 20.002 deg (models/README.md), so contact shows as >= 19.99.
constexpr double kLimitBand_rad = 0.01 / kDeg;
// After a UWB dropout the flight counts as recovered once the position error stays below this
// (the sensors scenario's RMS limit); the dropout's peak is measured up to this long after its end.
constexpr double kRecoveryThreshold_m = 0.05;
constexpr double kDropoutWatch_s = 2.0;
}  // namespace

MetricsAccumulator::MetricsAccumulator(double settle_time_s, double mass_kg, double gravity_m_s2, double tilt_limit_rad)
    : settle_(settle_time_s), mg_(mass_kg * gravity_m_s2), limit_(tilt_limit_rad) {}

void MetricsAccumulator::add(const Sample& s) {
  ++n_all_;
  const double power_W = physics::electrical_power_W(physics::PowerModel(), s.thrust_N.data(), 6);
  if (last_t_ >= 0.0) energy_J_ += power_W * (s.t_s - last_t_);
  last_t_ = s.t_s;
  if (s.t_s + 1e-9 >= settle_) power_sum_ += power_W;
  max_speed_ = std::max(max_speed_, s.v_W.norm());
  const double e_pos = (s.p_W - s.ref_p_W).norm();
  final_pos_err_ = e_pos;
  if (!dropouts_.empty()) {
    double last_end = 0.0;
    for (const auto& [start, end] : dropouts_) {
      if (s.t_s + 1e-9 >= start && s.t_s <= end + kDropoutWatch_s) dropout_pos_max_ = std::max(dropout_pos_max_, e_pos);
      last_end = std::max(last_end, end);
    }
    if (s.t_s + 1e-9 >= last_end && e_pos > kRecoveryThreshold_m) last_exceed_after_dropout_ = s.t_s - last_end;
  }
  // The air over the whole flight (the take-off is where the slipstreams meet).
  for (double f : s.interference) min_interference_ = std::min(min_interference_, f);
  max_aero_force_N_ = std::max(max_aero_force_N_, s.aero_force_W.norm());
  max_wind_m_s_ = std::max(max_wind_m_s_, s.wind_W.norm());
  if (s.t_s + 1e-9 < settle_) return;
  {
    const double e = (s.est_p_W - s.p_W).norm();
    est_pos_sq_ += e * e;
    est_pos_max_ = std::max(est_pos_max_, e);
    const control::Mat3 Rt = control::rotation_from_euler_zyx(s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
    const control::Mat3 Re =
        control::rotation_from_euler_zyx(s.est_euler_rad.x(), s.est_euler_rad.y(), s.est_euler_rad.z());
    const double ea = control::attitude_error_B(Rt, Re).norm();
    est_att_sq_ += ea * ea;
    double et = 0.0;
    for (int k = 0; k < 4; ++k) et += (s.est_tilt_rad[k] - s.tilt_rad[k]) * (s.est_tilt_rad[k] - s.tilt_rad[k]);
    est_tilt_sq_ += et / 4.0;
  }
  ++n_;
  pos_sq_ += e_pos * e_pos;
  pos_max_ = std::max(pos_max_, e_pos);
  const control::Mat3 R = control::rotation_from_euler_zyx(s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
  const control::Mat3 R_ref =
      control::rotation_from_euler_zyx(s.ref_euler_rad.x(), s.ref_euler_rad.y(), s.ref_euler_rad.z());
  const double e_att = control::attitude_error_B(R, R_ref).norm();
  att_sq_ += e_att * e_att;
  att_max_ = std::max(att_max_, e_att);
  rp_max_ = std::max({rp_max_, std::fabs(s.euler_rad.x() - s.ref_euler_rad.x()),
                      std::fabs(s.euler_rad.y() - s.ref_euler_rad.y())});
  const double yaw_err = std::remainder(s.euler_rad.z() - s.ref_euler_rad.z(), 2.0 * M_PI);
  yaw_max_ = std::max(yaw_max_, std::fabs(yaw_err));
  thrust_ratio_sum_ += s.thrust_sum_N / mg_;
  axis_tilt_max_ = std::max({axis_tilt_max_, s.rotor_axis_tilt_rad[0], s.rotor_axis_tilt_rad[1]});
  if (s.mixer_saturated) ++rotor_sat_;
  if (s.lateral_scale < 1.0 || s.torque_scale < 1.0) ++lateral_sat_;
  if (s.attitude_ref_clamped) ++att_clamped_;
  for (int k = 0; k < 4; ++k) {
    const double e = s.tilt_rad[k] - s.tilt_ref_rad[k];
    tilt_err_max_ = std::max(tilt_err_max_, std::fabs(e));
    tilt_err_sq_ += e * e / 4.0;
  }
}

void MetricsAccumulator::add_hinges(const double tilt_rad[4], double dt_s) {
  bool on_stop = false;
  for (int k = 0; k < 4; ++k) {
    max_tilt_ = std::max(max_tilt_, std::fabs(tilt_rad[k]));
    on_stop = on_stop || std::fabs(tilt_rad[k]) >= limit_ - kLimitBand_rad;
  }
  if (on_stop) hinge_limit_time_ += dt_s;
}

void MetricsAccumulator::start_propulsion(const plugin::PropulsionState& ps, double t_s) {
  battery_energy_start_J_ = battery_energy_J_ = ps.battery_energy_J;
  battery_soc_ = ps.battery_soc;
  end_t_ = t_s;
  if (t_s + 1e-9 >= settle_) {
    settle_energy_J_ = ps.battery_energy_J;
    settle_t_ = t_s;
  }
}

void MetricsAccumulator::add_propulsion(const plugin::PropulsionState& ps, const plugin::PropulsionNow& now, double t_s,
                                        double dt_s) {
  bool limited = false;
  for (int i = 0; i < 6; ++i) {
    // Magnitude: with active braking the current reverses, and the ESC's limit holds both ways.
    peak_current_A_ = std::max(peak_current_A_, std::fabs(now.current_A[i]));
    limited = limited || now.current_limited[i] != 0.0;
  }
  if (limited) current_limit_time_ += dt_s;
  min_battery_V_ = std::min(min_battery_V_, now.battery_V);
  battery_soc_ = ps.battery_soc;
  battery_energy_J_ = ps.battery_energy_J;
  end_t_ = t_s;
  // The mean power after settle is the plugin's own energy integral over that span, so that it
  // agrees with battery_energy_J exactly (no resampling at the trace rate).
  if (settle_t_ < 0 && t_s + 1e-9 >= settle_) {
    settle_energy_J_ = ps.battery_energy_J;
    settle_t_ = t_s;
  }
}

std::map<std::string, double> MetricsAccumulator::finish(double wall_time_s, double sim_time_s) const {
  const double n = std::max<long>(n_, 1);
  std::map<std::string, double> m;
  m["position_rms_m"] = std::sqrt(pos_sq_ / n);
  m["position_max_m"] = pos_max_;
  m["attitude_rms_deg"] = std::sqrt(att_sq_ / n) * kDeg;
  m["attitude_max_deg"] = att_max_ * kDeg;
  m["roll_pitch_max_deg"] = rp_max_ * kDeg;
  m["yaw_max_deg"] = yaw_max_ * kDeg;
  m["max_frame_tilt_deg"] = max_tilt_ * kDeg;
  m["hinge_limit_time_s"] = hinge_limit_time_;
  m["rotor_saturation_fraction"] = rotor_sat_ / n;
  m["lateral_saturation_fraction"] = lateral_sat_ / n;
  m["attitude_ref_clamped_fraction"] = att_clamped_ / n;
  m["hover_thrust_ratio"] = thrust_ratio_sum_ / n;
  m["rotor_axis_tilt_max_deg"] = axis_tilt_max_ * kDeg;
  m["final_position_error_m"] = final_pos_err_;
  m["max_speed_m_s"] = max_speed_;
  m["min_interference_factor"] = min_interference_;
  m["frame_tilt_error_max_deg"] = tilt_err_max_ * 180.0 / M_PI;
  m["frame_tilt_error_rms_deg"] = n_ > 0 ? std::sqrt(tilt_err_sq_ / n_) * 180.0 / M_PI : 0.0;
  m["max_aero_force_N"] = max_aero_force_N_;
  m["max_wind_speed_m_s"] = max_wind_m_s_;
  m["samples_after_settle"] = double(n_);
  m["est_position_rms_m"] = std::sqrt(est_pos_sq_ / n);
  m["est_position_max_m"] = est_pos_max_;
  m["est_attitude_rms_deg"] = std::sqrt(est_att_sq_ / n) * kDeg;
  m["est_tilt_rms_deg"] = std::sqrt(est_tilt_sq_ / n) * kDeg;
  if (!dropouts_.empty()) {
    m["dropout_position_max_m"] = dropout_pos_max_;
    m["dropout_recovery_time_s"] = std::max(0.0, last_exceed_after_dropout_);
  }
  m["mean_electrical_power_W"] = power_sum_ / n;  // after settle (hover_thrust_ratio: thrust sum / m g)
  m["energy_J"] = energy_J_;                       // whole run, electrical
  m["endurance_min"] = physics::endurance_s(physics::PowerModel(), power_sum_ / n) / 60.0;
  m["peak_motor_current_A"] = peak_current_A_;
  m["current_limit_time_s"] = current_limit_time_;
  m["min_battery_voltage_V"] = std::isfinite(min_battery_V_) ? min_battery_V_ : 0.0;
  m["battery_soc_end"] = battery_soc_;
  m["battery_energy_J"] = battery_energy_J_ - battery_energy_start_J_;
  m["mean_battery_power_W"] =
      settle_t_ >= 0 && end_t_ > settle_t_ ? (battery_energy_J_ - settle_energy_J_) / (end_t_ - settle_t_) : 0.0;
  m["wall_time_s"] = wall_time_s;
  m["real_time_factor"] = wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0;
  return m;
}

}  // namespace dualhex::runner
