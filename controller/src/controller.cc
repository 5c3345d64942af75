#include "dualhex/controller/controller.h"
#include "dualhex/controller/interference_compensation.h"
#include "dualhex/controller/loop_schedule.h"

#include <algorithm>
#include <cmath>

namespace dualhex::control {
namespace {


Vec3 v3(const double* a) { return Vec3(a[0], a[1], a[2]); }
void put(double* a, const Vec3& v) { a[0] = v.x(); a[1] = v.y(); a[2] = v.z(); }

}  // namespace

Controller::Controller(const VehicleParams& params, const ControllerSettings& settings)
    : params_(params), settings_(settings) {}

double Controller::rotor_speed_for_thrust(double thrust_N) const {
  return std::sqrt(std::fmax(thrust_N, 0.0) / params_.C_L);
}

bool Controller::due(double t_s, const ControllerState& s) const {
  const double rates[3] = {settings_.position_rate_hz, settings_.attitude_rate_hz, settings_.frame_rate_hz};
  for (int i = 0; i < 3; ++i)
    if (tick_index(t_s, rates[i]) > s.last_tick[i]) return true;
  return false;
}

bool Controller::step(double t_s, const Measurement& m, const ReferenceSample& ref, ControllerState& s) const {
  const double rates[3] = {settings_.position_rate_hz, settings_.attitude_rate_hz, settings_.frame_rate_hz};
  bool due[3];
  double frame_dt = 1.0 / settings_.frame_rate_hz;
  for (int i = 0; i < 3; ++i) {
    const double n = tick_index(t_s, rates[i]);
    due[i] = n > s.last_tick[i];
    if (due[i] && i == 2 && s.last_tick[2] >= 0.0) frame_dt = (n - s.last_tick[2]) / rates[2];
    if (due[i]) s.last_tick[i] = n;
  }
  // The observer runs at the frame rate, where the rotors' force changes, before the loops
  // so that the force command of this tick sees the newest estimate.
  if (due[2] && settings_.observer.enabled) observer_tick(m, frame_dt, s);
  if (due[0]) position_tick(m, ref, s);
  if (due[1]) attitude_tick(m, ref, s);
  if (due[2]) frame_tick(m, s);
  return due[0] || due[1] || due[2];
}

void Controller::position_tick(const Measurement& m, const ReferenceSample& ref, ControllerState& s) const {
  const double dt = 1.0 / settings_.position_rate_hz;
  // Anti-windup: the allocation cut lateral force, or a mixer shifted the collective.
  const bool freeze_xy = s.lateral_scale < 1.0;
  const bool freeze_z = s.mixer_saturated != 0.0;
  put(s.a_cmd_W, position_loop(settings_.body, s.body, ref, m.p_W, m.v_W, dt, freeze_xy, freeze_z));
}

void Controller::attitude_tick(const Measurement& m, const ReferenceSample& ref, ControllerState& s) const {
  const double dt = 1.0 / settings_.attitude_rate_hz;
  Vec3 euler = ref.euler_rad;
  const bool clamped = clamp_attitude_reference(settings_.body, euler);
  s.attitude_ref_clamped = clamped ? 1.0 : 0.0;
  put(s.ref_euler_rad, euler);
  const Mat3 R_ref = rotation_from_euler_zyx(euler.x(), euler.y(), euler.z());
  // A clamped reference is held still: its rates would drive toward the unreachable attitude.
  const Vec3 w_ref_B = clamped ? Vec3::Zero() : body_rate_from_euler_rates(euler, ref.euler_rate_rad_s);
  const Vec3 alpha_ff_B = clamped ? Vec3::Zero() : body_rate_from_euler_rates(euler, ref.euler_acc_rad_s2);
  const bool freeze = s.torque_scale < 1.0;
  const Vec3 alpha = attitude_loop(settings_.body, s.body, R_ref, w_ref_B, alpha_ff_B, m.R_WB, m.w_B, dt, freeze);
  put(s.alpha_cmd_B, alpha);

  // With the observer the desired force leaves out the external force it estimates:
  // f_B = m R^T (a + g e3) - R^T F_ext (the PID's integrators then see a zero-mean residual).
  const Vec3 force = settings_.observer.enabled
                         ? Vec3(desired_force_B(params_, m.R_WB, v3(s.a_cmd_W)) -
                                m.R_WB.transpose() * v3(s.observer.compensation_W))
                         : desired_force_B(params_, m.R_WB, v3(s.a_cmd_W));
  Vec3 torque = desired_torque_B(params_, m.w_B, alpha);
  torque.z() -= s.drag_torque_excess_Nm;  // the immersed bottom rotors' extra drag (frame_tick)
  put(s.force_B, force);
  put(s.torque_B, torque);
  const AllocationResult a = allocate(params_, settings_.allocation, force, torque);
  s.tilt_ref_rad[0] = a.top.roll_rad;
  s.tilt_ref_rad[1] = a.top.pitch_rad;
  s.tilt_ref_rad[2] = a.bottom.roll_rad;
  s.tilt_ref_rad[3] = a.bottom.pitch_rad;
  s.frame_thrust_ref_N[0] = a.top.thrust_N;
  s.frame_thrust_ref_N[1] = a.bottom.thrust_N;
  s.lateral_scale = a.lateral_scale;
  s.torque_scale = a.torque_scale;
  s.yaw_limited = a.yaw_limited ? 1.0 : 0.0;
}

void Controller::frame_tick(const Measurement& m, ControllerState& s) const {
  const double dt = 1.0 / settings_.frame_rate_hz;
  const Vec3 alpha_B = v3(s.alpha_cmd_B);
  const FrameCommand top = frame_loop(settings_.frame, params_, params_.top, s.top, s.tilt_ref_rad[0],
                                      s.tilt_ref_rad[1], s.frame_thrust_ref_N[0], m.top, m.R_WB, m.w_B,
                                      alpha_B, dt);
  const FrameCommand bottom = frame_loop(settings_.frame, params_, params_.bottom, s.bottom, s.tilt_ref_rad[2],
                                         s.tilt_ref_rad[3], s.frame_thrust_ref_N[1], m.bottom, m.R_WB, m.w_B,
                                         alpha_B, dt);
  s.tilt_rad[0] = top.tilt_rad.x();
  s.tilt_rad[1] = top.tilt_rad.y();
  s.tilt_rad[2] = bottom.tilt_rad.x();
  s.tilt_rad[3] = bottom.tilt_rad.y();
  const double f_max = params_.thrust_max_N();
  const MixerResult mt = mix_frame(params_.top, true, settings_.mixer, f_max, top.thrust_N, top.torque_x_Nm,
                                   top.torque_y_Nm);
  const MixerResult mb = mix_frame(params_.bottom, false, settings_.mixer, f_max, bottom.thrust_N,
                                   bottom.torque_x_Nm, bottom.torque_y_Nm);
  s.mixer_saturated = (mt.saturated() || mb.saturated()) ? 1.0 : 0.0;
  for (int i = 0; i < 3; ++i) {
    s.thrust_cmd_N[i] = mt.thrust_N[i];
    s.thrust_cmd_N[i + 3] = mb.thrust_N[i];
  }
  // What the rotors will make of these commands: the top slipstreams take their share of the
  // bottom rotors' thrust (predicted on the measured tilts), so an immersed rotor is asked for
  // T / f, within f_max; `delivered` is what the observer then counts as applied.
  // Their drag torques change too (an immersed rotor needs more torque per thrust, and it is
  // asked for more thrust): the excess about the body z, kappa sum(T_cmd q - T_mix) for the
  // bottom rotors (their drag yaws the body +kappa T), is taken off the next attitude tick's
  // yaw torque.
  std::array<double, 6> delivered{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  s.drag_torque_excess_Nm = 0.0;
  if (settings_.frame.interference_compensation) {
    const std::array<physics::InterferenceFactor, 6> f =
        predicted_interference(params_, frame_rotation(s.tilt_rad[0], s.tilt_rad[1]),
                               frame_rotation(s.tilt_rad[2], s.tilt_rad[3]), s.thrust_cmd_N,
                               m.R_WB.transpose() * m.v_W);
    for (int i = 3; i < 6; ++i) {
      const physics::InterferenceFactor& fi = f[static_cast<std::size_t>(i)];
      const double mixed = s.thrust_cmd_N[i];
      s.thrust_cmd_N[i] = std::min(mixed / fi.thrust, f_max);
      delivered[static_cast<std::size_t>(i)] = fi.thrust;
      s.drag_torque_excess_Nm += params_.kappa_m * (s.thrust_cmd_N[i] * fi.torque - mixed);
    }
  }
  for (int i = 0; i < 6; ++i)
    s.u[i] = std::clamp(rotor_speed_for_thrust(s.thrust_cmd_N[i]) / params_.omega_max_rad_s, 0.0, 1.0);
  if (settings_.observer.enabled) {
    // The force the rotors apply until the next frame tick: the commanded thrusts (as the
    // ESCs will be asked for them) on the measured frame attitudes, in W.
    std::array<double, 6> f;
    for (int i = 0; i < 6; ++i)
      f[static_cast<std::size_t>(i)] = std::clamp(rotor_speed_for_thrust(s.thrust_cmd_N[i]), 0.0,
                                                   params_.omega_max_rad_s);
    for (int i = 0; i < 6; ++i) {
      double& fi = f[static_cast<std::size_t>(i)];
      fi = params_.C_L * fi * fi * delivered[static_cast<std::size_t>(i)];
    }
    const Mat3 R_BT = frame_rotation(s.tilt_rad[0], s.tilt_rad[1]);
    const Mat3 R_BBf = frame_rotation(s.tilt_rad[2], s.tilt_rad[3]);
    const Wrench w = composite_rotor_wrench_B(params_, R_BT, R_BBf, f);
    observer_set_applied(s.observer, m.R_WB * w.force_B);
  }
}

void Controller::observer_tick(const Measurement& m, double dt_s, ControllerState& s) const {
  observer_update(settings_.observer, params_.mass_kg, params_.gravity_m_s2, s.observer, m.v_W, dt_s);
}

}  // namespace dualhex::control
