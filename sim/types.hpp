#pragma once
// Fixed-size Eigen types used throughout the step (no heap allocation per step).

#include <Eigen/Core>

namespace vservo {
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
}  // namespace vservo
