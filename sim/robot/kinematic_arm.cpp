#include "sim/robot/kinematic_arm.hpp"

#include <stdexcept>
#include <string>

namespace vservo {

namespace {
[[noreturn]] void no_dynamics(const RobotModel& r, const char* what) {
  throw std::logic_error(std::string(r.type()) + " is kinematic here (robot.kinematic): no " + what);
}
}  // namespace

KinematicArm::KinematicArm(std::shared_ptr<const RobotModel> arm) : arm_(std::move(arm)) {
  if (!arm_) throw std::invalid_argument("kinematic arm: no robot");
}

JointMat KinematicArm::mass_matrix(RobotData&, const JointVec&) const { no_dynamics(*this, "mass matrix"); }
JointVec KinematicArm::bias_forces(RobotData&, const JointVec&, const JointVec&) const {
  no_dynamics(*this, "bias forces");
}
JointVec KinematicArm::friction_forces(const JointVec&) const { no_dynamics(*this, "friction"); }
JointVec KinematicArm::forward_dynamics(RobotData&, const JointVec&, const JointVec&, const JointVec&) const {
  no_dynamics(*this, "forward dynamics");
}
JointVec KinematicArm::inverse_dynamics(RobotData&, const JointVec&, const JointVec&, const JointVec&) const {
  no_dynamics(*this, "inverse dynamics");
}

std::shared_ptr<const RobotModel> KinematicArm::with_offsets(const std::vector<ParameterOffset>& offsets) const {
  return std::make_shared<KinematicArm>(arm_->with_offsets(offsets));
}

}  // namespace vservo
