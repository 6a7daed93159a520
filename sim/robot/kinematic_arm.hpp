#pragma once
// Any robot as a kinematic (velocity-resolved) one (`robot.kinematic: true`, docs/robots.md):
// its joints follow the commanded joint velocities exactly, as a stiff position-controlled arm
// tracks its joint targets (Koch's Meka arm through its joint controllers). Kinematics,
// Jacobians, limits and inverse kinematics are the wrapped robot's; its dynamics are not
// used (each dynamics function throws std::logic_error).

#include <memory>

#include "sim/robot/robot.hpp"

namespace vservo {

class KinematicArm final : public RobotModel {
 public:
  explicit KinematicArm(std::shared_ptr<const RobotModel> arm);
  const RobotModel& wrapped() const { return *arm_; }

  std::string_view type() const override { return arm_->type(); }
  int dof() const override { return arm_->dof(); }
  JointKind joint_kind(int i) const override { return arm_->joint_kind(i); }
  std::string joint_name(int i) const override { return arm_->joint_name(i); }
  JointLimits joint_limits(int i) const override { return arm_->joint_limits(i); }
  const std::vector<std::string>& frame_names() const override { return arm_->frame_names(); }
  std::unique_ptr<RobotData> make_data() const override { return arm_->make_data(); }
  Pose frame_pose(RobotData& d, const JointVec& q, int frame) const override {
    return arm_->frame_pose(d, q, frame);
  }
  FrameJacobian frame_jacobian(RobotData& d, const JointVec& q, int frame) const override {
    return arm_->frame_jacobian(d, q, frame);
  }
  bool inverse_kinematics(RobotData& d, int frame, const Pose& target, const JointVec& seed, JointVec& q,
                          IkResidual& residual) const override {
    return arm_->inverse_kinematics(d, frame, target, seed, q, residual);
  }

  JointMat mass_matrix(RobotData& d, const JointVec& q) const override;
  JointVec bias_forces(RobotData& d, const JointVec& q, const JointVec& qd) const override;
  JointVec friction_forces(const JointVec& qd) const override;
  JointVec forward_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& tau) const override;
  JointVec inverse_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& qdd) const override;

  bool kinematic() const override { return true; }
  // q + dt qd: the joint velocity held over the step
  JointVec integrate(const JointVec& q, const JointVec& qd, double dt) const override { return q + dt * qd; }

  std::vector<std::string> parameter_names() const override { return arm_->parameter_names(); }
  double parameter(std::string_view name) const override { return arm_->parameter(name); }
  std::shared_ptr<const RobotModel> with_offsets(const std::vector<ParameterOffset>& offsets) const override;

 private:
  std::shared_ptr<const RobotModel> arm_;
};

}  // namespace vservo
