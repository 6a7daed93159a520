#pragma once
// Joint values recovered from digital image coordinates (docs/model.md, section 3):
//   theta1 = atan2(J1 - J0, I1 - I0),  phi = atan2(J2 - J1, I2 - I1),  q2 = theta1 - phi
//   (or q2 by the inverse kinematics of O2 with the nominal lengths, positive root)
//   q3 = d1 - (K - K0) p2
// Angles are unwrapped to the branch nearest the previous value. `r` is the robot the
// controller knows (nominal lengths).

#include "sim/camera.hpp"

namespace vservo {

// angle in (-pi, pi] => the same angle + 2 pi k nearest to `near`
double unwrap(double angle, double near);

// (image points, previous joint values) => joint values (rad, rad, m)
Vec3 joints_from_image(const Robot& r, const Cameras& cams, const ImagePoints& ip,
                       const Vec3& previous);

}  // namespace vservo
