// Geometry and rigid-body model of the dual-frame hexacopter: the paper's section III
// as free functions. Frames: W world (z up), B fuselage (FLU, origin at the composite
// centre of mass at zero tilt), F a rotor frame (top t or bottom b) on its universal
// joint. Units SI; angles in radians.
//
// Equation numbers are those of the compiled paper (shared/paper); DESIGN.md and the
// issues number the controller equations one or two lower (see controller/README.md).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dualhex/physics/types.h"

namespace dualhex::control {

// The same types as the plant models' (physics/types.h).
using physics::Vec2;
using physics::Vec3;
using physics::Mat3;

// One tilting frame: where it sits on the fuselage and where its three rotors are.
struct FrameGeometry {
  Vec3 p_pivot_B = Vec3::Zero();          // m, pivot position in B
  std::array<Vec2, 3> r_rotor_F{};        // m, rotor positions in the frame (z = 0)
  double spin = 1.0;                      // +1: rotors spin counter-clockwise seen from above (top)
  Mat3 J_F = Mat3::Zero();                // kg m^2, frame inertia about its pivot, frame axes
};

// Everything the controller knows of the vehicle (nominal values).
struct VehicleParams {
  double mass_kg = 0.8;                   // kg, whole vehicle
  Mat3 J_B = Mat3::Zero();                // kg m^2, composite inertia at zero tilt
  double gravity_m_s2 = 9.8;              // m/s^2
  FrameGeometry top, bottom;
  // The rotor's constants: default_vehicle_params() sets them from physics/propulsion_data.h.
  double kappa_m = 0.0;                   // m, drag-to-thrust ratio C_T / C_L
  double C_L = 0.0;                       // N s^2 / rad^2, thrust f = C_L w^2
  double omega_max_rad_s = 0.0;           // rad/s, rotor speed at full command
  double rotor_inertia_kgm2 = 0.0;        // kg m^2, one rotor about its spin axis
  double tilt_limit_rad = 0.3490658503988659;  // rad, the 20 deg limit sleeves

  double thrust_max_N() const { return C_L * omega_max_rad_s * omega_max_rad_s; }
  double h_top_m() const { return top.p_pivot_B.z(); }
  double h_bottom_m() const { return -bottom.p_pivot_B.z(); }
};

// The vehicle of DESIGN.md with the paper's m and J; the MJCF in models/ holds the same values.
VehicleParams default_vehicle_params();

// Paper eq. (1): rotation of a frame relative to the fuselage, R = Rx(phi) Ry(theta).
Mat3 frame_rotation(double roll_rad, double pitch_rad);

// Inverse of eq. (1): hinge angles (roll phi, pitch theta) of a rotation R = Rx(phi) Ry(theta).
Vec2 hinge_angles_from_rotation(const Mat3& R_BF);

// Unit thrust axis of a frame in B: n = R e3 = (sin th, -sin ph cos th, cos ph cos th).
Vec3 thrust_axis_B(double roll_rad, double pitch_rad);

// Tilt and magnitude of a desired frame thrust vector F (in B): the inverse of
// F = T n(phi, theta). Returns (phi, theta, T); F must have F_z > 0.
Vec3 tilt_from_thrust_vector(const Vec3& F_B);

// Paper eq. (2)/(4): resultant thrust of one frame's rotors, in B.
Vec3 frame_thrust_B(const Mat3& R_BF, const std::array<double, 3>& thrust_N);

// Paper eq. (3)/(5): moment of one frame's rotors about its pivot, in B (thrust moments
// r_i x f_i e3 plus drag torques -spin * kappa * f_i e3).
Vec3 frame_moment_B(const FrameGeometry& frame, double kappa_m, const Mat3& R_BF,
                    const std::array<double, 3>& thrust_N);

// The exact wrench all six rotors apply to the whole vehicle, about its centre of mass
// (DESIGN.md "The wrench on the vehicle"): force and moment in B.
struct Wrench {
  Vec3 force_B = Vec3::Zero();   // N
  Vec3 torque_B = Vec3::Zero();  // N m
};
Wrench composite_rotor_wrench_B(const VehicleParams& p, const Mat3& R_BT, const Mat3& R_BBf,
                                const std::array<double, 6>& thrust_N);

// Paper eq. (7), body-level model: the moment that reaches the fuselage from the two
// resultant thrust vectors (pivot moments plus the frames' drag torques about B's z):
// tau_x = -h_t F_ty + h_b F_by, tau_y = h_t F_tx - h_b F_bx, tau_z = kappa (F_bz - F_tz).
Vec3 body_moment_paper_B(const VehicleParams& p, const Vec3& F_top_B, const Vec3& F_bottom_B);

// What the universal joints really pass to the fuselage beyond eq. (7) when the frame
// loops hold the frames still (DESIGN.md): the drag torque reaches the fuselage along
// c = Rx(phi) e3 with magnitude kappa T / cos(theta). Returns the difference
// (true - eq. 7) for both frames together, in B.
Vec3 joint_drag_correction_B(const VehicleParams& p, const Vec3& tilt_top, const Vec3& tilt_bottom);

// Paper eq. (6): I w_dot = -w x I w + M  ->  angular acceleration of B, in B.
Vec3 body_angular_acceleration_B(const Mat3& J_B, const Vec3& w_B, const Vec3& M_B);

// Paper eq. (8): m p_ddot = m g + R_WB (F_t + F_b)  ->  linear acceleration in W.
Vec3 body_linear_acceleration_W(double mass_kg, double gravity_m_s2, const Mat3& R_WB,
                                const Vec3& F_top_B, const Vec3& F_bottom_B);

// Z-Y-X Euler angles (the paper's convention): R_WB = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rotation_from_euler_zyx(double roll_rad, double pitch_rad, double yaw_rad);
Vec3 euler_zyx_from_rotation(const Mat3& R_WB);  // (roll, pitch, yaw)

}  // namespace dualhex::control
