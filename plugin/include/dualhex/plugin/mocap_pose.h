// Moves a mocap body (the reference ghost of the scenes) to a pose: position in W, attitude
// as Z-Y-X Euler angles. Shared by every vehicle's controller callback.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include "dualhex/controller/geometry.h"

namespace dualhex::plugin {

inline void set_mocap_pose(mjData* d, int mocap_id, const control::Vec3& p_W, const double euler_rad[3]) {
  const Eigen::Quaterniond q(control::rotation_from_euler_zyx(euler_rad[0], euler_rad[1], euler_rad[2]));
  for (int j = 0; j < 3; ++j) d->mocap_pos[3 * mocap_id + j] = p_W[j];
  d->mocap_quat[4 * mocap_id] = q.w();
  d->mocap_quat[4 * mocap_id + 1] = q.x();
  d->mocap_quat[4 * mocap_id + 2] = q.y();
  d->mocap_quat[4 * mocap_id + 3] = q.z();
}

}  // namespace dualhex::plugin
