#include "sim/control/twist.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cstdio>

#include "sim/camera.hpp"

namespace vservo {

void frame_twist_to_joints(const RobotModel& nominal, RobotData& d, int frame,
                           const Eigen::Matrix<double, 6, 1>& xi, const JointVec& q, double damping,
                           JointVec& qd_ref) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const FrameJacobian J = nominal.frame_jacobian(d, q, frame);
  if (damping > 0.0) {
    Mat6 A = J * J.transpose();
    A.diagonal().array() += damping * damping;
    qd_ref = J.transpose() * A.ldlt().solve(xi);
  } else if (J.cols() == 6 && J.isIdentity(0.0)) {
    qd_ref = xi;  // a free body: its joint velocity is its twist
  } else if (J.cols() == 6) {
    const Eigen::PartialPivLU<Mat6> lu(J);
    qd_ref = lu.solve(xi);
  } else {
    const Eigen::CompleteOrthogonalDecomposition<FrameJacobian> cod(J);
    qd_ref = cod.solve(xi);
  }
}

void check_joint_ranges(const std::vector<JointLimits>& limits, const JointVec& q) {
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = limits[static_cast<std::size_t>(i)];
    if (q[i] < lim.lower || q[i] > lim.upper) {
      char what[160];
      std::snprintf(what, sizeof what, "joint %d at %.6g is outside its range [%.6g, %.6g]", i + 1, q[i], lim.lower,
                    lim.upper);
      throw ModelFailure(what);
    }
  }
}

}  // namespace vservo
