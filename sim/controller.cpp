#include "sim/controller.hpp"

namespace vservo {

void pd_control(const Controller& c, const Limits& lim, double dt, State& s) {
  // Each joint's error from its source: image space (camera) or joint space (sensor); the
  // velocity of edot = qd_des - qd likewise: the joint's velocity, or what its sensor implies.
  Vec3 qd_meas = s.qd;
  for (int i = 0; i < 3; ++i) {
    if (s.source[i] == Source::camera) {
      s.e[i] = s.q_des_img[i] - s.q_img[i];
    } else {
      s.e[i] = s.ref.q[i] - s.q_sens[i];
      qd_meas[i] = s.qd_sens[i];
    }
  }
  // A joint whose source just changed has no previous error in its new space: its difference
  // starts from zero there too (a bumpless switch, as the thesis' seamless transition).
  for (int i = 0; i < 3; ++i)
    if (s.source[i] != s.source_prev[i]) s.e_prev[i] = s.e[i];
  const bool first = s.step == 0;  // no previous image: the difference starts at zero
  switch (c.edot) {
    case EdotSource::reference:
      s.edot = s.ref.qd - qd_meas;
      break;
    case EdotSource::difference:
      s.edot = first ? Vec3::Zero() : Vec3((s.e - s.e_prev) / dt);
      break;
    case EdotSource::filtered: {
      const Vec3 raw = first ? Vec3::Zero() : Vec3((s.e - s.e_prev) / dt);
      const double alpha = dt / (c.filter_tau + dt);
      s.edot = first ? raw : Vec3(s.edot + alpha * (raw - s.edot));
      break;
    }
  }
  s.e_prev = s.e;
  for (int i = 0; i < 3; ++i) s.source_prev[i] = s.source[i];
  s.tau_cmd = c.kp.cwiseProduct(s.e) + c.kd.cwiseProduct(s.edot);
  s.tau = lim.torque_enabled ? Vec3(s.tau_cmd.cwiseMax(-lim.torque).cwiseMin(lim.torque))
                             : s.tau_cmd;
}

}  // namespace vservo
