#include "sim/control/joint_velocity.hpp"

#include <algorithm>

namespace vservo {

void JointVelocityLaw::control(const Observation& o, double, ControlMemory& mem) const {
  const int n = o.dof();
  JointVec q, qd;
  measured_joints(o, q, qd);
  mem.e.resize(n), mem.edot.resize(n), mem.qd_ref.resize(n);
  const bool bounded = p_.max_velocity.size() > 0;
  for (int i = 0; i < n; ++i) {
    // a camera-measured joint's error in image space, against the desired pose's image
    mem.e[i] = o.source[i] == Source::camera ? o.q_des_img[i] - q[i] : o.ref.q[i] - q[i];
    mem.edot[i] = o.ref.qd[i] - qd[i];
    const double v = (p_.feed_forward ? o.ref.qd[i] : 0.0) + p_.lambda[i] * mem.e[i];
    mem.qd_ref[i] = bounded ? std::clamp(v, -p_.max_velocity[i], p_.max_velocity[i]) : v;
  }
}

}  // namespace vservo
