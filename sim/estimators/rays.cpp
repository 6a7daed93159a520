#include "sim/estimators/rays.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace vservo::rays {

Ray viewing_ray(const Pose& world_T_camera, const Eigen::Vector2d& xn) {
  return {world_T_camera.translation(), (world_T_camera.linear() * Vec3(xn.x(), xn.y(), 1.0)).normalized()};
}

double depth_from_disparity(double baseline, double focal_px, double disparity_px) {
  if (disparity_px == 0.0) return std::numeric_limits<double>::infinity();
  return baseline * focal_px / disparity_px;
}

Vec3 back_project(const Pose& world_T_camera, const Eigen::Vector2d& xn, double depth) {
  return world_T_camera * Vec3(depth * xn.x(), depth * xn.y(), depth);
}

Closest closest_point(const Ray& a, const Ray& b) {
  // a.o + s a.d and b.o + t b.d with the connecting vector perpendicular to both
  const Vec3 w = a.origin - b.origin;
  const double c = a.direction.dot(b.direction);
  const double den = 1.0 - c * c;  // unit directions
  Closest out;
  if (den < 1e-12) {
    out.parallel = true;
    const Vec3 on_b = b.origin + b.direction * b.direction.dot(a.origin - b.origin);
    out.midpoint = 0.5 * (a.origin + on_b);
    out.gap = (a.origin - on_b).norm();
    return out;
  }
  const double d = a.direction.dot(w), e = b.direction.dot(w);
  const double s = (c * e - d) / den;
  const double t = (e - c * d) / den;
  const Vec3 pa = a.origin + s * a.direction, pb = b.origin + t * b.direction;
  out.midpoint = 0.5 * (pa + pb);
  out.gap = (pa - pb).norm();
  return out;
}

LeastSquares least_squares_point(const std::vector<Ray>& rays) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (const Ray& r : rays) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - r.direction * r.direction.transpose();
    A += P;
    b += P * r.origin;
  }
  LeastSquares out;
  if (rays.size() < 2) return out;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > hi * 1e-12)) return out;
  out.point = A.ldlt().solve(b);
  double sum = 0.0;
  for (const Ray& r : rays) {
    const Vec3 v = out.point - r.origin;
    sum += (v - r.direction * r.direction.dot(v)).squaredNorm();
  }
  out.rms = std::sqrt(sum / static_cast<double>(rays.size()));
  out.ok = true;
  return out;
}

double ray_angle(const Ray& a, const Ray& b) {
  return std::atan2(a.direction.cross(b.direction).norm(), a.direction.dot(b.direction));
}

}  // namespace vservo::rays
