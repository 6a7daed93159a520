#pragma once
// One time step of the joint state with tau held over the step (zero-order hold). With velocity
// limits on, the integrated velocity is clamped (before the position update in semi-implicit
// Euler, after the step otherwise): the joint cannot move faster.

#include "sim/plant.hpp"
#include "sim/state.hpp"

namespace vservo {

// qd => qd within the velocity limits, when they are on
inline void clamp_velocity(const Limits& lim, JointVec& qd) {
  if (lim.velocity_enabled) qd = qd.cwiseMax(-lim.velocity).cwiseMin(lim.velocity);
}

// (q, qd, qdd, tau + tau_dist) => q, qd after dt.
//   semi-implicit Euler (thesis): qd += qdd dt, then q += qd dt
//   explicit Euler:               q += qd dt,  qd += qdd dt
//   RK4: classical 4-stage on (q, qd) with qdd = M^-1 (tau - N - F) from the plant
void integrate(const Plant& p, Integrator method, const Limits& lim, double dt, State& s);
inline void integrate(const Robot& r, Integrator method, const Limits& lim, double dt, State& s) {
  integrate(Plant::analytic(r), method, lim, dt, s);
}

}  // namespace vservo
