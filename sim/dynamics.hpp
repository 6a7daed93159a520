#pragma once
// Thin-rod Lagrange dynamics with Coulomb friction (docs/model.md, section 2):
//   tau = M(q) qdd + N(q, qd) + F(qd)

#include "sim/model.hpp"

namespace vservo {

// q => M (3x3, kg m^2 / kg), symmetric positive definite
Mat3 mass_matrix(const Robot& r, const Vec3& q);

// (q, qd) => N: Coriolis, centrifugal and gravity terms (N m, N m, N)
Vec3 bias_forces(const Robot& r, const Vec3& q, const Vec3& qd);

// qd => F = b sgn(qd) (N m, N m, N); zero when friction is disabled
Vec3 friction_forces(const Robot& r, const Vec3& qd);

// (q, qd, tau) => qdd = M^-1 (tau - N - F) (rad/s^2, rad/s^2, m/s^2)
Vec3 forward_dynamics(const Robot& r, const Vec3& q, const Vec3& qd, const Vec3& tau);
// The same with cos q2, sin q2 already known (M and N depend on q through q2 only).
Vec3 forward_dynamics(const Robot& r, double cos_q2, double sin_q2, const Vec3& qd,
                      const Vec3& tau);

// (q, qd, qdd) => tau = M qdd + N + F
Vec3 inverse_dynamics(const Robot& r, const Vec3& q, const Vec3& qd, const Vec3& qdd);

// Mechanical energy T + V (J); V = -m3 g q3 (gravity along +q3)
double mechanical_energy(const Robot& r, const Vec3& q, const Vec3& qd);

}  // namespace vservo
