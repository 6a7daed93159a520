// The closed loop: the thesis' TRAJ1 bounds, the row contract of the trace, determinism,
// divergence.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "io/scenario.hpp"
#include "sim/dynamics.hpp"
#include "sim/simulation.hpp"

#ifndef VSERVO_SOURCE_DIR
#error "VSERVO_SOURCE_DIR must point at the repository"
#endif

#include "support.hpp"

namespace {

using vservo::test::error_of;
using vservo::test::model_of;
using vservo::test::shipped;


std::vector<vservo::State> trace(const vservo::Model& m, long every) {
  std::vector<vservo::State> rows;
  vservo::run(m, every, [&](const vservo::State& s) { rows.push_back(s); });
  return rows;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST_CASE("TRAJ1 tracks within the thesis' bounds (Fig 5.2-1)", "[simulation]") {
  const vservo::Scenario sc = shipped("traj1.yaml");
  const vservo::Model& m = sc.model;
  struct Row {
    double t;
    vservo::Vec3 q, q_des, qd_des, e;
  };
  std::vector<Row> rows;
  rows.reserve(static_cast<std::size_t>(vservo::step_count(m)));
  vservo::run(m, 1, [&](const vservo::State& s) { rows.push_back({s.t, s.q, s.ref.q, s.ref.qd, s.e}); });
  REQUIRE(rows.size() == static_cast<std::size_t>(vservo::step_count(m)));

  constexpr double kStartup = 0.5;         // s, the thesis' start-up spikes are excluded
  constexpr double kRevoluteBound = 0.003; // rad, thesis: joint 1-2 errors < 0.003 rad
  const double p2 = m.cameras.side.pixel_size;
  // Image errors are whole pixels, up to the rounding of q_img = d1 - K p2 to an ulp of
  // d1 ~ 0.9 m: 1.1e-16 m = 2.2e-13 px for each image (measured 2.2e-13 px).
  constexpr double kWholeTol = 1e-12;  // px
  std::vector<double> e3, e3_true;
  double max_e12 = 0;
  for (const auto& s : rows) {
    if (s.t < kStartup) continue;
    max_e12 = std::max({max_e12, std::abs(s.q_des[0] - s.q[0]), std::abs(s.q_des[1] - s.q[1])});
    e3.push_back(s.e[2]);
    e3_true.push_back(s.q_des[2] - s.q[2]);
  }
  CHECK(max_e12 < kRevoluteBound);  // measured 1.1e-3 rad (joint 2)

  // Joint 3 image error: a multiple of the side camera's pixel, within -2.5 .. 0 mm. The
  // reversals' transients give the extremes: a jump 2 v3 of the desired velocity rings
  // 2 v3 / wn exp(-zeta / sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta)) = 1.29 mm deep on
  // the -1.35 mm balance, the friction flip taking back ~0.25 mm: -2.4 mm true, -5 px in the
  // image (measured -2.41 mm; -5 and 0 px).
  const auto [lo, hi] = std::minmax_element(e3.begin(), e3.end());
  CHECK(*lo >= -5 * p2 - 1e-12);
  CHECK(*hi <= 0.0);
  for (double e : e3) CHECK(std::abs(e / p2 - std::round(e / p2)) < kWholeTol);
  const double m3 = m.robot.mass[2], kp3 = m.controller.kp[2], kd3 = m.controller.kd[2];
  const double gm3 = m.robot.gravity * m3, b3 = m.robot.friction[2];
  const double v3 = std::get<vservo::Traj1>(m.trajectory).velocity[2];
  const double wn = std::sqrt(kp3 / m3), zeta = kd3 / (2.0 * std::sqrt(kp3 * m3));
  const double c = std::sqrt(1.0 - zeta * zeta);
  const double ring = 2.0 * v3 / wn * std::exp(-zeta / c * std::atan(c / zeta));
  CHECK(*std::min_element(e3_true.begin(), e3_true.end()) >= (-gm3 - b3) / kp3 - ring - p2);
  // Its median sits at the gravity sag quantised to 0.5 mm: -1.0 .. -1.5 mm.
  const double med = median(e3);
  CHECK(med >= -3 * p2 - 1e-12);
  CHECK(med <= -2 * p2 + 1e-12);

  // Statics: at constant velocity Kp3 e3 balances gravity and Coulomb friction,
  // Kp3 e = -g m3 +- b3; the digitised feedback adds at most one pixel either way.
  const double med_true = median(e3_true);
  CHECK(med_true >= (-gm3 - b3) / kp3 - p2);
  CHECK(med_true <= (-gm3 + b3) / kp3 + p2);

  // Away from the reversals (every 2 s; 0.1 s is 4 decay times 1 / sigma of their ringing)
  // joint 3 is in that balance at every step: the image error, a whole number of pixels,
  // chatters between the two multiples of p2 around (-g m3 - b3 sgn(qd3_des)) / Kp3 (-2.70 px
  // one way, -2.20 px the other: -3 or -2 px, the thesis' "-1.5 to -1 mm"), and the true
  // error is within two pixels of the balance (one to the image error, one of digitisation;
  // measured 0.59 px).
  constexpr double kReversalMargin = 0.1;  // s
  double worst_true = 0.0;
  for (const auto& s : rows) {
    if (s.t < kStartup || std::abs(s.t - 2.0 * std::round(s.t / 2.0)) < kReversalMargin) continue;
    const double balance = (-gm3 - b3 * (s.qd_des[2] > 0.0 ? 1.0 : -1.0)) / kp3;
    const double px = std::round(s.e[2] / p2);
    INFO("t = " << s.t << ": e3 = " << px << " px, balance " << balance / p2 << " px");
    REQUIRE((px == std::floor(balance / p2) || px == std::ceil(balance / p2)));
    worst_true = std::max(worst_true, std::abs(s.q_des[2] - s.q[2] - balance));
  }
  CHECK(worst_true <= 2.0 * p2);
}

TEST_CASE("every row holds its state, the torque applied and the acceleration it produced",
          "[simulation]") {
  const vservo::Model m = shipped("traj3.yaml", {"simulation.duration=0.5"}).model;
  const std::vector<vservo::State> rows = trace(m, 1);
  // M qdd + N + F against the solve of M qdd = tau - N - F: cond(M) < 50 times a few eps
  // (measured 3.4e-15; test_dynamics.cpp)
  constexpr double kRel = 3e-14;
  // the integrator's own operations: exact, bar a fused multiply-add in one of the two
  // (an ulp; measured exact)
  constexpr double kStepRel = 4.5e-16;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const vservo::State& s = rows[k];
    // tau + tau_dist = M qdd + N + F, independently of how qdd was obtained.
    const vservo::Vec3 tau = vservo::inverse_dynamics(s.robot, s.q, s.qd, s.qdd);
    REQUIRE((tau - s.tau - s.tau_dist).norm() <= kRel * (1.0 + s.tau.norm()));
    // The next row follows by semi-implicit Euler from this one.
    const vservo::Vec3 qd_next = s.qd + s.qdd * m.sim.dt;
    const vservo::Vec3 q_next = s.q + qd_next * m.sim.dt;
    REQUIRE((rows[k + 1].qd - qd_next).norm() <= kStepRel * (1.0 + qd_next.norm()));
    REQUIRE((rows[k + 1].q - q_next).norm() <= kStepRel * (1.0 + q_next.norm()));
  }
}

TEST_CASE("log_every keeps every N-th step", "[simulation]") {
  const vservo::Model m = shipped("traj2.yaml", {"simulation.duration=0.1"}).model;
  const auto all = trace(m, 1);
  const auto some = trace(m, 7);
  REQUIRE(some.size() == (all.size() + 6) / 7);
  for (std::size_t i = 0; i < some.size(); ++i) {
    CHECK(some[i].step == static_cast<long>(7 * i));
    CHECK(some[i].q == all[7 * i].q);
  }
}

TEST_CASE("the same scenario gives the same numbers", "[simulation]") {
  const vservo::Model m = shipped("traj3.yaml", {"simulation.duration=0.3"}).model;
  const auto a = trace(m, 1), b = trace(m, 1);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].q == b[i].q);
    REQUIRE(a[i].tau == b[i].tau);
  }
}

TEST_CASE("a diverging run stops and says where", "[simulation]") {
  // Kd dt / M far above 2: the explicit damping term overshoots and blows up.
  const vservo::Model m =
      shipped("traj1.yaml", {"controller.kd=[1e6, 1e6, 1e6]", "simulation.duration=1"}).model;
  long rows = 0;
  const vservo::RunResult r = vservo::run(m, 1, [&](const vservo::State&) { ++rows; });
  CHECK(r.diverged);
  CHECK(r.steps < vservo::step_count(m));
  CHECK(rows == r.steps);
  CHECK_THAT(r.message, Catch::Contains("diverged at t = ") && Catch::Contains("step"));
}

TEST_CASE("each edot source computes the rate it documents", "[simulation]") {
  const auto rows_for = [](const char* src) {
    const vservo::Model m =
        shipped("traj1.yaml", {std::string("controller.edot=") + src, "simulation.duration=0.2",
                               "controller.filter_time_constant=0.002"})
            .model;
    return std::pair(m, trace(m, 1));
  };
  // relative: the engine's operations redone, a few ulps at most (measured exact)
  constexpr double kTol = 1e-15;
  {
    const auto [m, rows] = rows_for("reference");
    for (const auto& s : rows) REQUIRE((s.edot - (s.ref.qd - s.qd)).norm() <= kTol);
  }
  {
    const auto [m, rows] = rows_for("difference");
    CHECK(rows[0].edot == vservo::Vec3::Zero());
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const vservo::Vec3 want = (rows[k].e - rows[k - 1].e) / m.sim.dt;
      REQUIRE((rows[k].edot - want).norm() <= kTol * (1.0 + want.norm()));
    }
  }
  {
    const auto [m, rows] = rows_for("filtered");
    const double alpha = m.sim.dt / (m.controller.filter_tau + m.sim.dt);
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const vservo::Vec3 raw = (rows[k].e - rows[k - 1].e) / m.sim.dt;
      const vservo::Vec3 want = rows[k - 1].edot + alpha * (raw - rows[k - 1].edot);
      REQUIRE((rows[k].edot - want).norm() <= kTol * (1.0 + want.norm()));
    }
  }
}
