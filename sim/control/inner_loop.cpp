#include "sim/control/inner_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vservo {

void inner_loop(const InnerLoop& c, const RobotModel* nominal, RobotData* data, const Limits& lim,
                double dt, const JointVec& q_meas, const JointVec& qd_meas, ControlMemory& mem) {
  const int n = static_cast<int>(q_meas.size());
  if (mem.integral.size() != n) mem.integral.setZero(n);
  mem.tau_cmd.resize(n), mem.tau.resize(n);
  JointVec g = JointVec::Zero(n);
  if (c.gravity) {
    if (!nominal || !data) throw std::logic_error("inner_loop: gravity feed-forward needs the nominal robot");
    g = nominal->bias_forces(*data, q_meas, JointVec::Zero(n));
  }
  for (int i = 0; i < n; ++i) {
    const double ev = mem.qd_ref[i] - qd_meas[i];
    const double integral = mem.integral[i] + ev * dt;
    double tau = g[i] + c.kv[i] * ev + c.ki[i] * integral;
    if (lim.torque_enabled && std::abs(tau) > lim.torque[i])
      tau = g[i] + c.kv[i] * ev + c.ki[i] * mem.integral[i];  // frozen: the integral stays
    else
      mem.integral[i] = integral;
    mem.tau_cmd[i] = tau;
    mem.tau[i] = lim.torque_enabled ? std::min(std::max(tau, -lim.torque[i]), lim.torque[i]) : tau;
  }
}

}  // namespace vservo
