#include "dualhex/controller/mixer.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace dualhex::control {

Eigen::Matrix3d frame_effectiveness(const FrameGeometry& f) {
  Eigen::Matrix3d E;
  for (int i = 0; i < 3; ++i) {
    E(0, i) = 1.0;
    E(1, i) = f.r_rotor_F[i].y();
    E(2, i) = -f.r_rotor_F[i].x();
  }
  return E;
}

Eigen::Matrix<double, 3, 4> paper_mixer_matrix(bool is_top) {
  Eigen::Matrix<double, 3, 4> M;
  if (is_top) {
    M << 1, -0.5, 1, -1,
         1, 1, 0, -1,
         1, -0.5, -1, -1;
  } else {
    M << 1, -1, 0, 1,
         1, 0.5, 1, 1,
         1, 0.5, -1, 1;
  }
  return M;
}

Eigen::Vector4d paper_inputs(double thrust_N, double tau_x_Nm, double tau_y_Nm, double yaw_per_rotor_N,
                             double arm_m) {
  return Eigen::Vector4d(thrust_N / 3.0, tau_y_Nm / (1.5 * arm_m), tau_x_Nm / (std::sqrt(3.0) * arm_m),
                         yaw_per_rotor_N);
}

namespace {
double arm_length(const FrameGeometry& f) { return f.r_rotor_F[0].norm(); }
}  // namespace

MixerResult mix_frame(const FrameGeometry& f, bool is_top, const MixerSettings& s, double thrust_max_N,
                      double thrust_N, double tau_x_Nm, double tau_y_Nm) {
  // Split into the collective part (T/3 each) and the torque part, computed in the chosen mode.
  Eigen::Vector3d f_torque;
  double collective;
  if (s.mode == MixerMode::kExact) {
    const Eigen::Matrix3d E_inv = frame_effectiveness(f).inverse();
    f_torque = E_inv * Eigen::Vector3d(0.0, tau_x_Nm, tau_y_Nm);
    collective = thrust_N / 3.0;
  } else {
    // Yaw is already in the frame's collective (the top/bottom split of the allocation),
    // so the psi'' column is driven with zero here.
    const Eigen::Matrix<double, 3, 4> M = s.paper_k * paper_mixer_matrix(is_top);
    const Eigen::Vector4d in = paper_inputs(0.0, tau_x_Nm, tau_y_Nm, 0.0, arm_length(f));
    f_torque = M * in;
    collective = s.paper_k * thrust_N / 3.0;
  }
  MixerResult r;
  const double span = f_torque.maxCoeff() - f_torque.minCoeff();
  const double room = thrust_max_N - s.thrust_min_N;
  if (span > room) {
    r.torque_scale = room / span;
    f_torque *= r.torque_scale;
  }
  Eigen::Vector3d thrust = f_torque.array() + collective;
  const double over = thrust.maxCoeff() - thrust_max_N;
  const double under = s.thrust_min_N - thrust.minCoeff();
  if (over > 0.0) r.collective_shift_N = -over;
  else if (under > 0.0) r.collective_shift_N = under;
  thrust.array() += r.collective_shift_N;
  for (int i = 0; i < 3; ++i) r.thrust_N[i] = std::clamp(thrust[i], s.thrust_min_N, thrust_max_N);
  return r;
}

}  // namespace dualhex::control
