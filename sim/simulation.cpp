#include "sim/simulation.hpp"

#include <cmath>
#include <sstream>

#include "sim/controller.hpp"
#include "sim/dynamics.hpp"
#include "sim/integrator.hpp"
#include "sim/measurement.hpp"

namespace vservo {

void stage_reference(const Model& m, State& s) {
  s.ref = reference_at(m.robot, m.trajectory, s.t);
}

void stage_measure(const Model& m, State& s) {
  // The digital image changes only when a mark crosses a pixel: between crossings the
  // recovered joints are the same numbers, so they are recomputed only on change.
  s.origins = forward_kinematics(m.robot, s.q);
  const ImagePoints img = project(m.cameras, s.origins);
  if (s.step == 0 || !(img == s.img))
    s.q_img = joints_from_image(m.robot, m.cameras, img, s.step == 0 ? s.q : s.q_img);
  s.img = img;
  s.origins_des = forward_kinematics(m.robot, s.ref.q);
  const ImagePoints img_des = project(m.cameras, s.origins_des);
  if (s.step == 0 || !(img_des == s.img_des))
    s.q_des_img =
        joints_from_image(m.robot, m.cameras, img_des, s.step == 0 ? s.ref.q : s.q_des_img);
  s.img_des = img_des;
}

void stage_control(const Model& m, State& s) { pd_control(m.controller, m.sim.dt, s); }

void stage_dynamics(const Model& m, State& s) {
  s.qdd = forward_dynamics(m.robot, s.q, s.qd, s.tau);
}

void stage_integrate(const Model& m, State& s) {
  integrate(m.robot, m.sim.integrator, m.sim.dt, s);
  ++s.step;
  s.t = static_cast<double>(s.step) * m.sim.dt;
}

State initial_state(const Model& m) {
  State s;
  if (m.sim.has_initial) {
    s.q = m.sim.q0;
    s.qd = m.sim.qd0;
  } else {
    s.q = reference_at(m.robot, m.trajectory, 0.0).q;
    s.qd = Vec3::Zero();
  }
  s.e_prev = s.edot = s.tau = s.qdd = Vec3::Zero();
  return s;
}

void evaluate(const Model& m, State& s) {
  stage_reference(m, s);
  stage_measure(m, s);
  stage_control(m, s);
  stage_dynamics(m, s);
}

std::string divergence_message(const Model& m, const State& s) {
  static const char* names[] = {"q1", "q2", "q3", "qd1", "qd2", "qd3"};
  for (int i = 0; i < 6; ++i) {
    const double v = i < 3 ? s.q[i] : s.qd[i - 3];
    const bool bad = !std::isfinite(v) || (i >= 3 && std::abs(v) > m.sim.max_velocity);
    if (bad) {
      std::ostringstream os;
      os << "simulation diverged at t = " << s.t << " s (step " << s.step << "): " << names[i]
         << " = " << v;
      if (std::isfinite(v)) os << " exceeds simulation.max_velocity = " << m.sim.max_velocity;
      return os.str();
    }
  }
  return "simulation diverged";
}

long step_count(const Model& m) { return std::lround(m.sim.duration / m.sim.dt); }

RunResult run(const Model& m, long log_every, const std::function<void(const State&)>& on_row) {
  RunResult result;
  State s = initial_state(m);
  const long n = step_count(m);
  for (long k = 0; k < n; ++k) {
    evaluate(m, s);
    accumulate(result.metrics, s, m.metrics_transient);
    if (on_row && k % log_every == 0) on_row(s);
    stage_integrate(m, s);
    ++result.steps;
    if (!state_ok(m, s)) {
      result.diverged = true;
      result.message = divergence_message(m, s);
      break;
    }
  }
  return result;
}

}  // namespace vservo
