// Run metrics recomputed here from every step of the trace, by their documented definitions
// (docs/scenario-schema.md, metrics), and the number of steps a run takes.

#include <catch2/catch.hpp>

#include <cmath>

#include "sim/simulation.hpp"

#include "metrics_replay.hpp"
#include "support.hpp"

using vservo::test::model_of;

TEST_CASE("the metrics are their definitions over every step of the run", "[metrics]") {
  // A torque-limited TRAJ1 (saturating at the start, then settling), 1.5 s: every metric is
  // non-trivial. Maxima are exact; the RMS sums the same squares in the same order (exact);
  // settling is the step after the last one outside the band.
  const vservo::Model m = model_of(
      "traj1.yaml", {"limits.torque.enabled=true", "limits.torque.max=[40, 30, 60]",
                     "simulation.duration=1.5", "metrics.transient=0.05",
                     "metrics.settling_band=[0.002, 0.004, 0.0003]"});
  vservo::test::OwnMetrics c;
  const vservo::RunResult r = vservo::run(m, 1, [&](const vservo::State& s) { c.add(m, s); });
  const vservo::Metrics& got = r.metrics;
  REQUIRE(got.samples == c.n);
  REQUIRE(c.n == 15000);
  for (int i = 0; i < 3; ++i) {
    INFO("joint " << i + 1);
    CHECK(got.max_abs_e[i] == c.max_e[i]);
    CHECK(got.rms_e()[i] == std::sqrt(c.sum_sq[i] / static_cast<double>(c.n)));
    CHECK(got.max_abs_e_true[i] == c.max_true[i]);
    CHECK(got.max_abs_e_true_after[i] == c.max_true_after[i]);
    CHECK(got.max_abs_tau[i] == c.max_tau[i]);
    CHECK(got.max_abs_tau_after[i] == c.max_tau_after[i]);
    CHECK(got.saturated_time()[i] == c.sat_steps[i] * m.sim.dt);
    const double settled = got.settling_time()[i];
    if (c.last_out[i] < 0) CHECK(settled == 0.0);
    else if (c.last_out[i] >= c.t_last) CHECK(std::isnan(settled));
    else CHECK(settled == c.last_out[i] + m.sim.dt);
  }
  // The run is what the metrics are meant to tell apart: joints 1 and 2 saturate at the start,
  // joint 1 still past the transient (until about 0.1 s), joint 1 settles.
  CHECK(c.sat_steps[0] > 0);
  CHECK(c.sat_steps[1] > 0);
  CHECK(c.max_tau_after[0] == m.limits.torque[0]);
  CHECK(got.settling_time()[0] > 0.0);
  CHECK(got.settling_time()[0] < 1.5);
}

TEST_CASE("a run takes duration / step steps, rounded to the nearest", "[metrics]") {
  // 0.3 / 1e-4 is 2999.9999999999995 in doubles: truncation would lose the last step.
  for (const char* d : {"0.3", "0.7", "1.1", "0.0003"}) {
    INFO("duration " << d);
    const vservo::Model m = model_of("traj1.yaml", {std::string("simulation.duration=") + d});
    const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
    CHECK(r.steps == std::lround(std::stod(d) * 1e4));
    CHECK(r.metrics.samples == r.steps);
  }
}
