#include "sim/vs/features.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim/camera/pinhole.hpp"

namespace vservo::vs {

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

Eigen::Vector3d theta_u(const Eigen::Matrix3d& R) {
  // Eigen goes through the quaternion (stable near 0 and pi); angle = 2 atan2(|q.vec|, |q.w|)
  // is in [0, pi], and the identity gives angle 0 (whatever the axis): the zero vector.
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& theta_u) {
  const double theta = theta_u.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(theta, theta_u / theta).toRotationMatrix();
}

Pose3 pose(const Eigen::Vector3d& t, const Eigen::Vector3d& theta_u) {
  Pose3 T = Pose3::Identity();
  T.linear() = rotation(theta_u);
  T.translation() = t;
  return T;
}

Vec6 pose_vector(const Pose3& T) {
  Vec6 s;
  s << T.translation(), theta_u(T.linear());
  return s;
}

// R = c*_R_c turned on the right, dR/dt = R [w]x (w in frame c). With r = theta u,
// w = J_r(r) dr/dt (J_r the right Jacobian of SO(3)), so Lw = J_r(r)^-1:
//   Lw = I + (theta/2) [u]x + (1 - sinc(theta) / sinc^2(theta/2)) [u]x^2.
// The middle term is +: the textbook "-" holds for theta u of c_R_c* (or w in frame c*); the
// finite-difference test (test/test_vs_features.cpp) confirms + and rejects -.
Eigen::Matrix3d theta_u_interaction(const Eigen::Vector3d& theta_u) {
  const double theta = theta_u.norm();
  // Lw = I + [r]x / 2 + k [r]x^2 with k = (1 - sinc(theta) / sinc^2(theta/2)) / theta^2
  //    = (1 - (theta/2) cot(theta/2)) / theta^2 (finite at pi); its series near 0.
  const double k = theta < 1e-3 ? 1.0 / 12.0 + theta * theta / 720.0
                                : (1.0 - 0.5 * theta / std::tan(0.5 * theta)) / (theta * theta);
  const Eigen::Matrix3d r = cross_matrix(theta_u);
  return Eigen::Matrix3d::Identity() + 0.5 * r + k * r * r;
}

Eigen::Vector2d point_value(const Eigen::Vector3d& P) { return {P.x() / P.z(), P.y() / P.z()}; }

L2 point_interaction(double x, double y, double Z) { return interaction_matrix(x, y, Z); }

Eigen::Vector2d line_value(const Eigen::Vector3d& P0, const Eigen::Vector3d& d, double theta_hint) {
  // The interpretation plane n . X = 0 meets z = 1 in n_x x + n_y y + n_z = 0.
  const Eigen::Vector3d n = P0.cross(d);
  const double nxy = std::hypot(n.x(), n.y());
  if (!(nxy > 1e-12 * n.norm()))
    throw std::invalid_argument(
        "line_value: the line's image is not a line (through the optical centre, or its "
        "interpretation plane parallel to the image plane)");
  double theta = std::atan2(n.y(), n.x());
  double rho = -n.z() / nxy;
  // The other pair (-rho, theta + pi) when nearer the hint.
  if (std::abs(angle_difference(theta, theta_hint)) > 0.5 * kPi) {
    theta = angle_difference(theta + kPi, 0.0);
    rho = -rho;
  }
  return {rho, theta};
}

Plane line_plane(const Eigen::Vector3d& P0, const Eigen::Vector3d& d) {
  // Normal n x d: perpendicular to the interpretation plane, and the line lies in the plane;
  // unit normal, so D = |P0 x d| / |d| > 0 is the line's distance to the optical centre.
  const Eigen::Vector3d n = P0.cross(d);
  if (!(n.norm() > 1e-9 * P0.norm() * d.norm()))
    throw std::invalid_argument("line_plane: the line passes through the optical centre");
  const Eigen::Vector3d m = n.cross(d).normalized();
  return {m.x(), m.y(), m.z(), -m.dot(P0)};
}

L2 line_interaction(double rho, double theta, const Plane& p) {
  // ViSP's vpFeatureLine. At (x, y) = rho (c, s) + tau (-s, c) on the image line the plane
  // gives 1/Z = -lambda_rho + tau lambda_theta: the constant and the tau terms of
  // d/dt (x c + y s - rho) = 0 give d rho/dt and d theta/dt.
  const double c = std::cos(theta), s = std::sin(theta);
  const double lr = (p.A * rho * c + p.B * rho * s + p.C) / p.D;
  const double lt = (p.A * s - p.B * c) / p.D;
  const double q = 1.0 + rho * rho;
  L2 l;
  l << lr * c, lr * s, -lr * rho, q * s, -q * c, 0.0,  //
      lt * c, lt * s, -lt * rho, -rho * c, -rho * s, -1.0;
  return l;
}

Eigen::Vector4d segment_value(const Eigen::Vector3d& P1, const Eigen::Vector3d& P2) {
  const Eigen::Vector2d p1 = point_value(P1), p2 = point_value(P2);
  const Eigen::Vector2d c = 0.5 * (p1 + p2), e = p2 - p1;
  return {c.x(), c.y(), e.norm(), std::atan2(e.y(), e.x())};
}

L4 segment_interaction(double x1, double y1, double Z1, double x2, double y2, double Z2) {
  // Chain rule: s = f(x1, y1, x2, y2), L = df * [L1; L2]. Needs distinct images (l > 0).
  const double ex = x2 - x1, ey = y2 - y1;
  const double l2 = ex * ex + ey * ey, l = std::sqrt(l2);
  Eigen::Matrix4d df;
  df << 0.5, 0.0, 0.5, 0.0,                   //
      0.0, 0.5, 0.0, 0.5,                     //
      -ex / l, -ey / l, ex / l, ey / l,       //
      ey / l2, -ex / l2, -ey / l2, ex / l2;
  Eigen::Matrix<double, 4, 6> lp;
  lp << point_interaction(x1, y1, Z1), point_interaction(x2, y2, Z2);
  return df * lp;
}

L3 point3d_interaction(const Eigen::Vector3d& P) {
  // A fixed point seen from the moving camera: dP/dt = -v - w x P = -v + [P]x w.
  L3 l;
  l << -Eigen::Matrix3d::Identity(), cross_matrix(P);
  return l;
}

namespace {

// c*_R_c = c*_R_o o_R_c
Eigen::Matrix3d cd_R_c(const Pose3& c_T_o, const Pose3& cd_T_o) {
  return cd_T_o.linear() * c_T_o.linear().transpose();
}

}  // namespace

Vec6 pose_value(PoseTranslation kind, const Pose3& c_T_o, const Pose3& cd_T_o) {
  Vec6 s;
  const Eigen::Vector3d t = kind == PoseTranslation::camera_to_target
                                ? Eigen::Vector3d(c_T_o.translation())
                                : Eigen::Vector3d((cd_T_o * c_T_o.inverse()).translation());
  s << t, theta_u(cd_R_c(c_T_o, cd_T_o));
  return s;
}

Vec6 pose_desired(PoseTranslation kind, const Pose3& cd_T_o) {
  Vec6 s = Vec6::Zero();
  if (kind == PoseTranslation::camera_to_target) s.head<3>() = cd_T_o.translation();
  return s;
}

L6 pose_interaction(PoseTranslation kind, const Pose3& c_T_o, const Pose3& cd_T_o) {
  const Eigen::Matrix3d R = cd_R_c(c_T_o, cd_T_o);
  L6 l = L6::Zero();
  if (kind == PoseTranslation::camera_to_target) {
    l.topRows<3>() = point3d_interaction(c_T_o.translation());
  } else {
    // c*_T_c(t + dt) = c*_T_c exp(xi dt): d(c*_t_c)/dt = c*_R_c v
    l.topLeftCorner<3, 3>() = R;
  }
  l.bottomRightCorner<3, 3>() = theta_u_interaction(theta_u(R));
  return l;
}

Vec6 hybrid_value(const Eigen::Vector3d& P, double Z_des, const Eigen::Matrix3d& cd_R_c) {
  Vec6 s;
  s << point_value(P), std::log(P.z() / Z_des), theta_u(cd_R_c);
  return s;
}

L6 hybrid_interaction(double x, double y, double Z, const Eigen::Vector3d& theta_u_cd_c) {
  L6 l = L6::Zero();
  l.topRows<2>() = point_interaction(x, y, Z);
  // d log Z / dt = (dZ/dt) / Z with dZ/dt = -v_z - (w x P)_z
  l.row(2) << 0.0, 0.0, -1.0 / Z, -y, x, 0.0;
  l.bottomRightCorner<3, 3>() = theta_u_interaction(theta_u_cd_c);
  return l;
}

double angle_difference(double a, double b) {
  // remainder is exact and lands in [-pi, pi]; -pi goes to pi
  const double r = std::remainder(a - b, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

}  // namespace vservo::vs
