// Visual features (sim/vs/features.hpp): every interaction matrix against the central finite
// difference of its feature when the camera moves with a twist (v, w) in its own frame,
// c'_T_o = exp(h xi^)^-1 c_T_o. The exponential is Eigen's matrix exponential of the 4x4 twist
// matrix, independent of the code under test; the values' geometry is checked on its own.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <ostream>
#include <random>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "sim/vs/features.hpp"

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using namespace vservo::vs;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 20060101ULL;
constexpr int kPoses = 200;
constexpr double kMaxAngle = 170.0 * kPi / 180.0;  // rad
// Central differences: truncation ~ h^2 s''' / 6 ~ 1e-12, round-off ~ eps |s| / h ~ 1e-9.
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-6;  // relative to max(|L column|, 1)

using Rng = std::mt19937_64;

double uniform(Rng& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

Vector3d unit_vector(Rng& g) {
  std::normal_distribution<double> n;
  return Vector3d(n(g), n(g), n(g)).normalized();
}

Matrix3d random_rotation(Rng& g, double max_angle) {
  return Eigen::AngleAxisd(uniform(g, 0.0, max_angle), unit_vector(g)).toRotationMatrix();
}

// A point 0.3 to 3 m in front of the camera, within a 90 degree cone around the optical axis.
Vector3d point_in_front(Rng& g) {
  const double Z = uniform(g, 0.3, 3.0);
  return {uniform(g, -0.5, 0.5) * Z, uniform(g, -0.5, 0.5) * Z, Z};
}

// c_T_o: the object's origin in front of the camera, any orientation up to kMaxAngle.
Pose3 random_pose(Rng& g) {
  Pose3 T = Pose3::Identity();
  T.linear() = random_rotation(g, kMaxAngle);
  T.translation() = point_in_front(g);
  return T;
}

// c*_T_o of a goal kMaxAngle at most away from c_T_o in rotation, anywhere in front.
Pose3 random_goal(Rng& g, const Pose3& c_T_o) {
  Pose3 T = Pose3::Identity();
  T.linear() = random_rotation(g, kMaxAngle) * c_T_o.linear();
  T.translation() = point_in_front(g);
  return T;
}

Matrix3d cross(const Vector3d& a) {
  Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// The camera moved by h xi (camera frame): c'_T_o = exp(h xi^)^-1 c_T_o = exp(-h xi^) c_T_o.
Pose3 moved(const Pose3& c_T_o, const Vec6& xi, double h) {
  Matrix4d twist = Matrix4d::Zero();
  twist.topLeftCorner<3, 3>() = cross(xi.tail<3>());
  twist.topRightCorner<3, 1>() = xi.head<3>();
  const Matrix4d m = (-h * twist).exp() * c_T_o.matrix();
  Pose3 T = Pose3::Identity();
  T.linear() = m.topLeftCorner<3, 3>();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

double wrap(double a) {
  const double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

// The worst, over the 6 unit twists, of |L xi - (s(+h) - s(-h)) / 2h| / max(|L xi|, 1);
// component angle_row (if any) is an angle, its difference wrapped.
template <int N, class Value>
double fd_error(const Eigen::Matrix<double, N, 6>& L, const Pose3& c_T_o, Value value,
                int angle_row = -1) {
  double worst = 0.0;
  for (int j = 0; j < 6; ++j) {
    const Vec6 xi = Vec6::Unit(j);
    Eigen::Matrix<double, N, 1> ds = value(moved(c_T_o, xi, kStep)) - value(moved(c_T_o, xi, -kStep));
    if (angle_row >= 0) ds(angle_row) = wrap(ds(angle_row));
    const Eigen::Matrix<double, N, 1> col = L.col(j);
    worst = std::max(worst, (col - ds / (2.0 * kStep)).norm() / std::max(col.norm(), 1.0));
  }
  return worst;
}

// The worst error over the samples, and which (printed by -s with the check).
struct Worst {
  double error = 0.0;
  int at = -1;
  void add(double e, int i) {
    if (e > error || at < 0) error = e, at = i;
  }
};
std::ostream& operator<<(std::ostream& o, const Worst& w) {
  return o << "max relative error " << std::scientific << std::setprecision(2) << w.error
           << " at sample " << w.at;
}

// The textbook's Lw = I + sign (theta/2) [u]x + (1 - sinc(theta) / sinc^2(theta/2)) [u]x^2
// (theta > 0): "-" to show the test tells the two signs apart.
Matrix3d lw_textbook(const Vector3d& tu, double sign) {
  const double theta = tu.norm();
  const Vector3d u = tu / theta;
  const auto sinc = [](double a) { return std::sin(a) / a; };
  const double k = 1.0 - sinc(theta) / (sinc(0.5 * theta) * sinc(0.5 * theta));
  return Matrix3d::Identity() + sign * 0.5 * theta * cross(u) + k * cross(u) * cross(u);
}

}  // namespace

TEST_CASE("theta u: round trip near 0, near pi and at random", "[vs_features]") {
  Rng g(kSeed);
  CHECK(theta_u(Matrix3d::Identity()) == Vector3d::Zero());
  CHECK(rotation(Vector3d::Zero()) == Matrix3d::Identity());
  const double angles[] = {1e-14, 1e-10, 1e-7, 1e-4, 1e-2, 0.5, 1.0, 2.0, 3.0,
                           kPi - 1e-2, kPi - 1e-5, kPi - 1e-8, kPi - 1e-11, kPi};
  for (int i = 0; i < 20 * kPoses; ++i) {
    const double angle = i < 10 * kPoses ? angles[i % std::size(angles)] : uniform(g, 0.0, kPi);
    const Vector3d u = unit_vector(g);
    const Matrix3d R = Eigen::AngleAxisd(angle, u).toRotationMatrix();
    const Vector3d tu = theta_u(R);
    INFO("angle " << angle);
    CHECK(tu.norm() <= kPi * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()));  // |axis| = 1 to rounding
    CHECK((rotation(tu) - R).cwiseAbs().maxCoeff() < 1e-13);
    // Below pi the vector itself is unique.
    if (angle < kPi - 1e-6) CHECK((tu - angle * u).norm() < 1e-12);
    if (angle == kPi) CHECK(std::min((tu - kPi * u).norm(), (tu + kPi * u).norm()) < 1e-12);
  }
}

TEST_CASE("pose and pose_vector: round trip", "[vs_features]") {
  Rng g(kSeed + 1);
  for (int i = 0; i < kPoses; ++i) {
    const Vector3d t = point_in_front(g);
    const Vector3d tu = uniform(g, 0.0, kMaxAngle) * unit_vector(g);
    const Pose3 T = pose(t, tu);
    CHECK((T.linear() * T.linear().transpose() - Matrix3d::Identity()).norm() < 1e-14);
    CHECK(T.translation() == t);
    Vec6 s;
    s << t, tu;
    CHECK((pose_vector(T) - s).norm() < 1e-12);
    const Pose3 back = pose(pose_vector(T).head<3>(), pose_vector(T).tail<3>());
    CHECK((back.matrix() - T.matrix()).norm() < 1e-13);
  }
}

TEST_CASE("theta u interaction: finite differences, the + sign holds", "[vs_features]") {
  Rng g(kSeed + 2);
  CHECK(theta_u_interaction(Vector3d::Zero()) == Matrix3d::Identity());
  // the textbook form with "+", on both sides of the small-angle series' switch
  for (double angle : {1e-4, 0.999999e-3, 1.000001e-3, 0.1, 1.0, 2.0, kMaxAngle}) {
    const Vector3d tu = angle * unit_vector(g);
    CHECK((theta_u_interaction(tu) - lw_textbook(tu, 1.0)).norm() < 1e-12);
  }
  Worst worst;
  double minus_best = 1e9;  // the "-" sign's smallest error, angles > 0.5 rad
  for (int i = 0; i < 2 * kPoses; ++i) {
    // a few near the identity
    const double angle = i < 20 ? std::pow(10.0, -uniform(g, 2.0, 7.0)) : uniform(g, 0.0, kMaxAngle);
    const Matrix3d R = Eigen::AngleAxisd(angle, unit_vector(g)).toRotationMatrix();  // c*_R_c
    const Vector3d tu = theta_u(R);
    const Matrix3d Lw = theta_u_interaction(tu);
    double e = 0.0, e_minus = 0.0;
    for (int j = 0; j < 3; ++j) {
      // c*_R_c(h) = c*_R_c exp([w h]x)
      const Matrix3d w = cross(Vector3d::Unit(j));
      const Vector3d fd =
          (theta_u(R * (kStep * w).exp()) - theta_u(R * (-kStep * w).exp())) / (2.0 * kStep);
      e = std::max(e, (Lw.col(j) - fd).norm() / std::max(Lw.col(j).norm(), 1.0));
      if (angle > 0.5) e_minus = std::max(e_minus, (lw_textbook(tu, -1.0).col(j) - fd).norm());
    }
    worst.add(e, i);
    if (angle > 0.5) minus_best = std::min(minus_best, e_minus);
  }
  INFO(worst << "; the \"-\" sign's smallest error " << minus_best);
  CHECK(worst.error <= kTol);
  CHECK(minus_best > 0.1);
}

TEST_CASE("image point and 3-D point: interaction matrices against finite differences",
          "[vs_features]") {
  Rng g(kSeed + 3);
  Worst image, space;
  for (int i = 0; i < kPoses; ++i) {
    const Pose3 c_T_o = random_pose(g);
    const Vector3d P = point_in_front(g), P_o = c_T_o.inverse() * P;
    const L2 L = point_interaction(P.x() / P.z(), P.y() / P.z(), P.z());
    CHECK((point_value(P) - Vector2d(P.x() / P.z(), P.y() / P.z())).norm() == 0.0);
    image.add(fd_error(L, c_T_o, [&](const Pose3& T) { return point_value(T * P_o); }), i);
    space.add(fd_error(point3d_interaction(P), c_T_o, [&](const Pose3& T) -> Vector3d { return T * P_o; }), i);
  }
  INFO("image point: " << image << "; 3-D point: " << space);
  CHECK(image.error <= kTol);
  CHECK(space.error <= kTol);
}

namespace {

// A 3-D line in front of the camera whose image is a line well away from degeneracy.
struct Line3 {
  Vector3d P0, d;
};
Line3 random_line(Rng& g) {
  for (;;) {
    const Line3 l{point_in_front(g), unit_vector(g)};
    const Vector3d n = l.P0.cross(l.d);
    if (n.norm() > 0.1 * l.P0.norm() && std::hypot(n.x(), n.y()) > 0.1 * n.norm()) return l;
  }
}

}  // namespace

TEST_CASE("line: value on the image of the 3-D line, hint, continuity", "[vs_features]") {
  Rng g(kSeed + 4);
  for (int i = 0; i < kPoses; ++i) {
    const Line3 l = random_line(g);
    const double hint = uniform(g, -kPi, kPi);
    const Vector2d s = line_value(l.P0, l.d, hint);
    const double rho = s(0), theta = s(1);
    CHECK(theta > -kPi);
    CHECK(theta <= kPi);
    CHECK(std::abs(wrap(theta - hint)) <= 0.5 * kPi);
    // two points of the 3-D line, projected, lie on x cos + y sin = rho
    for (double t : {-0.4, 0.9}) {
      const Vector3d P = l.P0 + t * l.d;
      if (std::abs(P.z()) < 0.1) continue;
      const double x = P.x() / P.z(), y = P.y() / P.z();
      CHECK(std::abs(x * std::cos(theta) + y * std::sin(theta) - rho) < 1e-12 * (1.0 + std::hypot(x, y)));
    }
    // the other pair when the hint is turned half a turn
    const Vector2d other = line_value(l.P0, l.d, theta + kPi);
    CHECK(other(0) == Approx(-rho).margin(1e-14));
    CHECK(std::abs(wrap(other(1) - theta - kPi)) < 1e-14);
    // continuity along a camera path, each step hinted by the last
    Pose3 c_T_o = Pose3::Identity();
    const Vec6 xi = (Vec6() << unit_vector(g), unit_vector(g)).finished();
    Vector2d last = line_value(l.P0, l.d, theta);
    for (int k = 1; k <= 50; ++k) {
      c_T_o = moved(c_T_o, xi, 1e-3);
      const Vector2d now = line_value(c_T_o * l.P0, c_T_o.linear() * l.d, last(1));
      CHECK(std::abs(now(0) - last(0)) < 0.05);
      CHECK(std::abs(wrap(now(1) - last(1))) < 0.05);
      last = now;
    }
  }
}

TEST_CASE("line: the plane through the line", "[vs_features]") {
  Rng g(kSeed + 5);
  for (int i = 0; i < kPoses; ++i) {
    const Line3 l = random_line(g);
    const Plane p = line_plane(l.P0, l.d);
    const Vector3d normal(p.A, p.B, p.C);
    for (double t : {0.0, 1.0, -2.0}) CHECK(std::abs(normal.dot(l.P0 + t * l.d) + p.D) < 1e-12);
    CHECK(std::abs(p.D) > 1e-3);
  }
  CHECK_THROWS_AS(line_plane(Vector3d(0.1, -0.2, 1.0), Vector3d(0.2, -0.4, 2.0)), std::invalid_argument);
  CHECK_THROWS_AS(line_plane(Vector3d::Zero(), Vector3d::UnitX()), std::invalid_argument);
}

TEST_CASE("line: interaction matrix against finite differences", "[vs_features]") {
  Rng g(kSeed + 6);
  Worst worst, other_plane;
  for (int i = 0; i < kPoses; ++i) {
    const Pose3 c_T_o = random_pose(g);
    const Line3 l = random_line(g);
    const Vector3d P0_o = c_T_o.inverse() * l.P0, d_o = c_T_o.linear().transpose() * l.d;
    const Vector2d s = line_value(l.P0, l.d, uniform(g, -kPi, kPi));
    const auto value = [&](const Pose3& T) { return line_value(T * P0_o, T.linear() * d_o, s(1)); };
    worst.add(fd_error(line_interaction(s(0), s(1), line_plane(l.P0, l.d)), c_T_o, value, 1), i);
    // any plane through the line away from the optical centre carries the same depth
    Vector3d m = l.d.cross(unit_vector(g)).normalized();
    if (std::abs(m.dot(l.P0)) < 0.05) continue;
    const Plane q{m.x(), m.y(), m.z(), -m.dot(l.P0)};
    other_plane.add(fd_error(line_interaction(s(0), s(1), q), c_T_o, value, 1), i);
  }
  INFO("plane of line_plane: " << worst << "; another plane: " << other_plane);
  CHECK(worst.error <= kTol);
  CHECK(other_plane.error <= kTol);
}

TEST_CASE("segment: interaction matrix against finite differences", "[vs_features]") {
  Rng g(kSeed + 7);
  Worst worst;
  for (int i = 0; i < kPoses; ++i) {
    const Pose3 c_T_o = random_pose(g);
    const Vector3d P1 = point_in_front(g), P2 = point_in_front(g);
    const double x1 = P1.x() / P1.z(), y1 = P1.y() / P1.z(), x2 = P2.x() / P2.z(), y2 = P2.y() / P2.z();
    if (std::hypot(x2 - x1, y2 - y1) < 0.05) continue;
    const Eigen::Vector4d s = segment_value(P1, P2);
    CHECK((s - Eigen::Vector4d(0.5 * (x1 + x2), 0.5 * (y1 + y2), std::hypot(x2 - x1, y2 - y1),
                               std::atan2(y2 - y1, x2 - x1)))
              .norm() < 1e-14);
    const Vector3d P1_o = c_T_o.inverse() * P1, P2_o = c_T_o.inverse() * P2;
    const L4 L = segment_interaction(x1, y1, P1.z(), x2, y2, P2.z());
    worst.add(fd_error(L, c_T_o, [&](const Pose3& T) { return segment_value(T * P1_o, T * P2_o); }, 3), i);
  }
  INFO(worst);
  CHECK(worst.error <= kTol);
}

TEST_CASE("pose: both variants' interaction matrices against finite differences", "[vs_features]") {
  Rng g(kSeed + 9);
  for (PoseTranslation kind : {PoseTranslation::camera_to_target, PoseTranslation::desired_to_current}) {
    Worst worst;
    for (int i = 0; i < kPoses; ++i) {
      const Pose3 c_T_o = random_pose(g), cd_T_o = random_goal(g, c_T_o);
      // at the goal, s = s*
      CHECK((pose_value(kind, cd_T_o, cd_T_o) - pose_desired(kind, cd_T_o)).norm() < 1e-12);
      const L6 L = pose_interaction(kind, c_T_o, cd_T_o);
      worst.add(fd_error(L, c_T_o, [&](const Pose3& T) { return pose_value(kind, T, cd_T_o); }), i);
    }
    INFO((kind == PoseTranslation::camera_to_target ? "camera_to_target: " : "desired_to_current: ") << worst);
    CHECK(worst.error <= kTol);
  }
  // the values themselves
  const Pose3 c_T_o = pose(Vector3d(0.1, -0.2, 1.5), Vector3d(0.3, 0.2, -0.1));
  const Pose3 cd_T_o = pose(Vector3d(-0.1, 0.05, 0.8), Vector3d(-0.2, 0.4, 0.6));
  const Vec6 a = pose_value(PoseTranslation::camera_to_target, c_T_o, cd_T_o);
  const Vec6 b = pose_value(PoseTranslation::desired_to_current, c_T_o, cd_T_o);
  const Pose3 cd_T_c = cd_T_o * c_T_o.inverse();
  CHECK((a.head<3>() - c_T_o.translation()).norm() < 1e-15);
  CHECK((b.head<3>() - cd_T_c.translation()).norm() < 1e-15);
  CHECK((rotation(a.tail<3>()) - cd_T_c.linear()).norm() < 1e-13);
  CHECK(a.tail<3>() == b.tail<3>());
  CHECK(pose_desired(PoseTranslation::desired_to_current, cd_T_o) == Vec6::Zero());
}

TEST_CASE("2.5D: interaction matrix against finite differences", "[vs_features]") {
  Rng g(kSeed + 10);
  Worst whole, log_z;
  for (int i = 0; i < kPoses; ++i) {
    const Pose3 c_T_o = random_pose(g), cd_T_o = random_goal(g, c_T_o);
    const Vector3d P = point_in_front(g), P_o = c_T_o.inverse() * P;
    const double Z_des = uniform(g, 0.3, 3.0);
    const auto value = [&](const Pose3& T) {
      return hybrid_value(T * P_o, Z_des, cd_T_o.linear() * T.linear().transpose());
    };
    const Matrix3d cd_R_c = cd_T_o.linear() * c_T_o.linear().transpose();
    const Vec6 s = value(c_T_o);
    CHECK(s(2) == Approx(std::log(P.z() / Z_des)).margin(1e-14));
    const L6 L = hybrid_interaction(P.x() / P.z(), P.y() / P.z(), P.z(), theta_u(cd_R_c));
    whole.add(fd_error(L, c_T_o, value), i);
    const Eigen::Matrix<double, 1, 6> row = L.row(2);
    log_z.add(fd_error(row, c_T_o, [&](const Pose3& T) { return value(T).segment<1>(2).eval(); }), i);
  }
  INFO("6x6: " << whole << "; log Z row: " << log_z);
  CHECK(log_z.error <= kTol);
  CHECK(whole.error <= kTol);
}

TEST_CASE("angle_difference: wrapped into -pi (open) to pi (closed)", "[vs_features]") {
  CHECK(angle_difference(1.5, 0.5) == 1.0);
  CHECK(angle_difference(0.0, 0.0) == 0.0);
  CHECK(angle_difference(kPi, 0.0) == kPi);
  CHECK(angle_difference(0.0, kPi) == kPi);  // -pi is pi
  CHECK(angle_difference(kPi, -kPi) == 0.0);
  CHECK(angle_difference(2.5, -2.5) == 5.0 - 2.0 * kPi);
  CHECK(angle_difference(-2.5, 2.5) == 2.0 * kPi - 5.0);
  CHECK(angle_difference(0.25 + 6.0 * kPi, 0.0) == Approx(0.25).margin(1e-14));
}
