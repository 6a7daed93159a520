#pragma once
// SCARA forward and inverse kinematics (docs/model.md, section 1).
// Frames: base frame B, z up; O1 elbow axis, O2 prismatic axis, O3 end point.

#include "sim/model.hpp"

namespace vservo {

struct JointOrigins {
  Vec3 O1;  // elbow axis on the top plane, m (B)
  Vec3 O2;  // prismatic axis on the top plane, m (B)
  Vec3 O3;  // end point, m (B)
  double cos_q2 = 1.0, sin_q2 = 0.0;  // of the pose: the dynamics reuse them
};

// q (rad, rad, m) => O1, O2, O3
JointOrigins forward_kinematics(const Robot& r, const Vec3& q);

// end point p (m, B) => q, positive elbow root q2 = +acos(.); false if p is out of reach
bool inverse_kinematics(const Robot& r, const Vec3& p, Vec3& q);

// Jacobian dO3/dq (3x3), rows x, y, z
Mat3 jacobian(const Robot& r, const Vec3& q);

}  // namespace vservo
