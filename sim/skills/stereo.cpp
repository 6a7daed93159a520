#include "sim/skills/stereo.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace vservo::skills {

namespace {

// The two planes through c that an image point (x, y) of the camera gives: A (P - c) = 0.
Mat23 planes(const StereoCamera& cam, const Vec2& x) {
  Mat23 A;
  A.row(0) = cam.R.row(0) - x[0] * cam.R.row(2);
  A.row(1) = cam.R.row(1) - x[1] * cam.R.row(2);
  return A;
}

}  // namespace

Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Vec2 project(const StereoCamera& cam, const Vec3& P) {
  const Vec3 X = cam.R * (P - cam.c);
  return {X.x() / X.z(), X.y() / X.z()};
}

Mat23 projection_jacobian(const StereoCamera& cam, const Vec3& P) {
  const Vec3 X = cam.R * (P - cam.c);
  const Vec2 x(X.x() / X.z(), X.y() / X.z());
  return planes(cam, x) / X.z();
}

Triangulation triangulate(const StereoRig2& rig, const Vec2& x0, const Vec2& x1) {
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d b;
  const Mat23 A0 = planes(rig.cam[0], x0), A1 = planes(rig.cam[1], x1);
  A << A0, A1;
  b << A0 * rig.cam[0].c, A1 * rig.cam[1].c;
  Triangulation t;
  // QR with column pivoting: the least-squares point; near the baseline A loses a rank and
  // the ray angle says so
  t.point = A.colPivHouseholderQr().solve(b);
  const Vec3 r0 = (t.point - rig.cam[0].c).normalized(), r1 = (t.point - rig.cam[1].c).normalized();
  // the angle between the viewing LINES (|r0 . r1|), in [0, pi/2]: a point between the cameras
  // near the baseline has opposite rays (angle near pi) and is as singular as one beyond them
  // (parallel rays); with the signed dot it read ~pi there and baseline_check let it pass
  t.ray_angle = std::atan2(r0.cross(r1).norm(), std::abs(r0.dot(r1)));
  return t;
}

Vec3 image_line(const Vec2& a, const Vec2& b) {
  const Vec3 m = Vec3(a.x(), a.y(), 1.0).cross(Vec3(b.x(), b.y(), 1.0));
  return m / std::hypot(m.x(), m.y());
}

Mat3 line_normalisation_jacobian(const Vec3& m) {
  const double r2 = m.x() * m.x() + m.y() * m.y(), r = std::sqrt(r2), r3 = r2 * r;
  // d(m / r)/dm = I / r - m (dr/dm)^T / r^2, dr/dm = (m0, m1, 0) / r
  Mat3 N = Mat3::Identity() / r;
  N.col(0) -= m * (m.x() / r3);
  N.col(1) -= m * (m.y() / r3);
  return N;
}

Mat36 screw_to_point(const Vec3& X_minus_O) {
  Mat36 D;
  D << Mat3::Identity(), -skew(X_minus_O);
  return D;
}

double epipolar_angle(const StereoRig2& rig, const Vec3& point, const Vec3& direction) {
  const Vec3 n = (rig.cam[1].c - rig.cam[0].c).cross(point - rig.cam[0].c);
  const double nn = n.norm();
  if (nn == 0.0) return 0.0;
  const double s = std::abs(n.dot(direction)) / (nn * direction.norm());
  return std::asin(std::min(1.0, s));
}

}  // namespace vservo::skills
