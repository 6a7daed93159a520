#include "sim/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace vservo {

JointOrigins forward_kinematics(const Robot& r, const Vec3& q) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c12 = c1 * c2 + s1 * s2, s12 = s1 * c2 - c1 * s2;  // of q1 - q2
  JointOrigins o;
  o.cos_q2 = c2;
  o.sin_q2 = s2;
  o.O1 = Vec3(r.a1 * c1, r.a1 * s1, r.d1);
  o.O2 = Vec3(o.O1.x() + r.a2 * c12, o.O1.y() + r.a2 * s12, r.d1);
  o.O3 = Vec3(o.O2.x(), o.O2.y(), r.d1 - q[2]);
  return o;
}

bool inverse_kinematics(const Robot& r, const Vec3& p, Vec3& q) {
  const double x = p.x(), y = p.y();
  const double c2 = (x * x + y * y - r.a1 * r.a1 - r.a2 * r.a2) / (2.0 * r.a1 * r.a2);
  constexpr double kReachSlack = 1e-12;  // rounding at full extension / fold
  if (c2 > 1.0 + kReachSlack || c2 < -1.0 - kReachSlack) return false;
  const double c2c = std::clamp(c2, -1.0, 1.0);
  const double q2 = std::acos(c2c);
  const double s2 = std::sqrt(1.0 - c2c * c2c), cc = r.a1 + r.a2 * c2c;  // q2 in [0, pi]
  q[0] = std::atan2(r.a2 * s2 * x + cc * y, cc * x - r.a2 * s2 * y);
  q[1] = q2;
  q[2] = r.d1 - p.z();
  return true;
}

Mat3 jacobian(const Robot& r, const Vec3& q) {
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s12 = std::sin(q[0] - q[1]), c12 = std::cos(q[0] - q[1]);
  Mat3 J;
  J << -r.a1 * s1 - r.a2 * s12, r.a2 * s12, 0.0,
        r.a1 * c1 + r.a2 * c12, -r.a2 * c12, 0.0,
        0.0, 0.0, -1.0;
  return J;
}

}  // namespace vservo
