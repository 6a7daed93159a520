#include "sim/control/cartesian_velocity.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <stdexcept>

namespace vservo {

namespace {
// The task's rows: at most 6, so the step's matrices live on the stack.
using TaskVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxJoints>;
using TaskMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
}  // namespace

CartesianVelocityLaw::CartesianVelocityLaw(std::shared_ptr<const RobotModel> nominal,
                                           CartesianVelocityParams p)
    : nominal_(std::move(nominal)), p_(p) {
  if (!nominal_) throw std::invalid_argument("cartesian_velocity: no robot");
  if (p_.frame < 0 || p_.frame >= static_cast<int>(nominal_->frame_names().size()))
    throw std::invalid_argument("cartesian_velocity: no frame " + std::to_string(p_.frame));
  if (!(p_.lambda >= 0.0)) throw std::invalid_argument("cartesian_velocity: lambda < 0");
  if (!(p_.damping >= 0.0)) throw std::invalid_argument("cartesian_velocity: damping < 0");
}

std::shared_ptr<RobotData> CartesianVelocityLaw::make_data() const {
  return std::shared_ptr<RobotData>(nominal_->make_data());
}

void CartesianVelocityLaw::control(const Observation& o, double, ControlMemory& mem) const {
  if (!mem.law_data) mem.law_data = make_data();
  RobotData& d = *mem.law_data;
  const int m = rows();
  JointVec q, qd;
  measured_joints(o, q, qd);
  mem.e = o.ref.q - q;
  mem.edot = o.ref.qd - qd;

  // v_ref = v_ff + lambda err, world axes
  TaskVec v = p_.feed_forward ? TaskVec(nominal_->frame_jacobian(d, o.ref.q, p_.frame).topRows(m) * o.ref.qd)
                              : TaskVec(TaskVec::Zero(m));
  const Pose T_des = nominal_->frame_pose(d, o.ref.q, p_.frame);
  const Pose T = nominal_->frame_pose(d, q, p_.frame);
  v.head<3>() += p_.lambda * (T_des.translation() - T.translation());
  if (m == 6) {
    // the rotation from the frame to the desired one, in world axes: R_des = (R_des R^T) R
    const Eigen::AngleAxisd err(T_des.linear() * T.linear().transpose());
    v.tail<3>() += (p_.lambda * err.angle()) * err.axis();
  }

  const TaskJacobian J = nominal_->frame_jacobian(d, q, p_.frame).topRows(m);
  if (p_.damping > 0.0) {
    TaskMat A = J * J.transpose();
    A.diagonal().array() += p_.damping * p_.damping;
    mem.qd_ref = J.transpose() * A.ldlt().solve(v);
  } else {
    // least squares of minimum norm: exact for a square or redundant J of full rank
    const Eigen::CompleteOrthogonalDecomposition<TaskJacobian> cod(J);
    mem.qd_ref = cod.solve(v);
  }
}

}  // namespace vservo
