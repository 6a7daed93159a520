#pragma once
// One time step of the joint state with tau held over the step (zero-order hold).

#include "sim/state.hpp"

namespace vservo {

// (q, qd, qdd, tau) => q, qd after dt.
//   semi-implicit Euler (thesis): qd += qdd dt, then q += qd dt
//   explicit Euler:               q += qd dt,  qd += qdd dt
//   RK4: classical 4-stage on (q, qd) with qdd = M^-1 (tau - N - F)
void integrate(const Robot& r, Integrator method, double dt, State& s);

}  // namespace vservo
