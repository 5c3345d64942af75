// The fixed-size vector and matrix types of the plant models (and of the controller, whose
// dualhex/controller/geometry.h takes them from here): plain Eigen, nothing else, so that
// physics/ depends on no other part of dualhex.
#pragma once

#include <Eigen/Core>

namespace dualhex::physics {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace dualhex::physics
