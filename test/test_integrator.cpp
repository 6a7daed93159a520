// The three integrators: the update order of the Euler schemes by hand, and closed-form
// motion of the prismatic joint under a constant force.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "sim/dynamics.hpp"
#include "sim/integrator.hpp"
#include "sim/state.hpp"

using vservo::Integrator;
using vservo::Robot;
using vservo::State;
using vservo::Vec3;

namespace {

// One step of numbers below 2: one or two roundings of half an ulp (2.2e-16) each
// (measured 0 and 2.8e-17).
constexpr double kStepTol = 4.5e-16;

State hand_state() {
  State s;
  s.q = Vec3(0.1, 0.2, 0.3);
  s.qd = Vec3(1.0, -2.0, 0.5);
  s.qdd = Vec3(10.0, 20.0, -30.0);
  s.tau = Vec3::Zero();
  return s;
}

// A robot whose prismatic joint moves alone under a constant force: no friction, the
// revolute joints at rest (N1 = N2 = 0 when qd1 = qd2 = 0; M is block diagonal).
Robot prismatic_robot(double gravity) {
  Robot r;
  r.friction_enabled = false;
  r.gravity = gravity;
  return r;
}

}  // namespace

TEST_CASE("semi-implicit Euler updates the velocity first then the position", "[integrator]") {
  // by hand, dt = 0.01: qd = (1, -2, 0.5) + 0.01 (10, 20, -30) = (1.1, -1.8, 0.2)
  //                      q  = (0.1, 0.2, 0.3) + 0.01 (1.1, -1.8, 0.2) = (0.111, 0.182, 0.302)
  State s = hand_state();
  vservo::integrate(Robot{}, Integrator::semi_implicit_euler, vservo::Limits{}, 0.01, s);
  CHECK(s.qd[0] == Approx(1.1).margin(kStepTol));
  CHECK(s.qd[1] == Approx(-1.8).margin(kStepTol));
  CHECK(s.qd[2] == Approx(0.2).margin(kStepTol));
  CHECK(s.q[0] == Approx(0.111).margin(kStepTol));
  CHECK(s.q[1] == Approx(0.182).margin(kStepTol));
  CHECK(s.q[2] == Approx(0.302).margin(kStepTol));
}

TEST_CASE("explicit Euler updates the position first then the velocity", "[integrator]") {
  // by hand, dt = 0.01: q  = (0.1, 0.2, 0.3) + 0.01 (1, -2, 0.5) = (0.11, 0.18, 0.305)
  //                      qd = (1, -2, 0.5) + 0.01 (10, 20, -30) = (1.1, -1.8, 0.2)
  State s = hand_state();
  vservo::integrate(Robot{}, Integrator::explicit_euler, vservo::Limits{}, 0.01, s);
  CHECK(s.q[0] == Approx(0.11).margin(kStepTol));
  CHECK(s.q[1] == Approx(0.18).margin(kStepTol));
  CHECK(s.q[2] == Approx(0.305).margin(kStepTol));
  CHECK(s.qd[0] == Approx(1.1).margin(kStepTol));
  CHECK(s.qd[1] == Approx(-1.8).margin(kStepTol));
  CHECK(s.qd[2] == Approx(0.2).margin(kStepTol));
}

TEST_CASE("the Euler schemes follow their closed forms under constant acceleration",
          "[integrator]") {
  // With constant a, after k steps qd_k = qd0 + k a dt for both; the position sums the
  // velocities at the end (semi-implicit) or the start (explicit) of each step:
  //   semi-implicit: q_k = q0 + k qd0 dt + a dt^2 k (k + 1) / 2
  //   explicit:      q_k = q0 + k qd0 dt + a dt^2 k (k - 1) / 2
  // (exact motion: a dt^2 k^2 / 2, between the two).
  const Robot r = prismatic_robot(0.0);
  constexpr double kF = 3.0;  // N on the prismatic joint
  constexpr double kDt = 1e-3;
  constexpr long kSteps = 1000;
  // 1000 accumulations of O(0.1) values: 1e-13 m, m/s (measured 1.1e-14)
  constexpr double kTol = 1e-13;
  const double a = kF / r.mass[2];
  for (const Integrator method : {Integrator::semi_implicit_euler, Integrator::explicit_euler}) {
    State s;
    s.q = Vec3(0.0, 0.4, 0.05);
    s.qd = Vec3(0.0, 0.0, -0.2);
    s.tau = Vec3(0.0, 0.0, kF);
    for (long k = 1; k <= kSteps; ++k) {
      s.qdd = vservo::forward_dynamics(r, s.q, s.qd, s.tau);
      vservo::integrate(r, method, vservo::Limits{}, kDt, s);
    }
    const double k = static_cast<double>(kSteps);
    const double extra = method == Integrator::semi_implicit_euler ? k * (k + 1) : k * (k - 1);
    CHECK(s.qd[2] == Approx(-0.2 + k * a * kDt).margin(kTol));
    CHECK(s.q[2] == Approx(0.05 - 0.2 * k * kDt + a * kDt * kDt * extra / 2).margin(kTol));
    CHECK(s.q[0] == 0.0);
    CHECK(s.q[1] == 0.4);
  }
}

TEST_CASE("RK4 moves the prismatic joint exactly under a constant force", "[integrator]") {
  // q3(t) = q30 + qd30 t + F / (2 m3) t^2: RK4 integrates a quadratic exactly, so only
  // rounding remains: 1000 steps of O(1) values, ~1000 x 2.2e-16 (measured 9.4e-14 with
  // gravity). Also with gravity, whose force m3 g along +q3 adds to F.
  constexpr double kF = 3.0;  // N
  constexpr double kDt = 1e-3;
  constexpr long kSteps = 1000;
  constexpr double kTol = 3e-13;  // m, m/s
  constexpr double kQ30 = 0.05, kQd30 = -0.2;
  for (const double g : {0.0, 9.81}) {
    const Robot r = prismatic_robot(g);
    const double a = (kF + r.mass[2] * g) / r.mass[2];
    State s;
    s.q = Vec3(-1.0, 0.4, kQ30);
    s.qd = Vec3(0.0, 0.0, kQd30);
    s.tau = Vec3(0.0, 0.0, kF);
    for (long k = 1; k <= kSteps; ++k) {
      s.qdd = vservo::forward_dynamics(r, s.q, s.qd, s.tau);
      vservo::integrate(r, Integrator::rk4, vservo::Limits{}, kDt, s);
      const double t = static_cast<double>(k) * kDt;
      INFO("g = " << g << "  t = " << t);
      REQUIRE(s.q[2] == Approx(kQ30 + kQd30 * t + 0.5 * a * t * t).margin(kTol));
      REQUIRE(s.qd[2] == Approx(kQd30 + a * t).margin(kTol));
    }
    CHECK(s.q[0] == -1.0);  // the revolute joints stay at rest
    CHECK(s.q[1] == 0.4);
    CHECK(s.qd.head<2>().isZero(0.0));
  }
}

TEST_CASE("RK4 is fourth-order accurate on the coupled revolute joints", "[integrator]") {
  // Zero torque, no friction or gravity: the end state at t = 0.5 s converges at order 4.
  // Error estimated against a run at dt/8 (Richardson): e(dt) / e(dt/2) -> 16.
  Robot r;
  r.friction_enabled = false;
  r.gravity = 0.0;
  const auto run = [&](double dt) {
    State s;
    s.q = Vec3(0.2, 1.0, 0.0);
    s.qd = Vec3(3.0, -4.0, 0.0);
    s.tau = Vec3::Zero();
    const long n = std::lround(0.5 / dt);
    for (long k = 0; k < n; ++k) {
      s.qdd = vservo::forward_dynamics(r, s.q, s.qd, s.tau);
      vservo::integrate(r, Integrator::rk4, vservo::Limits{}, dt, s);
    }
    return s.q;
  };
  // dt = 2.5 ms: in the asymptotic range (at 10 ms and above the error terms of different
  // orders still partly cancel), truncation ~1e-8 rad, far above rounding (~1e-14).
  constexpr double kDt = 2.5e-3;  // s
  const Vec3 ref = run(kDt / 8);  // its own error is ~1/4096 of e(dt)
  const double e1 = (run(kDt) - ref).norm(), e2 = (run(kDt / 2) - ref).norm();
  INFO("error " << e1 << " at dt, " << e2 << " at dt/2");
  // 16 asymptotically (measured 14.4); a 2nd/3rd-order bug gives 4 or 8
  constexpr double kMinRatio = 12.0;
  CHECK(e1 / e2 > kMinRatio);
  // measured 6.8e-9 rad
  constexpr double kRk4ErrTol = 2e-8;  // rad
  CHECK(e1 < kRk4ErrTol);
}

namespace {

// tau_dist_i = A_i cos(w_i t + phase_i): what stage_dynamics adds to tau, sampled at the
// step's start.
Vec3 disturbance(double t) {
  return Vec3(40.0 * std::cos(7.0 * t), -25.0 * std::cos(11.0 * t + 0.3), 30.0 * std::cos(9.0 * t));
}

// One step as the simulation takes it: tau + tau_dist held over the step, qdd from both.
void engine_step(const Robot& r, Integrator method, double dt, double t, State& s) {
  s.tau_dist = disturbance(t);
  s.qdd = vservo::forward_dynamics(r, s.q, s.qd, s.tau + s.tau_dist);
  vservo::integrate(r, method, vservo::Limits{}, dt, s);
}

}  // namespace

TEST_CASE("RK4 applies the disturbance at every stage of the step", "[integrator]") {
  // The engine holds f = tau + tau_dist over the step (zero-order hold). Against the motion
  // under that same piecewise-constant f, RK4 must be exact (prismatic joint) or fourth
  // order (revolute pair); with tau_dist in the first stage only, a step sees a sixth of it.
  constexpr double kDt = 1e-3;       // s
  constexpr double kDuration = 0.5;  // s
  const long steps = std::lround(kDuration / kDt);
  SECTION("the prismatic joint moves exactly under the held forces") {
    // m3 x'' = f_k + m3 g on [t_k, t_k + dt]: a parabola per step. Rounding: 500 steps of
    // values below 0.1 (ulp 1.4e-17) add up to < 7e-15 (measured 4.4e-16).
    const Robot r = prismatic_robot(9.81);
    constexpr double kTol = 4e-15;  // m, m/s
    State s;
    s.q = Vec3(0.0, 0.0, 0.05);
    s.qd = Vec3::Zero();
    s.tau = Vec3(0.0, 0.0, -5.0);
    double x = s.q[2], v = s.qd[2], worst = 0.0;
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * kDt;
      const double a = (s.tau[2] + disturbance(t)[2]) / r.mass[2] + r.gravity;
      x += v * kDt + 0.5 * a * kDt * kDt;
      v += a * kDt;
      engine_step(r, Integrator::rk4, kDt, t, s);
      worst = std::max({worst, std::abs(s.q[2] - x), std::abs(s.qd[2] - v)});
    }
    CHECK(worst < kTol);
  }
  SECTION("the coupled revolute pair converges at fourth order to the held-force motion") {
    // Reference: classical RK4 written here, 64 substeps per engine step, f held over each
    // engine step; its own error is 64^-4 of the engine's.
    Robot r;
    r.friction_enabled = false;
    const auto rhs = [&r](const Vec3& q, const Vec3& qd, const Vec3& f, Vec3& dq, Vec3& dqd) {
      dq = qd;
      dqd = vservo::forward_dynamics(r, q, qd, f);
    };
    const auto reference = [&](double dt) {
      Vec3 q(0.2, 1.0, 0.0), qd(3.0, -4.0, 0.0);
      constexpr int kSub = 64;
      const double h = dt / kSub;
      for (long k = 0; k < std::lround(kDuration / dt); ++k) {
        const Vec3 f = disturbance(static_cast<double>(k) * dt);
        for (int j = 0; j < kSub; ++j) {
          Vec3 a1, b1, a2, b2, a3, b3, a4, b4;
          rhs(q, qd, f, a1, b1);
          rhs(q + 0.5 * h * a1, qd + 0.5 * h * b1, f, a2, b2);
          rhs(q + 0.5 * h * a2, qd + 0.5 * h * b2, f, a3, b3);
          rhs(q + h * a3, qd + h * b3, f, a4, b4);
          q += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
          qd += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
      }
      return q;
    };
    const auto engine = [&](double dt) {
      State s;
      s.q = Vec3(0.2, 1.0, 0.0);
      s.qd = Vec3(3.0, -4.0, 0.0);
      s.tau = Vec3::Zero();
      for (long k = 0; k < std::lround(kDuration / dt); ++k)
        engine_step(r, Integrator::rk4, dt, static_cast<double>(k) * dt, s);
      return s.q;
    };
    const double e1 = (engine(kDt) - reference(kDt)).norm();
    const double e2 = (engine(kDt / 2) - reference(kDt / 2)).norm();
    INFO("error " << e1 << " rad at dt, " << e2 << " rad at dt/2");
    // measured 7.9e-10 rad; with the disturbance in the first stage only it is ~2 rad
    constexpr double kErrTol = 2e-9;  // rad
    CHECK(e1 < kErrTol);
    // 16 asymptotically; measured 21.7, 19.0, 17.5, 16.7 at dt = 4, 2, 1, 0.5 ms
    CHECK(e1 / e2 > 14.0);
    CHECK(e1 / e2 < 20.0);
  }
}
