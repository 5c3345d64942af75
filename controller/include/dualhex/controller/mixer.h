// Per-frame mixer: [collective thrust, torque about frame x, torque about frame y] -> the
// frame's three rotor thrusts.
//
// The forward map is [T, tau_x, tau_y] = E f with E = [[1,1,1],[y1,y2,y3],[-x1,-x2,-x3]]
// (tau = sum r_i x f_i e3), invertible for three rotors at 120 deg. Two modes:
//  - exact: f = E^-1 [T, tau_x, tau_y].
//  - paper: the literal matrix of the paper's eq. (12) (DESIGN.md: eq. 10), with its output
//    coefficient k and yaw column, applied to [z'', theta'', phi'', psi''] built from the
//    same request; with k = 1 it equals the exact inverse (the paper's matrix is E^-1 with
//    its columns rescaled), which a test checks.
// Desaturation rule (thrust limits [f_min, f_max]): the tilt torques have priority over the
// collective. If the torque part alone spans more than f_max - f_min it is scaled down;
// then the collective is shifted so that every rotor is within limits.
#pragma once

#include <array>

#include <Eigen/Core>

#include "dualhex/controller/geometry.h"

namespace dualhex::control {

enum class MixerMode { kExact = 0, kPaper = 1 };

struct MixerSettings {
  MixerMode mode = MixerMode::kExact;
  double paper_k = 1.0;        // the paper's output coefficient k (dimensionless here)
  double thrust_min_N = 0.05;  // idle: rotors keep spinning
};

struct MixerResult {
  std::array<double, 3> thrust_N{};
  double torque_scale = 1.0;     // < 1: torque request cut
  double collective_shift_N = 0.0;  // per rotor; != 0: collective moved to fit the limits
  bool saturated() const { return torque_scale < 1.0 || collective_shift_N != 0.0; }
};

// E for a frame (see above).
Eigen::Matrix3d frame_effectiveness(const FrameGeometry& f);

// The paper's literal eq. (12) matrix for the top (is_top) or bottom frame: rows u1..u3 or
// u4..u6, columns [z'', theta'', phi'', psi''].
Eigen::Matrix<double, 3, 4> paper_mixer_matrix(bool is_top);

// Column scales that turn [T, tau_x, tau_y, yaw] into the paper's inputs for a frame at
// arm length d: z'' = T/3, theta'' = tau_y / (1.5 d), phi'' = tau_x / (sqrt3 d), psi'' = yaw.
Eigen::Vector4d paper_inputs(double thrust_N, double tau_x_Nm, double tau_y_Nm, double yaw_per_rotor_N,
                             double arm_m);

MixerResult mix_frame(const FrameGeometry& f, bool is_top, const MixerSettings& s, double thrust_max_N,
                      double thrust_N, double tau_x_Nm, double tau_y_Nm);

}  // namespace dualhex::control
