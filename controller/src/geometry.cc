#include "dualhex/controller/geometry.h"
#include "dualhex/physics/propulsion_data.h"

#include <cmath>

#include <Eigen/Geometry>

namespace dualhex::control {
namespace {
const Vec3 kE3(0.0, 0.0, 1.0);
}

VehicleParams default_vehicle_params() {
  VehicleParams p;
  const double d = 0.12;                       // m, pivot to rotor (4.2-inch props, 0.1067 m)
  const double s = std::sqrt(3.0) / 2.0;
  p.mass_kg = 0.8;                             // kg, paper section V
  p.J_B = Vec3(0.0120, 0.0115, 0.0024).asDiagonal();  // kg m^2, paper section V
  p.top.p_pivot_B = Vec3(0.0, 0.0, 0.20);      // m, h_t
  p.bottom.p_pivot_B = Vec3(0.0, 0.0, -0.20);  // m, -h_b
  // Paper section III; r6 corrected to (-d/2, -sqrt3 d/2) as DESIGN.md explains.
  p.top.r_rotor_F = {Vec2(0.5 * d, s * d), Vec2(-d, 0.0), Vec2(0.5 * d, -s * d)};
  p.bottom.r_rotor_F = {Vec2(d, 0.0), Vec2(-0.5 * d, s * d), Vec2(-0.5 * d, -s * d)};
  p.top.spin = 1.0;      // counter-clockwise seen from above
  p.bottom.spin = -1.0;  // clockwise
  p.top.J_F = Vec3(4.5e-4, 4.5e-4, 8.8e-4).asDiagonal();  // kg m^2, models/README.md
  p.bottom.J_F = p.top.J_F;
  const physics::PropulsionDataSet& prop = physics::propulsion_data();
  p.kappa_m = prop.kappa_m();
  p.C_L = prop.C_L();
  p.omega_max_rad_s = prop.omega_max_rad_s();
  p.rotor_inertia_kgm2 = prop.rotor_inertia_kgm2();
  return p;
}

Mat3 frame_rotation(double roll_rad, double pitch_rad) {
  return (Eigen::AngleAxisd(roll_rad, Vec3::UnitX()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()))
      .toRotationMatrix();
}

Vec2 hinge_angles_from_rotation(const Mat3& R_BF) {
  // R = Rx(ph) Ry(th): R(0,2) = sin th, R(1,2) = -sin ph cos th, R(2,2) = cos ph cos th.
  const double sin_theta = std::fmax(-1.0, std::fmin(1.0, R_BF(0, 2)));
  return Vec2(std::atan2(-R_BF(1, 2), R_BF(2, 2)), std::asin(sin_theta));
}

Vec3 thrust_axis_B(double roll_rad, double pitch_rad) {
  const double cp = std::cos(roll_rad), sp = std::sin(roll_rad);
  const double ct = std::cos(pitch_rad), st = std::sin(pitch_rad);
  return Vec3(st, -sp * ct, cp * ct);
}

Vec3 tilt_from_thrust_vector(const Vec3& F_B) {
  const double T = F_B.norm();
  if (T <= 0.0) return Vec3::Zero();
  return Vec3(std::atan2(-F_B.y(), F_B.z()), std::asin(F_B.x() / T), T);
}

Vec3 frame_thrust_B(const Mat3& R_BF, const std::array<double, 3>& thrust_N) {
  return R_BF * (kE3 * (thrust_N[0] + thrust_N[1] + thrust_N[2]));
}

Vec3 frame_moment_B(const FrameGeometry& frame, double kappa_m, const Mat3& R_BF,
                    const std::array<double, 3>& thrust_N) {
  Vec3 M_F = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 r(frame.r_rotor_F[i].x(), frame.r_rotor_F[i].y(), 0.0);
    M_F += r.cross(kE3 * thrust_N[i]);                 // thrust moment about the pivot
    M_F += kE3 * (-frame.spin * kappa_m * thrust_N[i]);  // drag: -C_T w^2 (top), +C_T w^2 (bottom)
  }
  return R_BF * M_F;
}

Wrench composite_rotor_wrench_B(const VehicleParams& p, const Mat3& R_BT, const Mat3& R_BBf,
                                const std::array<double, 6>& thrust_N) {
  const std::array<double, 3> f_top{thrust_N[0], thrust_N[1], thrust_N[2]};
  const std::array<double, 3> f_bottom{thrust_N[3], thrust_N[4], thrust_N[5]};
  const Vec3 F_t = frame_thrust_B(R_BT, f_top);
  const Vec3 F_b = frame_thrust_B(R_BBf, f_bottom);
  Wrench w;
  w.force_B = F_t + F_b;
  w.torque_B = p.top.p_pivot_B.cross(F_t) + p.bottom.p_pivot_B.cross(F_b) +
               frame_moment_B(p.top, p.kappa_m, R_BT, f_top) +
               frame_moment_B(p.bottom, p.kappa_m, R_BBf, f_bottom);
  return w;
}

Vec3 body_moment_paper_B(const VehicleParams& p, const Vec3& F_top_B, const Vec3& F_bottom_B) {
  const double h_t = p.h_top_m(), h_b = p.h_bottom_m();
  return Vec3(-h_t * F_top_B.y() + h_b * F_bottom_B.y(),
              h_t * F_top_B.x() - h_b * F_bottom_B.x(),
              p.kappa_m * (F_bottom_B.z() - F_top_B.z()));
}

Vec3 joint_drag_correction_B(const VehicleParams& p, const Vec3& tilt_top, const Vec3& tilt_bottom) {
  // A frame held still receives lambda c with c = (0, -sin ph, cos ph) and
  // lambda = -spin kappa T / cos th; eq. (7) keeps only -spin kappa T cos ph cos th about z.
  auto one = [&](const FrameGeometry& f, const Vec3& tilt) {
    const double ph = tilt.x(), th = tilt.y(), T = tilt.z();
    const double lambda = -f.spin * p.kappa_m * T / std::cos(th);
    const Vec3 joint = lambda * Vec3(0.0, -std::sin(ph), std::cos(ph));
    const Vec3 paper(0.0, 0.0, -f.spin * p.kappa_m * T * std::cos(ph) * std::cos(th));
    return Vec3(joint - paper);
  };
  return one(p.top, tilt_top) + one(p.bottom, tilt_bottom);
}

Vec3 body_angular_acceleration_B(const Mat3& J_B, const Vec3& w_B, const Vec3& M_B) {
  return J_B.ldlt().solve(M_B - w_B.cross(J_B * w_B));
}

Vec3 body_linear_acceleration_W(double mass_kg, double gravity_m_s2, const Mat3& R_WB,
                                const Vec3& F_top_B, const Vec3& F_bottom_B) {
  return Vec3(0.0, 0.0, -gravity_m_s2) + R_WB * (F_top_B + F_bottom_B) / mass_kg;
}

Mat3 rotation_from_euler_zyx(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 euler_zyx_from_rotation(const Mat3& R) {
  const double sp = std::fmax(-1.0, std::fmin(1.0, -R(2, 0)));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(sp), std::atan2(R(1, 0), R(0, 0)));
}

}  // namespace dualhex::control
