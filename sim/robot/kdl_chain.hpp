#pragma once
// A general serial chain through Orocos KDL (docs/robots.md): kinematics, Jacobians and
// dynamics of a KDL::Chain, with per-joint limits and Coulomb friction. Made from a URDF
// (io/robot_description.hpp) or from a Denavit-Hartenberg table (make_dh_robot below).
//
// Frames are the chain's segments, by name; the tool frame is the last segment. A segment's
// frame is KDL's tip frame of that segment (for a URDF chain: the child link's frame).

#include <kdl/chain.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/robot/robot.hpp"

namespace vservo {

class KdlChainRobot final : public RobotModel {
 public:
  // limits, friction: one per joint (empty: unlimited, frictionless). Joints are taken with
  // KDL's scale 1 and offset 0 (as kdl_parser and make_dh_robot build them).
  // Throws std::invalid_argument for no joint, more than kMaxJoints, or mismatched sizes.
  explicit KdlChainRobot(KDL::Chain chain, std::vector<JointLimits> limits = {},
                         std::vector<double> friction = {},
                         const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));

  std::string_view type() const override { return "kdl_chain"; }
  int dof() const override { return static_cast<int>(kinds_.size()); }
  JointKind joint_kind(int i) const override { return kinds_.at(i); }
  std::string joint_name(int i) const override;
  JointLimits joint_limits(int i) const override { return limits_.at(i); }
  const std::vector<std::string>& frame_names() const override { return frames_; }

  std::unique_ptr<RobotData> make_data() const override;

  Pose frame_pose(RobotData& d, const JointVec& q, int frame) const override;
  FrameJacobian frame_jacobian(RobotData& d, const JointVec& q, int frame) const override;
  JointMat mass_matrix(RobotData& d, const JointVec& q) const override;
  JointVec bias_forces(RobotData& d, const JointVec& q, const JointVec& qd) const override;
  JointVec friction_forces(const JointVec& qd) const override;
  JointVec forward_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& tau) const override;
  JointVec inverse_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                            const JointVec& qdd) const override;

  // KDL's Levenberg-Marquardt solver (ChainIkSolverPos_LMA, unit weights, eps 1e-12) on the
  // chain up to `frame`, from the seed, and where its answer leaves a joint's range KDL's
  // Newton-Raphson with the joints clamped to their ranges (ChainIkSolverPos_NR_JL); converged: residual below 1e-6 m and 1e-6 rad (KDL's
  // rotation error, an arccosine of the trace, resolves no finer near zero).
  bool inverse_kinematics(RobotData& d, int frame, const Pose& target, const JointVec& seed,
                          JointVec& q, IkResidual& residual) const override;

  // Per segment S: S.mass (kg), S.com_x, S.com_y, S.com_z (m, in S's frame), and S.length
  // (m, |translation of S's f_tip|, for segments where it is not zero). A mass or COM offset
  // keeps the inertia about the COM; a length offset scales the translation along itself
  // (and moves a joint placed at the segment's tip with it, as kdl_parser places them).
  std::vector<std::string> parameter_names() const override { return params_; }
  double parameter(std::string_view name) const override;
  std::shared_ptr<const RobotModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const override;

  // The same chain with joints held at fixed values (joint index, rad or m): each becomes a
  // fixed joint at that value, its link's inertia kept (a locked wrist). Throws
  // std::invalid_argument for an index out of range or every joint locked.
  std::shared_ptr<const KdlChainRobot> locked(const std::vector<std::pair<int, double>>& joints) const;

  const KDL::Chain& chain() const { return chain_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  double friction(int i) const { return friction_.at(i); }

 private:
  KDL::Chain chain_;
  std::vector<JointLimits> limits_;
  std::vector<double> friction_;  // Coulomb b_i, N m or N
  Eigen::Vector3d gravity_;       // m/s^2, world axes
  std::vector<std::string> frames_;
  std::vector<JointKind> kinds_;
  std::vector<std::string> params_;
};

// One row of a Denavit-Hartenberg table, with the link's inertial data.
//   standard DH (Denavit-Hartenberg 1955, Paul, Corke's "standard"): link frame i from i-1 is
//     Rz(theta + q) Tz(d) Tx(a) Rx(alpha), joint i about z_{i-1} (KDL::Frame::DH);
//   modified DH (Craig 1989): frame i from i-1 is Rx(alpha) Tx(a) Rz(theta + q) Tz(d), joint i
//     about z_i; a and alpha are then Craig's a_{i-1}, alpha_{i-1} (KDL::Frame::DH_Craig1989).
// For a prismatic joint q adds to d. com and inertia are in link frame i.
struct DhJoint {
  JointKind kind = JointKind::revolute;
  double a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0;  // m, rad, m, rad
  double mass = 0.0;                                  // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // m, link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2, about the COM, link frame axes
  JointLimits limits;
  double friction = 0.0;  // Coulomb b, N m or N
  std::string name;       // segment (frame) name; empty: "link<i>", i from 1
};

enum class DhConvention { standard, modified };

// The chain of the table (joint i of segment i named "joint<i>"); throws
// std::invalid_argument as KdlChainRobot does.
std::shared_ptr<const KdlChainRobot> make_dh_robot(
    const std::vector<DhJoint>& joints, DhConvention convention = DhConvention::standard,
    const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));

}  // namespace vservo
