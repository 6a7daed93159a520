// The thesis figures' scenarios against the numbers the thesis reports (docs/model.md, section 11).

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <vector>

#include "io/scenario.hpp"
#include "sim/simulation.hpp"

namespace {

struct Run {
  vservo::Model model;
  vservo::RunResult result;
  std::vector<vservo::State> rows;
};

Run run_figure(const std::string& name) {
  Run r;
  r.model = vservo::load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/" + name).model;
  r.result = vservo::run(r.model, 1, [&](const vservo::State& s) { r.rows.push_back(s); });
  return r;
}

}  // namespace

TEST_CASE("Fig 5.11-1: a torque-limited TRAJ1 peaks at 0.01-0.03 rad and settles within 3 s",
          "[figures]") {
  const Run r = run_figure("fig5_11_1.yaml");
  REQUIRE_FALSE(r.result.diverged);
  for (const auto& s : r.rows)
    for (int i = 0; i < 3; ++i) REQUIRE(std::abs(s.tau[i]) <= r.model.limits.torque[i]);
  const double peak1 = r.result.metrics.max_abs_e_true[0];
  CHECK(peak1 >= 0.01);
  CHECK(peak1 <= 0.03);
  constexpr double kBand = 0.003;  // rad, the thesis' tracking bound
  REQUIRE(r.model.metrics.settling_band[0] == kBand);
  const double settle1 = r.result.metrics.settling_time()[0];
  CHECK(settle1 < 3.0);
  for (const auto& s : r.rows)
    if (s.t >= settle1) REQUIRE(std::abs(s.ref.q[0] - s.q[0]) <= kBand);

  SECTION("Fig 5.11-2's gains settle joint 1 faster") {
    const Run r2 = run_figure("fig5_11_2.yaml");
    CHECK(r2.result.metrics.settling_time()[0] < settle1);
  }
}

TEST_CASE("Fig 5.2-6: without friction the joint 3 error averages the gravity sag",
          "[figures]") {
  const Run r = run_figure("fig5_2_6.yaml");
  REQUIRE_FALSE(r.model.robot.friction_enabled);
  std::vector<double> e3;
  for (const auto& s : r.rows)
    if (s.t >= r.model.metrics.transient) e3.push_back(s.e[2]);
  const double mean = std::accumulate(e3.begin(), e3.end(), 0.0) / static_cast<double>(e3.size());
  // Statics without friction: Kp3 e3 = -g m3 (-1.23 mm for the heavy set); the digitised
  // measurement averages it to within half a pixel. The thesis: "close to -1 mm".
  const double sag = -r.model.robot.gravity * r.model.robot.mass[2] / r.model.controller.kp[2];
  CHECK(std::abs(mean - sag) <= 0.5 * r.model.cameras.side.pixel_size);
  CHECK(mean <= -0.75e-3);
  CHECK(mean >= -1.5e-3);
}

TEST_CASE("every figure scenario loads and runs to its end", "[figures]") {
  for (const char* f : {"fig5_2_1.yaml", "fig5_2_3.yaml", "fig5_2_5.yaml", "fig5_3.yaml",
                        "fig5_4_1.yaml", "fig5_4_2.yaml", "fig5_5.yaml", "fig5_6_1.yaml",
                        "fig5_6_2.yaml", "fig5_7_1.yaml", "fig5_7_2.yaml", "fig5_8.yaml",
                        "fig5_9.yaml", "fig5_10.yaml"}) {
    INFO(f);
    const vservo::Model m =
        vservo::load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/" + f).model;
    const vservo::RunResult res = vservo::run(m, 1, nullptr);
    CHECK_FALSE(res.diverged);
    CHECK(res.steps == vservo::step_count(m));
  }
}
