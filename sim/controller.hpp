#pragma once
// Independent-joint PD on image-space errors (docs/model.md, section 4): tau = Kp e + Kd edot,
// saturated at the torque limits when they are on.

#include "sim/state.hpp"

namespace vservo {

// (source, source_prev, q_des_img, q_img, ref, q_sens, qd_sens, qd, e_prev, edot)
//   => e, edot, e_prev, source_prev, tau_cmd, tau
void pd_control(const Controller& c, const Limits& lim, double dt, State& s);

}  // namespace vservo
