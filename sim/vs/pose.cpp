#include "sim/vs/pose.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace vservo::vs {

namespace {
constexpr int kMaxPoints = 64;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxPoints, 1>;

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// The rotation nearest M (Frobenius), det +1.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Coplanar points: the homography from plane coordinates (a, b) to the image, its pose.
bool from_homography(const Eigen::Vector3d* P, const Eigen::Vector2d* x, int n,
                     const Pose3& o_T_plane, Pose3& c_T_o) {
  Eigen::MatrixXd A(2 * n, 9);
  const Pose3 plane_T_o = o_T_plane.inverse(Eigen::Isometry);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q = plane_T_o * P[i];
    const double a = q.x(), b = q.y(), u = x[i].x(), v = x[i].y();
    A.row(2 * i) << a, b, 1, 0, 0, 0, -u * a, -u * b, -u;
    A.row(2 * i + 1) << 0, 0, 0, a, b, 1, -v * a, -v * b, -v;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d H;
  H << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8];
  // H ~ [r1 r2 t]: scale by the mean length of the rotation's columns, t in front
  double s = 2.0 / (H.col(0).norm() + H.col(1).norm());
  if (!std::isfinite(s)) return false;
  if (H(2, 2) * s < 0) s = -s;
  const Eigen::Vector3d r1 = s * H.col(0), r2 = s * H.col(1);
  Eigen::Matrix3d R;
  R << r1, r2, r1.cross(r2);
  Pose3 c_T_plane = Pose3::Identity();
  c_T_plane.linear() = nearest_rotation(R);
  c_T_plane.translation() = s * H.col(2);
  c_T_o = c_T_plane * plane_T_o;
  return true;
}

// General points: the 3 x 4 projection [R t] up to scale.
bool from_dlt(const Eigen::Vector3d* P, const Eigen::Vector2d* x, int n, Pose3& c_T_o) {
  if (n < 6) return false;
  Eigen::MatrixXd A(2 * n, 12);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d X(P[i].x(), P[i].y(), P[i].z(), 1.0);
    A.row(2 * i) << X.transpose(), Eigen::RowVector4d::Zero(), -x[i].x() * X.transpose();
    A.row(2 * i + 1) << Eigen::RowVector4d::Zero(), X.transpose(), -x[i].y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 12, 1> p = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> M;
  M << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  double s = 1.0 / std::cbrt(M.leftCols<3>().determinant());
  if (!std::isfinite(s)) return false;
  c_T_o = Pose3::Identity();
  c_T_o.linear() = nearest_rotation(s * M.leftCols<3>());
  c_T_o.translation() = s * M.col(3);
  return true;
}
}  // namespace

Pose3 se3_exp(const Vec6& xi) {
  const Eigen::Vector3d v = xi.head<3>(), w = xi.tail<3>();
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  double B, C;  // (1 - cos th) / th^2, (th - sin th) / th^3
  if (th < 1e-3) {
    const double t2 = th * th;
    B = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    C = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    B = (1.0 - std::cos(th)) / (th * th);
    C = (th - std::sin(th)) / (th * th * th);
  }
  Pose3 T = Pose3::Identity();
  T.linear() = th > 0.0 ? Eigen::AngleAxisd(th, w / th).toRotationMatrix() : Eigen::Matrix3d::Identity();
  T.translation() = (Eigen::Matrix3d::Identity() + B * W + C * W * W) * v;
  return T;
}

bool GaussNewtonPose::linear(const Eigen::Vector3d* P, const Eigen::Vector2d* x, int n, Pose3& c_T_o) {
  if (n < 4 || n > kMaxPoints) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += P[i];
  mean /= n;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) S += (P[i] - mean) * (P[i] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev[1] > 0.0)) return false;            // collinear
  if (ev[0] <= 1e-18 * ev[2]) {
    Pose3 o_T_plane = Pose3::Identity();  // plane axes: the two largest directions, normal last
    Eigen::Matrix3d R;
    R << es.eigenvectors().col(2), es.eigenvectors().col(1), es.eigenvectors().col(2).cross(es.eigenvectors().col(1));
    o_T_plane.linear() = R;
    o_T_plane.translation() = mean;
    return from_homography(P, x, n, o_T_plane, c_T_o);
  }
  return from_dlt(P, x, n, c_T_o);
}

bool GaussNewtonPose::estimate(const Eigen::Vector3d* P, const Eigen::Vector2d* x, int n,
                               const Pose3* guess, Pose3& c_T_o) const {
  if (n < 4 || n > kMaxPoints) return false;
  Pose3 T;
  if (guess)
    T = *guess;
  else if (!linear(P, x, n, T))
    return false;
  Rows r(2 * n);
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 2 * kMaxPoints, 6> J(2 * n, 6);
  // (pose) => r, and J when asked; false: a point behind the camera
  const auto residual = [&](const Pose3& Q, bool jacobian) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d Pc = Q * P[i];
      if (!(Pc.z() > 0.0)) return false;
      const Eigen::Vector2d xi(Pc.x() / Pc.z(), Pc.y() / Pc.z());
      r.segment<2>(2 * i) = xi - x[i];
      if (jacobian) J.middleRows<2>(2 * i) = -point_interaction(xi.x(), xi.y(), Pc.z());
    }
    return true;
  };
  if (!residual(T, true)) return false;
  double cost = r.squaredNorm();
  double damping = 0.0;  // Levenberg-Marquardt's, relative to J^T J's diagonal: 0 is Gauss-Newton
  for (int it = 0; it < max_iterations_; ++it) {
    const Eigen::Matrix<double, 6, 6> N = J.transpose() * J;
    const Vec6 g = J.transpose() * r;
    // stationary: the gradient is nothing against the sizes it is made of
    if (g.norm() <= 1e-12 * std::sqrt(N.trace()) * (std::sqrt(cost) + 1e-300)) break;
    Eigen::Matrix<double, 6, 6> A = N;
    A.diagonal() *= 1.0 + damping;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
    if (ldlt.info() != Eigen::Success) return false;
    const Vec6 d = -ldlt.solve(g);
    if (!d.allFinite()) return false;
    const Pose3 next = se3_exp(d) * T;
    const Rows r_keep = r;
    if (residual(next, false) && r.squaredNorm() <= cost) {
      T = next;
      cost = r.squaredNorm();
      residual(T, true);
      damping *= 0.1;
      if (d.norm() < tolerance_) break;
    } else {
      r = r_keep;
      damping = damping == 0.0 ? 1e-4 : 10.0 * damping;
      if (damping > 1e12) return false;
    }
    if (it + 1 == max_iterations_) return false;
  }
  c_T_o = T;
  return true;
}

}  // namespace vservo::vs
