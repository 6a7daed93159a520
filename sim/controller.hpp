#pragma once
// Independent-joint PD on image-space errors (model-notes section 3): tau = Kp e + Kd edot.

#include "sim/state.hpp"

namespace vservo {

// (q_des_img, q_img, ref.qd, qd, e_prev, edot) => e, edot, e_prev, tau
void pd_control(const Controller& c, double dt, State& s);

}  // namespace vservo
