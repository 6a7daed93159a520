#include "sim/dynamics.hpp"

#include <cmath>

namespace vservo {

namespace {
double sgn(double v) { return (v > 0.0) - (v < 0.0); }
}  // namespace

namespace {

Mat3 mass_matrix_c2(const Robot& r, double c2) {
  const double m1 = r.mass[0], m2 = r.mass[1], m3 = r.mass[2];
  const double a1a2 = r.a1 * r.a2;
  const double d = (m2 / 3.0 + m3) * r.a2 * r.a2;
  Mat3 M = Mat3::Zero();
  M(0, 0) = (m1 / 3.0 + m2 + m3) * r.a1 * r.a1 + (m2 + 2.0 * m3) * a1a2 * c2 + d;
  M(0, 1) = M(1, 0) = -((m2 / 2.0 + m3) * a1a2 * c2 + d);
  M(1, 1) = d;
  M(2, 2) = m3;
  return M;
}

Vec3 bias_forces_s2(const Robot& r, double s2, const Vec3& qd) {
  const double m2 = r.mass[1], m3 = r.mass[2];
  const double a1a2 = r.a1 * r.a2;
  return Vec3(-a1a2 * s2 * ((m2 + 2.0 * m3) * qd[0] * qd[1] - (m2 / 2.0 + m3) * qd[1] * qd[1]),
              (m2 / 2.0 + m3) * a1a2 * s2 * qd[0] * qd[0],
              -r.gravity * m3);
}

}  // namespace

Mat3 mass_matrix(const Robot& r, const Vec3& q) { return mass_matrix_c2(r, std::cos(q[1])); }

Vec3 bias_forces(const Robot& r, const Vec3& q, const Vec3& qd) {
  return bias_forces_s2(r, std::sin(q[1]), qd);
}

Vec3 friction_forces(const Robot& r, const Vec3& qd) {
  if (!r.friction_enabled) return Vec3::Zero();
  return Vec3(r.friction[0] * sgn(qd[0]), r.friction[1] * sgn(qd[1]), r.friction[2] * sgn(qd[2]));
}

Vec3 forward_dynamics(const Robot& r, const Vec3& q, const Vec3& qd, const Vec3& tau) {
  return forward_dynamics(r, std::cos(q[1]), std::sin(q[1]), qd, tau);
}

Vec3 forward_dynamics(const Robot& r, double cos_q2, double sin_q2, const Vec3& qd,
                      const Vec3& tau) {
  const Mat3 M = mass_matrix_c2(r, cos_q2);
  const Vec3 rhs = tau - bias_forces_s2(r, sin_q2, qd) - friction_forces(r, qd);
  // M is block diagonal: a 2x2 revolute block and the prismatic mass.
  const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  return Vec3((M(1, 1) * rhs[0] - M(0, 1) * rhs[1]) / det,
              (M(0, 0) * rhs[1] - M(1, 0) * rhs[0]) / det,
              rhs[2] / M(2, 2));
}

Vec3 inverse_dynamics(const Robot& r, const Vec3& q, const Vec3& qd, const Vec3& qdd) {
  return mass_matrix(r, q) * qdd + bias_forces(r, q, qd) + friction_forces(r, qd);
}

double mechanical_energy(const Robot& r, const Vec3& q, const Vec3& qd) {
  return 0.5 * qd.dot(mass_matrix(r, q) * qd) - r.mass[2] * r.gravity * q[2];
}

}  // namespace vservo
