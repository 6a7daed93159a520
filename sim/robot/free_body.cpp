#include "sim/robot/free_body.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace vservo {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

[[noreturn]] void no_dynamics(const char* what) {
  throw std::logic_error(std::string("free_body is kinematic: it has no ") + what);
}

// The rotation vector of R nearest `prev` among theta u (theta in [0, pi], Eigen's
// AngleAxis) and (theta - 2 pi) u (the same rotation, angle 2 pi - theta about -u).
// |(theta + 2 pi k) u - prev|^2 = (theta + 2 pi k - u.prev)^2 + |prev's part across u|^2, so
// k = -1 is the nearer exactly when theta - u.prev > pi: only near angle pi for a small step.
Vec3 rotation_vector_near(const Mat3& R, const Vec3& prev) {
  const Eigen::AngleAxisd aa(R);
  const double s = aa.axis().dot(prev);
  const double theta = aa.angle() - s > std::numbers::pi ? aa.angle() - kTwoPi : aa.angle();
  return theta * aa.axis();
}

}  // namespace

Mat3 rotation_from_vector(const Vec3& r) {
  const double theta = r.norm();
  if (theta == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(theta, r / theta).toRotationMatrix();
}

Pose se3_exp(const Vec3& rho, const Vec3& phi) {
  const double th = phi.norm();
  double B, C;
  if (th < 1e-3) {
    // Taylor series; the first term left out is below 1e-20 here
    const double th2 = th * th;
    B = 0.5 - th2 / 24.0 + th2 * th2 / 720.0;
    C = 1.0 / 6.0 - th2 / 120.0 + th2 * th2 / 5040.0;
  } else {
    // B through sin(th/2): no cancellation. C's cancellation costs eps / th^2 relative,
    // eps absolute in C th^2, the term it scales.
    const double h = std::sin(0.5 * th) / (0.5 * th);
    B = 0.5 * h * h;
    C = (th - std::sin(th)) / (th * th * th);
  }
  const Mat3 S = skew(phi);
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector(phi);
  T.translation() = rho + B * (S * rho) + C * (S * (S * rho));
  return T;
}

JointKind FreeBody::joint_kind(int i) const {
  if (i < 0 || i >= kJoints) throw std::out_of_range("free_body: no joint " + std::to_string(i));
  return i < 3 ? JointKind::prismatic : JointKind::revolute;
}

std::string FreeBody::joint_name(int i) const {
  static const char* names[] = {"x", "y", "z", "rx", "ry", "rz"};
  joint_kind(i);  // range check
  return names[i];
}

const std::vector<std::string>& FreeBody::frame_names() const {
  static const std::vector<std::string> names = {"body"};
  return names;
}

namespace {
// The last pose computed: a step asks for the same q's pose several times (the cameras, the
// law, the metrics), each a rotation from its vector.
struct FreeBodyData final : RobotData {
  JointVec q;
  Pose T = Pose::Identity();
};
}  // namespace

std::unique_ptr<RobotData> FreeBody::make_data() const { return std::make_unique<FreeBodyData>(); }

Pose FreeBody::frame_pose(RobotData& d, const JointVec& q, int frame) const {
  if (frame != 0) throw std::out_of_range("free_body: no frame " + std::to_string(frame));
  auto* cache = dynamic_cast<FreeBodyData*>(&d);
  if (cache && cache->q.size() == q.size() && cache->q == q) return cache->T;
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector(q.segment<3>(3));
  T.translation() = q.head<3>();
  if (cache) cache->q = q, cache->T = T;
  return T;
}

FrameJacobian FreeBody::frame_jacobian(RobotData&, const JointVec&, int frame) const {
  if (frame != 0) throw std::out_of_range("free_body: no frame " + std::to_string(frame));
  return FrameJacobian::Identity(6, kJoints);
}

JointMat FreeBody::mass_matrix(RobotData&, const JointVec&) const { no_dynamics("mass matrix"); }
JointVec FreeBody::bias_forces(RobotData&, const JointVec&, const JointVec&) const {
  no_dynamics("bias forces");
}
JointVec FreeBody::friction_forces(const JointVec&) const { no_dynamics("friction"); }
JointVec FreeBody::forward_dynamics(RobotData&, const JointVec&, const JointVec&,
                                    const JointVec&) const {
  no_dynamics("forward dynamics");
}
JointVec FreeBody::inverse_dynamics(RobotData&, const JointVec&, const JointVec&,
                                    const JointVec&) const {
  no_dynamics("inverse dynamics");
}

JointVec FreeBody::integrate(const JointVec& q, const JointVec& qd, double dt) const {
  const Vec3 r = q.segment<3>(3);
  const Mat3 R = rotation_from_vector(r);
  // body twist = (R^T v, R^T w); T_new = T exp(dt [v_body]^)
  const Pose E = se3_exp(dt * (R.transpose() * qd.head<3>()), dt * (R.transpose() * qd.segment<3>(3)));
  JointVec out(kJoints);
  out.head<3>() = q.head<3>() + R * E.translation();
  out.segment<3>(3) = rotation_vector_near(R * E.linear(), r);
  return out;
}

double FreeBody::parameter(std::string_view name) const {
  throw std::invalid_argument("free_body: unknown parameter '" + std::string(name) +
                              "' (it has none)");
}

std::shared_ptr<const RobotModel> FreeBody::with_offsets(
    const std::vector<ParameterOffset>& offsets) const {
  if (!offsets.empty()) parameter(offsets.front().name);
  return std::make_shared<FreeBody>(*this);
}

}  // namespace vservo
