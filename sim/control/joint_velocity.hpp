#pragma once
// Joint-space velocity law (docs/control-laws.md): qd_ref = qd_des + lambda e per joint, the
// error e in each joint's source space as the thesis PD takes it, clamped to a speed bound.

#include "sim/control/law.hpp"

namespace vservo {

struct JointVelocityParams {
  JointVec lambda;        // 1/s, per joint
  JointVec max_velocity;  // |qd_ref| bound, rad/s or m/s; empty: none
  bool feed_forward = true;  // add the reference's qd_des
};

class JointVelocityLaw final : public ControlLaw {
 public:
  explicit JointVelocityLaw(JointVelocityParams p) : p_(std::move(p)) {}
  const JointVelocityParams& params() const { return p_; }

  std::string_view type() const override { return "joint_velocity"; }
  Command command() const override { return Command::joint_velocity; }
  // (observation: source, q_des_img, q_img, ref, q_sens, qd_sens, qd_vel) => memory: e (camera:
  //  q_des_img - q_img; sensor: q_des - q_sens), edot (= qd_des - measured qd), qd_ref
  void control(const Observation& o, double dt, ControlMemory& mem) const override;

 private:
  JointVelocityParams p_;
};

}  // namespace vservo
