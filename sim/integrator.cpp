#include "sim/integrator.hpp"

#include "sim/dynamics.hpp"

namespace vservo {

void integrate(const Robot& r, Integrator method, const Limits& lim, double dt, State& s) {
  const auto clamp = [&lim](const Vec3& v) {
    return lim.velocity_enabled ? Vec3(v.cwiseMax(-lim.velocity).cwiseMin(lim.velocity)) : v;
  };
  const Vec3 f = s.tau + s.tau_dist;
  switch (method) {
    case Integrator::semi_implicit_euler:
      s.qd = clamp(s.qd + s.qdd * dt);
      s.q += s.qd * dt;
      return;
    case Integrator::explicit_euler:
      s.q += s.qd * dt;
      s.qd += s.qdd * dt;
      break;
    case Integrator::rk4: {
      const Vec3 q = s.q, v = s.qd;
      const Vec3 k1v = v, k1a = s.qdd;
      const Vec3 k2v = v + 0.5 * dt * k1a;
      const Vec3 k2a = forward_dynamics(r, q + 0.5 * dt * k1v, k2v, f);
      const Vec3 k3v = v + 0.5 * dt * k2a;
      const Vec3 k3a = forward_dynamics(r, q + 0.5 * dt * k2v, k3v, f);
      const Vec3 k4v = v + dt * k3a;
      const Vec3 k4a = forward_dynamics(r, q + dt * k3v, k4v, f);
      s.q = q + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      s.qd = v + dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
      break;
    }
  }
  s.qd = clamp(s.qd);
}

}  // namespace vservo
