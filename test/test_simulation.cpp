// The closed loop: the thesis' TRAJ1 bounds, the row contract of the trace, determinism,
// divergence.

#include <catch2/catch.hpp>

#include <algorithm>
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
  const std::vector<vservo::State> rows = trace(m, 1);
  REQUIRE(rows.size() == static_cast<std::size_t>(vservo::step_count(m)));

  constexpr double kStartup = 0.5;         // s, the thesis' start-up spikes are excluded
  constexpr double kRevoluteBound = 0.003; // rad, thesis: joint 1-2 errors < 0.003 rad
  const double p2 = m.cameras.side.pixel_size;
  std::vector<double> e3, e3_true;
  double max_e12 = 0;
  for (const auto& s : rows) {
    if (s.t < kStartup) continue;
    max_e12 = std::max({max_e12, std::abs(s.ref.q[0] - s.q[0]), std::abs(s.ref.q[1] - s.q[1])});
    e3.push_back(s.e[2]);
    e3_true.push_back(s.ref.q[2] - s.q[2]);
  }
  CHECK(max_e12 < kRevoluteBound);

  // Joint 3 image error: a multiple of the side camera's pixel, within -2.5 .. +0.5 mm.
  const auto [lo, hi] = std::minmax_element(e3.begin(), e3.end());
  CHECK(*lo >= -5 * p2 - 1e-12);
  CHECK(*hi <= 1 * p2 + 1e-12);
  for (double e : e3) CHECK(std::abs(e / p2 - std::round(e / p2)) < 1e-9);
  // Its median sits at the gravity sag quantised to 0.5 mm: -1.0 .. -1.5 mm.
  const double med = median(e3);
  CHECK(med >= -3 * p2 - 1e-12);
  CHECK(med <= -2 * p2 + 1e-12);

  // Statics: at constant velocity Kp3 e3 balances gravity and Coulomb friction,
  // Kp3 e = -g m3 +- b3; the digitised feedback adds at most one pixel either way.
  const double kp3 = m.controller.kp[2], gm3 = m.robot.gravity * m.robot.mass[2];
  const double b3 = m.robot.friction[2];
  const double med_true = median(e3_true);
  CHECK(med_true >= (-gm3 - b3) / kp3 - p2);
  CHECK(med_true <= (-gm3 + b3) / kp3 + p2);
}

TEST_CASE("every row holds its state, the torque applied and the acceleration it produced",
          "[simulation]") {
  const vservo::Model m = shipped("traj3.yaml", {"simulation.duration=0.5"}).model;
  const std::vector<vservo::State> rows = trace(m, 1);
  constexpr double kRel = 1e-9;  // the same arithmetic in another order
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const vservo::State& s = rows[k];
    // tau + tau_dist = M qdd + N + F, independently of how qdd was obtained.
    const vservo::Vec3 tau = vservo::inverse_dynamics(s.robot, s.q, s.qd, s.qdd);
    REQUIRE((tau - s.tau - s.tau_dist).norm() <= kRel * (1.0 + s.tau.norm()));
    // The next row follows by semi-implicit Euler from this one.
    const vservo::Vec3 qd_next = s.qd + s.qdd * m.sim.dt;
    const vservo::Vec3 q_next = s.q + qd_next * m.sim.dt;
    REQUIRE((rows[k + 1].qd - qd_next).norm() <= 1e-12 * (1.0 + qd_next.norm()));
    REQUIRE((rows[k + 1].q - q_next).norm() <= 1e-12 * (1.0 + q_next.norm()));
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
  constexpr double kTol = 1e-9;  // relative, rounding only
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
