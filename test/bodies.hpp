#pragma once
// The SCARA's three bodies written from their geometry alone (not from sim/dynamics): the
// energies a test compares the engine's M, N and motion against. Link 1 a thin rod about the
// base axis, link 2 a thin rod at the absolute angle q1 - q2, m3 a point at O2 in (x, y) at
// height d1 - q3; links 1 and 2 lie in the top plane at height d1; gravity along -z.
// Also the torques these bodies' Euler-Lagrange equations ask for.

#include <cmath>

#include "sim/model.hpp"

namespace vservo::test {

// Velocities by rigid-body kinematics (omega x r), differentiated by hand:
//   v(O1) = a1 qd1 (-S1, C1),  v(rod 2 centre) = v(O1) + (a2/2)(qd1 - qd2)(-S12, C12),
//   v(m3) = v(O1) + a2 (qd1 - qd2)(-S12, C12) - qd3 z.
struct BodyVelocities {
  Vec3 rod2_centre;  // m/s
  Vec3 mass3;        // m/s
  double w1 = 0.0;   // rad/s, absolute rate of rod 1
  double w2 = 0.0;   // rad/s, absolute rate of rod 2
};

inline BodyVelocities body_velocities(const Robot& r, const Vec3& q, const Vec3& qd) {
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s12 = std::sin(q[0] - q[1]), c12 = std::cos(q[0] - q[1]);
  const double w2 = qd[0] - qd[1];
  const Vec3 v1(-r.a1 * qd[0] * s1, r.a1 * qd[0] * c1, 0.0);
  const Vec3 dir2(-s12, c12, 0.0);  // d/dphi of link 2's unit vector
  BodyVelocities v;
  v.rod2_centre = v1 + 0.5 * r.a2 * w2 * dir2;
  v.mass3 = v1 + r.a2 * w2 * dir2 + Vec3(0.0, 0.0, -qd[2]);
  v.w1 = qd[0];
  v.w2 = w2;
  return v;
}

// T of rod 1 about its end (m a^2 / 3), rod 2 about its centre (m a^2 / 12) plus its
// centre's translation, point m3 (J).
inline double kinetic_energy(const Robot& r, const Vec3& q, const Vec3& qd) {
  const double m1 = r.mass[0], m2 = r.mass[1], m3 = r.mass[2];
  const BodyVelocities v = body_velocities(r, q, qd);
  return 0.5 * (m1 * r.a1 * r.a1 / 3.0) * v.w1 * v.w1 +
         0.5 * m2 * v.rod2_centre.squaredNorm() + 0.5 * (m2 * r.a2 * r.a2 / 12.0) * v.w2 * v.w2 +
         0.5 * m3 * v.mass3.squaredNorm();
}

// V = g sum m_i z_i (J): the rods at height d1, m3 at d1 - q3.
inline double potential_energy(const Robot& r, const Vec3& q) {
  return r.gravity * ((r.mass[0] + r.mass[1]) * r.d1 + r.mass[2] * (r.d1 - q[2]));
}

// The mass matrix the bodies imply, by polarisation of T (exact: T is quadratic in qd).
inline Mat3 mass_matrix_of_bodies(const Robot& r, const Vec3& q) {
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec3 ei = Vec3::Unit(i), ej = Vec3::Unit(j);
      M(i, j) = kinetic_energy(r, q, ei + ej) - kinetic_energy(r, q, ei) - kinetic_energy(r, q, ej);
    }
  return M;
}

// tau from the Lagrangian of these bodies, never through the engine's M or N:
// tau = d/dt dT/dqd - dT/dq + dV/dq + b sgn(qd).
//  - dT/dqd: T is quadratic in qd, so a central difference of any step is exact; step
//    1 rad/s (m/s) leaves rounding only, eps T ~ 1e-14.
//  - d/dt along q(t) = q + qd t + qdd t^2 / 2 and dT/dq: central differences of step h,
//    truncation h^2 / 6 times a third derivative, rounding eps |p| / h.
//  - V is linear in q: its central difference is exact.
inline Vec3 lagrange_tau(const Robot& r, const Vec3& q, const Vec3& qd, const Vec3& qdd,
                         double h) {
  const auto momentum = [&r](const Vec3& x, const Vec3& v) {
    Vec3 p;
    for (int i = 0; i < 3; ++i)
      p[i] = 0.5 * (kinetic_energy(r, x, v + Vec3::Unit(i)) -
                    kinetic_energy(r, x, v - Vec3::Unit(i)));
    return p;
  };
  const Vec3 dp_dt = (momentum(q + h * qd + 0.5 * h * h * qdd, qd + h * qdd) -
                      momentum(q - h * qd + 0.5 * h * h * qdd, qd - h * qdd)) /
                     (2.0 * h);
  Vec3 dT_dq, dV_dq;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = h * Vec3::Unit(i);
    dT_dq[i] = (kinetic_energy(r, q + e, qd) - kinetic_energy(r, q - e, qd)) / (2.0 * h);
    dV_dq[i] = (potential_energy(r, q + e) - potential_energy(r, q - e)) / (2.0 * h);
  }
  Vec3 friction = Vec3::Zero();
  if (r.friction_enabled)
    for (int i = 0; i < 3; ++i) friction[i] = r.friction[i] * ((qd[i] > 0.0) - (qd[i] < 0.0));
  return dp_dt - dT_dq + dV_dq + friction;
}

}  // namespace vservo::test
