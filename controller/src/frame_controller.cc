#include "dualhex/controller/frame_controller.h"

#include <cmath>

namespace dualhex::control {

void hinge_axes_F(double pitch_rad, Vec3& a1, Vec3& a2) {
  // Outer hinge is B's x; seen from the frame it is Ry(theta)^T e1.
  a1 = Vec3(std::cos(pitch_rad), 0.0, std::sin(pitch_rad));
  a2 = Vec3(0.0, 1.0, 0.0);
}

Vec2 frame_torque_for_acceleration(const FrameGeometry& f, double kappa_m, double pitch_rad,
                                   double thrust_N, const Vec3& alpha_F, const Vec3& w_F,
                                   const Vec3& h_rotors_F, bool gyro_ff, bool drag_ff) {
  Vec3 N = f.J_F * alpha_F + w_F.cross(f.J_F * w_F);
  if (gyro_ff) N += w_F.cross(h_rotors_F);  // rotors' momentum turned with the frame
  const double tau_z_drag = drag_ff ? -f.spin * kappa_m * thrust_N : 0.0;
  return Vec2(N.x() + std::tan(pitch_rad) * (N.z() - tau_z_drag), N.y());
}

FrameCommand frame_loop(const FrameGains& g, const VehicleParams& p, const FrameGeometry& f,
                        FrameLoopState& s, double roll_ref_rad, double pitch_ref_rad, double thrust_N,
                        const FrameMeasurement& m, const Mat3& R_WB, const Vec3& w_B,
                        const Vec3& alpha_B_ff, double dt_s) {
  const Mat3 R_BF = R_WB.transpose() * m.R_WF;
  const Vec2 q = hinge_angles_from_rotation(R_BF);
  Vec3 a1, a2;
  hinge_axes_F(q.y(), a1, a2);

  // Angle loop: hinge-rate command.
  const Vec2 q_ref(roll_ref_rad, pitch_ref_rad);
  Vec2 qdot_cmd;
  for (int i = 0; i < 2; ++i)
    qdot_cmd[i] = pid_update(g.angle, s.angle[i], q_ref[i] - q[i], q[i], dt_s).output;

  // Rate loop on the frame's absolute rate: the desired absolute rate is the fuselage's
  // (carried into frame axes) plus the hinge-rate command along the hinge axes.
  const Vec3 w_fuselage_F = g.fuselage_feedforward ? Vec3(R_BF.transpose() * w_B) : Vec3::Zero();
  const Vec3 w_des_F = w_fuselage_F + a1 * qdot_cmd.x() + a2 * qdot_cmd.y();
  const Vec3 w_err_F = w_des_F - m.w_F;
  const Vec2 hinge_rate_err(a1.dot(w_err_F), a2.dot(w_err_F));
  const Vec2 hinge_rate(a1.dot(m.w_F - w_fuselage_F), a2.dot(m.w_F - w_fuselage_F));
  Vec2 qddot_cmd;
  for (int i = 0; i < 2; ++i)
    qddot_cmd[i] = pid_update(g.rate, s.rate[i], hinge_rate_err[i], hinge_rate[i], dt_s).output;

  const Vec3 alpha_fuselage_F = g.fuselage_feedforward ? Vec3(R_BF.transpose() * alpha_B_ff) : Vec3::Zero();
  const Vec3 alpha_F = alpha_fuselage_F + a1 * qddot_cmd.x() + a2 * qddot_cmd.y();
  const Vec3 h_F(0.0, 0.0, f.spin * p.rotor_inertia_kgm2 * m.rotor_speed_sum_rad_s);
  const Vec2 tau = frame_torque_for_acceleration(f, p.kappa_m, q.y(), thrust_N, alpha_F, m.w_F, h_F,
                                                 g.gyroscopic_feedforward, g.drag_feedforward);
  FrameCommand c;
  c.thrust_N = thrust_N;
  c.torque_x_Nm = tau.x();
  c.torque_y_Nm = tau.y();
  c.tilt_rad = q;
  return c;
}

}  // namespace dualhex::control
