// The kinematic free-flying body (sim/robot/free_body.hpp): its pose from (t, theta u), its
// exact SE(3) step against a numerical integration of the pose ODE, closed forms, the group
// property, the rotation vector's continuity across angle pi, and no dynamics.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/robot/free_body.hpp"

using vservo::FreeBody;
using vservo::JointVec;
using vservo::Mat3;
using vservo::Pose;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;

JointVec q_of(const Vec3& t, const Vec3& r) {
  JointVec q(6);
  q << t, r;
  return q;
}

Mat3 hat(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// The world twist at pose q of the body twist (vb, wb): (R vb, R wb).
JointVec world_twist(const JointVec& q, const Vec3& vb, const Vec3& wb) {
  const Mat3 R = vservo::rotation_from_vector(q.segment<3>(3));
  JointVec qd(6);
  qd << R * vb, R * wb;
  return qd;
}

Eigen::Matrix4d pose_of(const FreeBody& b, const JointVec& q) {
  auto d = b.make_data();
  return b.frame_pose(*d, q, 0).matrix();
}

// dT/dt = T A, A = [vb]^ = [[wb]x vb; 0 0], by classic RK4 with n substeps over dt.
Eigen::Matrix4d rk4_pose(Eigen::Matrix4d T, const Vec3& vb, const Vec3& wb, double dt, int n) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topLeftCorner<3, 3>() = hat(wb);
  A.topRightCorner<3, 1>() = vb;
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix4d k1 = T * A;
    const Eigen::Matrix4d k2 = (T + 0.5 * h * k1) * A;
    const Eigen::Matrix4d k3 = (T + 0.5 * h * k2) * A;
    const Eigen::Matrix4d k4 = (T + h * k3) * A;
    T += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return T;
}

const Vec3 kT0(0.1, -0.4, 0.9);
const Vec3 kR0 = 0.7 * Vec3(1, 2, -1).normalized();
const Vec3 kVb(0.3, -0.2, 0.5);   // m/s, body axes
const Vec3 kWb(0.8, -1.1, 0.6);   // rad/s, body axes: |wb| = 1.49 rad/s

}  // namespace

TEST_CASE("free body pose is (t AngleAxis(theta u)) and its Jacobian the identity", "[free-body]") {
  const FreeBody b;
  REQUIRE(b.dof() == 6);
  CHECK(b.type() == "free_body");
  CHECK(b.kinematic());
  CHECK(b.frame_names() == std::vector<std::string>{"body"});
  CHECK(b.frame_index("body") == 0);
  for (int i = 0; i < 6; ++i) {
    CHECK(b.joint_kind(i) == (i < 3 ? vservo::JointKind::prismatic : vservo::JointKind::revolute));
    CHECK(std::isinf(b.joint_limits(i).lower));
    CHECK(std::isinf(b.joint_limits(i).upper));
    CHECK(std::isinf(b.joint_limits(i).velocity));
  }
  CHECK(b.joint_name(0) == "x");
  CHECK(b.joint_name(5) == "rz");
  auto d = b.make_data();
  const JointVec q = q_of(kT0, kR0);
  const Pose T = b.frame_pose(*d, q, 0);
  const Mat3 R = Eigen::AngleAxisd(kR0.norm(), kR0.normalized()).toRotationMatrix();
  // the same AngleAxis arithmetic on the same numbers: rounding of the normalisation only
  CHECK((T.linear() - R).norm() < 1e-15);
  CHECK(T.translation() == kT0);
  CHECK(b.frame_pose(*d, q_of(kT0, Vec3::Zero()), 0).linear() == Mat3::Identity());
  CHECK(b.frame_jacobian(*d, q, 0) == vservo::FrameJacobian::Identity(6, 6));
  CHECK_THROWS_AS(b.frame_pose(*d, q, 1), std::out_of_range);
}

TEST_CASE("free body step equals an RK4 integration of dT/dt = T times the hat of v_body", "[free-body]") {
  const FreeBody b;
  const JointVec q = q_of(kT0, kR0);
  for (double dt : {0.01, 0.3, 1.0, 2.0}) {
    const Eigen::Matrix4d exact = pose_of(b, b.integrate(q, world_twist(q, kVb, kWb), dt));
    const Eigen::Matrix4d rk4 = rk4_pose(pose_of(b, q), kVb, kWb, dt, 1000);
    // RK4 on the linear ODE leaves the Taylor terms from (hA)^5/120 on per substep, h = dt/1000,
    // |A| <= |wb| + |vb| = 2.1/s: over 1000 substeps 1000 (2.1 h)^5 / 120 (1.1e-11 at dt = 2 s,
    // measured 2.8e-12); rounding of 1000 substeps on entries ~1: measured 2e-15, allowed 1e-13.
    const double h = dt / 1000.0;
    const double tol = 1000.0 * std::pow(2.1 * h, 5) / 120.0 + 1e-13;
    INFO("dt " << dt << ": |T_exact - T_rk4| = " << (exact - rk4).norm() << ", tolerance " << tol);
    CHECK((exact - rk4).norm() < tol);
  }
}

TEST_CASE("free body pure translation and pure rotation have closed forms", "[free-body]") {
  const FreeBody b;
  const JointVec q = q_of(kT0, kR0);
  const double dt = 0.7;
  const Vec3 v(0.4, -1.2, 0.25), w(-0.9, 0.3, 1.7);
  JointVec qd(6);

  qd << v, Vec3::Zero();  // the origin moves by v dt, the orientation stays
  const JointVec qt = b.integrate(q, qd, dt);
  // R (R^T v dt) and the rotation vector's round trip through a matrix: a few eps
  CHECK((qt.head<3>() - (kT0 + v * dt)).norm() < 1e-14);
  CHECK((qt.segment<3>(3) - kR0).norm() < 1e-14);

  qd << Vec3::Zero(), w;  // the origin stays, the orientation turns by w dt about world axes
  const JointVec qr = b.integrate(q, qd, dt);
  CHECK(qr.head<3>() == kT0);  // V 0 = 0 exactly
  const Mat3 expected = Eigen::AngleAxisd(w.norm() * dt, w.normalized()) *
                        vservo::rotation_from_vector(kR0);
  CHECK((vservo::rotation_from_vector(qr.segment<3>(3)) - expected).norm() < 1e-14);
}

TEST_CASE("free body steps compose: two steps of dt are one of 2 dt", "[free-body]") {
  const FreeBody b;
  const JointVec q = q_of(kT0, kR0);
  for (double dt : {1e-4, 0.05, 0.8}) {
    const JointVec q1 = b.integrate(q, world_twist(q, kVb, kWb), dt);
    const JointVec q2 = b.integrate(q1, world_twist(q1, kVb, kWb), dt);  // same body twist
    const JointVec qq = b.integrate(q, world_twist(q, kVb, kWb), 2.0 * dt);
    // exp(dt A) exp(dt A) = exp(2 dt A) exactly: rounding only (measured < 5e-16)
    INFO("dt " << dt << ": |q2 - q(2 dt)| = " << (q2 - qq).norm());
    CHECK((q2 - qq).norm() < 1e-12);
    CHECK((pose_of(b, q2) - pose_of(b, qq)).norm() < 1e-12);
  }
}

TEST_CASE("free body rotation vector is continuous across angle pi", "[free-body]") {
  const FreeBody b;
  const Vec3 a = Vec3(1, -2, 0.5).normalized();
  const double w = 2.0, dt = 0.01;  // rad/s about a fixed axis: world and body axes agree
  JointVec q = q_of(kT0, (kPi - 0.5) * a);
  JointVec qd(6);
  qd << Vec3::Zero(), w * a;
  double worst_jump = 0.0, worst_pose = 0.0;
  for (int k = 1; k <= 100; ++k) {  // to angle pi + 1.5 and back
    const double sgn = k <= 50 ? 1.0 : -1.0;
    const JointVec next = b.integrate(q, sgn * qd, dt);
    worst_jump = std::max(worst_jump, (next - q).norm());
    q = next;
    const double angle = kPi - 0.5 + w * dt * (k <= 50 ? k : 100 - k);
    const Mat3 R = Eigen::AngleAxisd(angle, a).toRotationMatrix();
    worst_pose = std::max(worst_pose, (vservo::rotation_from_vector(q.segment<3>(3)) - R).norm());
    if (k == 50) {
      // past pi: the other branch, angle pi + 0.5 about a (not pi - 0.5 about -a)
      CHECK((q.segment<3>(3) - (kPi + 0.5) * a).norm() < 1e-12);
    }
  }
  // each step turns by w dt = 0.02 rad, so |dq| = 0.02 (a jump across pi would be ~2 pi);
  // rounding over 100 steps ~1e-14
  INFO("largest |dq| " << worst_jump << ", largest pose error " << worst_pose);
  CHECK(worst_jump < w * dt + 1e-12);
  CHECK(worst_pose < 1e-12);
  CHECK((q.segment<3>(3) - (kPi - 0.5) * a).norm() < 1e-12);  // back on the principal branch
}

TEST_CASE("free body has no dynamics and no parameters", "[free-body]") {
  const FreeBody b;
  auto d = b.make_data();
  const JointVec z = JointVec::Zero(6);
  CHECK_THROWS_AS(b.mass_matrix(*d, z), std::logic_error);
  CHECK_THROWS_AS(b.bias_forces(*d, z, z), std::logic_error);
  CHECK_THROWS_AS(b.friction_forces(z), std::logic_error);
  CHECK_THROWS_AS(b.forward_dynamics(*d, z, z, z), std::logic_error);
  CHECK_THROWS_WITH(b.inverse_dynamics(*d, z, z, z), Catch::Contains("free_body is kinematic"));
  CHECK(b.parameter_names().empty());
  CHECK_THROWS_WITH(b.with_offsets({{"link1.mass", 0.1}}), Catch::Contains("link1.mass"));
  CHECK_THROWS_AS(b.with_offsets({{"link1.mass", 0.1}}), std::invalid_argument);
  const auto copy = b.with_offsets({});
  REQUIRE(copy);
  CHECK(copy->type() == "free_body");
  CHECK(copy->kinematic());
}
