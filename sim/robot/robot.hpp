#pragma once
// A robot behind one interface: joint count and kinds, named frames, forward kinematics and
// frame Jacobians, mass matrix, bias forces, forward and inverse dynamics, joint limits, and
// the "true" robot made from the nominal one by parameter offsets (docs/architecture.md).
//
// Model/data split as in Pinocchio: a RobotModel is immutable and shared between runs and
// threads; the scratch space its computations need lives in a RobotData the model makes, one
// per run. Joint vectors have a fixed capacity (kMaxJoints), so a step allocates nothing.

#include <Eigen/Geometry>

#include <limits>
#include <stdexcept>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/types.hpp"

namespace vservo {

// Rows: linear velocity of the frame's origin (m/s), then angular velocity (rad/s), both in
// world axes; one column per joint.
using FrameJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;
using Pose = Eigen::Isometry3d;  // a frame in the world: x_world = pose * x_frame, m

enum class JointKind { revolute, prismatic };

struct JointLimits {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double lower = -kNone, upper = kNone;  // position, rad or m
  double velocity = kNone;               // |qd|, rad/s or m/s
  double effort = kNone;                 // |tau|, N m or N
};

// One parameter of a robot offset from its nominal value: the true robot of a run (the
// thesis' link-length error, generalised). Names are the backend's (parameter_names()).
struct ParameterOffset {
  std::string name;
  double delta = 0.0;  // in the parameter's unit (m, kg, kg m^2)
};

struct RobotData {
  virtual ~RobotData() = default;
};

class RobotModel {
 public:
  virtual ~RobotModel() = default;

  virtual std::string_view type() const = 0;  // the registry's name of the backend
  virtual int dof() const = 0;
  virtual JointKind joint_kind(int i) const = 0;
  virtual std::string joint_name(int i) const = 0;
  virtual JointLimits joint_limits(int i) const = 0;

  // Named frames (links, tool, marks); an index into this list names a frame below.
  virtual const std::vector<std::string>& frame_names() const = 0;
  int frame_index(std::string_view name) const {
    const auto& f = frame_names();
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f[i] == name) return static_cast<int>(i);
    return -1;
  }

  virtual std::unique_ptr<RobotData> make_data() const = 0;

  // q => the pose of frame `frame` in the world
  virtual Pose frame_pose(RobotData& d, const JointVec& q, int frame) const = 0;
  // q => d(origin velocity, angular velocity)/d qd of frame `frame`, world axes (6 x dof)
  virtual FrameJacobian frame_jacobian(RobotData& d, const JointVec& q, int frame) const = 0;

  // q => M (dof x dof, kg m^2, kg m, kg), symmetric positive definite
  virtual JointMat mass_matrix(RobotData& d, const JointVec& q) const = 0;
  // (q, qd) => C(q, qd) qd + g(q): Coriolis, centrifugal and gravity terms, N m or N
  virtual JointVec bias_forces(RobotData& d, const JointVec& q, const JointVec& qd) const = 0;
  // qd => joint friction, N m or N (zero for a frictionless robot)
  virtual JointVec friction_forces(const JointVec& qd) const = 0;
  // (q, qd, tau) => qdd = M^-1 (tau - bias - friction)
  virtual JointVec forward_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                                    const JointVec& tau) const = 0;
  // (q, qd, qdd) => tau = M qdd + bias + friction (recursive Newton-Euler where the backend
  // has it: an independent computation of the same quantity)
  virtual JointVec inverse_dynamics(RobotData& d, const JointVec& q, const JointVec& qd,
                                    const JointVec& qdd) const = 0;

  // A kinematic (velocity-controlled) robot has no dynamics: the commanded joint velocity is
  // its velocity, and integrate() moves it exactly over a step. Its dynamics functions throw
  // std::logic_error. Every other robot integrates its dynamics in the engine's integrator.
  virtual bool kinematic() const { return false; }
  // (q, qd held over dt) => q after dt; kinematic robots only
  virtual JointVec integrate(const JointVec& q, const JointVec& qd, double dt) const {
    return q + dt * qd;
  }

  // (target pose of `frame`, seed) => q with frame_pose(q, frame) = target, the joints before
  // the frame solved from the seed, the others kept at the seed's values. Returns the
  // position (m) and rotation (rad) residual of the solution in `residual`, and whether it met
  // the backend's tolerance. A backend without inverse kinematics throws std::logic_error.
  struct IkResidual {
    double position = 0.0, rotation = 0.0;
  };
  virtual bool inverse_kinematics(RobotData& d, int frame, const Pose& target, const JointVec& seed,
                                  JointVec& q, IkResidual& residual) const;

  // Parameters a scenario may offset for the true robot, and their nominal values.
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual double parameter(std::string_view name) const = 0;
  // The same robot with the given parameters offset; throws std::invalid_argument naming
  // an unknown parameter.
  virtual std::shared_ptr<const RobotModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const = 0;
};

inline bool RobotModel::inverse_kinematics(RobotData&, int, const Pose&, const JointVec&, JointVec&,
                                           IkResidual&) const {
  throw std::logic_error(std::string(type()) + ": no inverse kinematics");
}

}  // namespace vservo
