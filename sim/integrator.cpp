#include "sim/integrator.hpp"

#include "sim/dynamics.hpp"

namespace vservo {

JointVec Plant::accelerations(const JointVec& q, const JointVec& qd, const JointVec& f) const {
  if (scara) return forward_dynamics(*scara, Vec3(q), Vec3(qd), Vec3(f));
  return arm->forward_dynamics(*data, q, qd, f);
}

void integrate(const Plant& p, Integrator method, const Limits& lim, double dt, State& s) {
  const auto clamp = [&lim](JointVec& v) { clamp_velocity(lim, v); };
  const int n = s.dof();
  switch (method) {
    case Integrator::semi_implicit_euler:
      for_each_joint(n, [&](int i) { s.qd[i] += s.qdd[i] * dt; });
      clamp(s.qd);
      for_each_joint(n, [&](int i) { s.q[i] += s.qd[i] * dt; });
      return;
    case Integrator::explicit_euler:
      s.q += s.qd * dt;
      s.qd += s.qdd * dt;
      break;
    case Integrator::rk4: {
      const JointVec f = s.tau + s.tau_dist;
      const JointVec q = s.q, v = s.qd;
      const JointVec& k1v = v;
      const JointVec& k1a = s.qdd;
      const JointVec k2v = v + 0.5 * dt * k1a;
      const JointVec k2a = p.accelerations(q + 0.5 * dt * k1v, k2v, f);
      const JointVec k3v = v + 0.5 * dt * k2a;
      const JointVec k3a = p.accelerations(q + 0.5 * dt * k2v, k3v, f);
      const JointVec k4v = v + dt * k3a;
      const JointVec k4a = p.accelerations(q + dt * k3v, k4v, f);
      s.q = q + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      s.qd = v + dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
      break;
    }
  }
  clamp(s.qd);
}

}  // namespace vservo
