#pragma once
// A robot frame's twist as joint velocities, through the NOMINAL robot's Jacobian: what every
// Cartesian-velocity law (the visual servo, the stereo skills) hands the inner joint loop.

#include <vector>

#include "sim/robot/robot.hpp"

namespace vservo {

// (the frame's twist xi = (velocity of its origin, angular velocity), world axes; joints q)
// => qd_ref with J(q) qd_ref = xi: a free body's identity Jacobian taken as it is, LU for six
// joints, the minimum-norm solution otherwise, damped least squares when damping > 0.
void frame_twist_to_joints(const RobotModel& nominal, RobotData& d, int frame,
                           const Eigen::Matrix<double, 6, 1>& xi, const JointVec& q, double damping,
                           JointVec& qd_ref);

// A measured joint past its range (where the robot's description gives one): the arm cannot
// follow the law. Throws ModelFailure naming the joint, its value and its range.
void check_joint_ranges(const std::vector<JointLimits>& limits, const JointVec& q);

}  // namespace vservo
