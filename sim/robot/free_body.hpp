#pragma once
// A kinematic free-flying rigid body (docs/control-laws.md): a camera or tool moved by a
// commanded twist, as ViSP's vpSimulatorCamera. No dynamics: the commanded velocity is the
// body's velocity, and integrate() moves it exactly over a step.
//
// Coordinates, 6 "joints" x y z (prismatic, m) then rx ry rz (revolute, rad):
//   q  = (t, theta u): the body's origin in the world, and the rotation vector of its
//        orientation R in the world (R = exp([theta u]x)),
//   qd = (v, w): its twist in world axes, the velocity of its origin and its angular velocity.
// qd is not dq/dt for the rotation (d(theta u)/dt != w): it is the twist itself, so the one
// frame "body" has frame_jacobian = I (6 x 6), and velocity laws command it directly.

#include "sim/robot/robot.hpp"

namespace vservo {

class FreeBody final : public RobotModel {
 public:
  static constexpr int kJoints = 6;

  std::string_view type() const override { return "free_body"; }
  int dof() const override { return kJoints; }
  JointKind joint_kind(int i) const override;
  std::string joint_name(int i) const override;
  JointLimits joint_limits(int) const override { return {}; }  // unlimited
  const std::vector<std::string>& frame_names() const override;  // "body"

  std::unique_ptr<RobotData> make_data() const override;  // the last pose, kept

  // q => (R, t); frame 0 only
  Pose frame_pose(RobotData& d, const JointVec& q, int frame) const override;
  // => I (6 x 6): qd is the twist in world axes
  FrameJacobian frame_jacobian(RobotData& d, const JointVec& q, int frame) const override;

  // No dynamics: each throws std::logic_error("free_body is kinematic: ...").
  JointMat mass_matrix(RobotData& d, const JointVec& q) const override;
  JointVec bias_forces(RobotData& d, const JointVec& q, const JointVec& qd) const override;
  JointVec friction_forces(const JointVec& qd) const override;
  JointVec forward_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& tau) const override;
  JointVec inverse_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& qdd) const override;

  bool kinematic() const override { return true; }
  // (q, world twist qd at q) => q after dt with the BODY-frame twist (R^T v, R^T w) held
  // constant: T <- T exp(dt [v_body]^), the exact SE(3) exponential. The rotation vector is
  // the one of angle in [0, pi], or its other branch (angle in [pi, 2 pi), axis reversed)
  // when that one is nearer q's: continuous across angle pi.
  JointVec integrate(const JointVec& q, const JointVec& qd, double dt) const override;

  // No parameters: a non-empty offset list throws std::invalid_argument naming the first.
  std::vector<std::string> parameter_names() const override { return {}; }
  double parameter(std::string_view name) const override;
  std::shared_ptr<const RobotModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const override;
};

// The rotation of a rotation vector r = theta u (any angle): exp([r]x).
Mat3 rotation_from_vector(const Vec3& r);

// The exponential of the twist (rho, phi) (phi rotation vector, rad; rho m):
//   R = exp([phi]x),  p = V rho,  V = I + B [phi]x + C [phi]x^2,
//   B = (1 - cos th) / th^2 = (sin(th/2) / (th/2))^2 / 2,  C = (th - sin th) / th^3,  th = |phi|.
Pose se3_exp(const Vec3& rho, const Vec3& phi);

}  // namespace vservo
