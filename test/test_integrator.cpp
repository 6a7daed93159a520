// The three integrators: the update order of the Euler schemes by hand, and closed-form
// motion of the prismatic joint under a constant force.

#include <catch2/catch.hpp>

#include <cmath>

#include "sim/dynamics.hpp"
#include "sim/integrator.hpp"
#include "sim/state.hpp"

using vservo::Integrator;
using vservo::Robot;
using vservo::State;
using vservo::Vec3;

namespace {

// One step of O(1) numbers: a couple of roundings each, 1e-15.
constexpr double kStepTol = 1e-15;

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
  // 1000 accumulations of O(0.1) values: 1e-13 m
  constexpr double kTol = 1e-12;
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
  // rounding remains: 1000 steps of O(1) values, < 1e-12 m. Also with gravity, whose force
  // m3 g along +q3 adds to F.
  constexpr double kF = 3.0;  // N
  constexpr double kDt = 1e-3;
  constexpr long kSteps = 1000;
  constexpr double kTol = 1e-12;  // m, m/s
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
  constexpr double kMinRatio = 12.0;  // 16 asymptotically; a 2nd/3rd-order bug gives 4 or 8
  CHECK(e1 / e2 > kMinRatio);
  // (omega dt)^4 / 120 per unit time with omega ~ 5 rad/s: ~1e-9 rad; 1e-7 rad allows the
  // stiffer coupled phases
  constexpr double kRk4ErrTol = 1e-7;  // rad
  CHECK(e1 < kRk4ErrTol);
}
