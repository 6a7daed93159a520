#pragma once
// Pose of a known rigid target from its points' images: what the position-based and 2.5D
// schemes servo on, and where the image-based scheme's estimated depth comes from
// (docs/visual-servoing.md). An estimator is a component behind PoseEstimator; shipped: the
// Gauss-Newton minimisation of the reprojection error (ViSP's virtual visual servoing),
// started from the previous estimate or, for the first frame, from a linear solution.
//
// OpenCV's solvePnP is in calib3d, whose Debian package pulls Qt, GTK and GDAL into the
// simulator's first command; this estimator needs Eigen only (measured in the benchmark).

#include <string_view>

#include "sim/vs/features.hpp"

namespace vservo::vs {

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual std::string_view type() const = 0;  // the registry's name
  // (n target points in the target frame, m; their normalised undistorted images; a previous
  //  estimate or null) => c_T_o. False when there is no pose: fewer than 4 points, a
  //  degenerate configuration, or no convergence.
  virtual bool estimate(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n,
                        const Pose3* guess, Pose3& c_T_o) const = 0;
};

// Gauss-Newton on the stacked normalised reprojection error r = x(c_T_o P_i) - x_i: each step
// solves (J^T J) d = -J^T r with J_i = -L(x_i, y_i, Z_i) (a motion of the target by d is the
// camera's by -d) and updates c_T_o <- exp(d) c_T_o, until |d| < tolerance or the gradient
// J^T r is 1e-12 of |J| |r|. A step that would raise |r| is retried damped (Levenberg-
// Marquardt: J^T J's diagonal times 1 + damping), so noisy planar targets, whose cost is flat
// along a rotation, converge too. False after max_iterations.
// Without a guess: coplanar points (4 or more) start from the homography's pose, others (6 or
// more) from the direct linear transform.
class GaussNewtonPose final : public PoseEstimator {
 public:
  explicit GaussNewtonPose(int max_iterations = 1000, double tolerance = 1e-13)
      : max_iterations_(max_iterations), tolerance_(tolerance) {}
  std::string_view type() const override { return "gauss_newton"; }
  bool estimate(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n,
                const Pose3* guess, Pose3& c_T_o) const override;
  // The linear start alone (no refinement); false as estimate().
  static bool linear(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n, Pose3& c_T_o);

 private:
  int max_iterations_;
  double tolerance_;  // on |d| (m and rad)
};

// The rigid motion exp([xi]^) of a twist xi = (v, w) held for unit time (SE(3) exponential).
Pose3 se3_exp(const Vec6& xi);

}  // namespace vservo::vs
