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
  if (c.type == InnerLoopType::computed_torque) {
    if (!nominal || !data) throw std::logic_error("inner_loop: computed torque needs the nominal robot");
    // the PI as the acceleration each joint should have; the nominal M and b make it so
    JointVec ev = mem.qd_ref - qd_meas, integral = mem.integral + ev * dt;
    const JointMat M = nominal->mass_matrix(*data, q_meas);
    const JointVec b = nominal->bias_forces(*data, q_meas, qd_meas);
    JointVec a = c.kv.cwiseProduct(ev) + c.ki.cwiseProduct(integral);
    JointVec tau = M * a + b;
    if (lim.torque_enabled) {
      // a joint beyond its limit keeps its integral (anti-windup), then the command is remade
      bool frozen = false;
      for (int i = 0; i < n; ++i)
        if (std::abs(tau[i]) > lim.torque[i]) integral[i] = mem.integral[i], frozen = true;
      if (frozen) tau = M * (c.kv.cwiseProduct(ev) + c.ki.cwiseProduct(integral)) + b;
    }
    mem.integral = integral;
    mem.tau_cmd = tau;
    for (int i = 0; i < n; ++i)
      mem.tau[i] = lim.torque_enabled ? std::min(std::max(tau[i], -lim.torque[i]), lim.torque[i]) : tau[i];
    return;
  }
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
