// Joint sensors, sensor faults, recovery policies and fault detection (thesis Chapter 6).

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "io/scenario.hpp"
#include "sim/fault_tolerance.hpp"
#include "sim/simulation.hpp"

#include "support.hpp"

namespace {

using vservo::test::error_of;
using vservo::test::model_of;
using vservo::test::shipped;

using vservo::Vec3;

// What the tests look at in each row.
struct Row {
  double t;
  Vec3 q, qd, q_des, qd_des, q_sens, tau, e;
  bool valid2, faulty2;
  vservo::Source src2;
};


std::vector<Row> trace(const vservo::Model& m, vservo::RunResult* result = nullptr) {
  std::vector<Row> rows;
  const auto r = vservo::run(m, 1, [&](const vservo::State& s) {
    rows.push_back({s.t, s.q, s.qd, s.ref.q, s.ref.qd, s.q_sens, s.tau, s.e, s.sens_valid[1],
                    s.faulty[1], s.source[1]});
  });
  if (result) *result = r;
  return rows;
}


// A short TRAJ3 on joint sensors with a joint-2 fault at 0.2 s.
vservo::Model faulty(const std::string& mode, std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"simulation.duration=0.4", "faults.0.mode=" + mode,
                                   "faults.0.time=0.2"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return model_of("fig6_3_1.yaml", sets);
}

}  // namespace

TEST_CASE("healthy ideal sensors read the joints and the error is in joint space",
          "[faults]") {
  const vservo::Model m = model_of("fig6_3_1.yaml", {"faults=[]", "simulation.duration=0.3"});
  for (const Row& r : trace(m)) {
    REQUIRE(r.q_sens == r.q);
    REQUIRE(r.e == r.q_des - r.q);  // no digitisation in the controller's error
  }
}

TEST_CASE("an encoder reads within half a count of the joint", "[faults]") {
  const vservo::Model m = model_of(
      "fig6_3_1.yaml",
      {"faults=[]", "simulation.duration=0.3", "sensors.resolution=[1000, 2000, 40000]"});
  for (const Row& r : trace(m))
    for (int i = 0; i < 3; ++i) {
      const double counts = m.sensors.resolution[i];
      REQUIRE(std::abs(r.q_sens[i] - r.q[i]) <= 0.5 / counts + 1e-15);
      REQUIRE(std::abs(r.q_sens[i] * counts - std::round(r.q_sens[i] * counts)) < 1e-6);
    }
}

TEST_CASE("each fault mode corrupts the joint-2 reading as documented", "[faults]") {
  SECTION("freeze keeps the last healthy reading") {
    const auto rows = trace(faulty("freeze"));
    double frozen = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      if (rows[k].t < 0.2) continue;
      if (rows[k - 1].t < 0.2) frozen = rows[k - 1].q_sens[1];
      REQUIRE(rows[k].q_sens[1] == frozen);
      REQUIRE(rows[k].faulty2);
      REQUIRE(rows[k].valid2);  // a frozen sensor still answers
    }
  }
  SECTION("zero reads zero") {
    for (const Row& r : trace(faulty("zero")))
      if (r.t >= 0.2) REQUIRE(r.q_sens[1] == 0.0);
  }
  SECTION("silent stops answering") {
    for (const Row& r : trace(faulty("silent"))) REQUIRE(r.valid2 == (r.t < 0.2));
  }
  SECTION("bias adds a constant") {
    for (const Row& r : trace(faulty("bias", {"faults.0.value=0.01"})))
      REQUIRE(r.q_sens[1] - r.q[1] == Approx(r.t >= 0.2 ? 0.01 : 0.0).margin(1e-15));
  }
  SECTION("drift grows at its rate") {
    for (const Row& r : trace(faulty("drift", {"faults.0.value=0.5"})))
      REQUIRE(r.q_sens[1] - r.q[1] ==
              Approx(r.t >= 0.2 ? 0.5 * (r.t - 0.2) : 0.0).margin(1e-12));
  }
  SECTION("dropout loses about the configured share of samples") {
    long after = 0, lost = 0;
    for (const Row& r : trace(faulty("dropout", {"faults.0.probability=0.3"}))) {
      if (r.t < 0.2) continue;
      ++after;
      lost += !r.valid2;
    }
    const double share = static_cast<double>(lost) / static_cast<double>(after);
    // 2000 samples: the binomial standard deviation of the share is 0.01.
    CHECK(share == Approx(0.3).margin(0.04));
  }
}

TEST_CASE("without recovery a dead joint-2 sensor loses the robot (Fig 6.3-1)", "[faults]") {
  vservo::RunResult r;
  const auto rows = trace(model_of("fig6_3_1.yaml"), &r);
  // Before the failure it tracks; after it, joint 2's true error grows without bound.
  double before = 0, at_3 = 0, at_end = 0;
  for (const Row& row : rows) {
    const double e2 = std::abs(row.q_des[1] - row.q[1]);
    if (row.t > 0.5 && row.t < 1.5) before = std::max(before, e2);
    if (std::abs(row.t - 3.0) < 1e-9) at_3 = e2;
    at_end = e2;
  }
  CHECK(before < 0.01);
  CHECK(at_3 > 1.0);
  CHECK(at_end > 10 * at_3);
}

TEST_CASE("full recovery by vision completes the task (Fig 6.3-2)", "[faults]") {
  const vservo::Model m = model_of("fig6_3_2.yaml");
  double worst_after = 0;
  for (const Row& row : trace(m)) {
    REQUIRE((row.src2 == vservo::Source::camera) == (row.t >= 1.5));
    if (row.t >= 1.6) worst_after = std::max(worst_after, std::abs(row.q_des[1] - row.q[1]));
  }
  CHECK(worst_after < 0.01);  // rad, after the switch transient
}

TEST_CASE("partial recovery stops every joint smoothly and holds it (Fig 6.4-2)", "[faults]") {
  const vservo::Model m = model_of("fig6_4_2.yaml");
  const auto rows = trace(m);
  const double ts = m.faults.recovery.time, T = m.faults.recovery.decel_time;
  Vec3 v0 = Vec3::Zero();
  for (const Row& row : rows) {
    if (row.t < ts) continue;
    if (v0.isZero()) v0 = row.qd_des;
    // The desired velocity decays as v0 cos(pi/2 (t - ts) / T), then is held at zero.
    for (int i = 0; i < 3; ++i) {
      const double want = row.t - ts < T ? v0[i] * std::cos(M_PI / 2 * (row.t - ts) / T) : 0.0;
      if (std::abs(want) >= m.faults.recovery.stop_speed[i]) REQUIRE(row.qd_des[i] == Approx(want));
      else REQUIRE(std::abs(row.qd_des[i]) < m.faults.recovery.stop_speed[i]);
    }
    // Every joint is at rest, and stays so, once the stop is over plus a settling time.
    if (row.t >= ts + T + 0.5)
      for (int i = 0; i < 3; ++i) REQUIRE(std::abs(row.qd[i]) < 0.001);
  }
  CHECK(v0[0] == Approx(4.0));  // the velocity at the switch
}

TEST_CASE("an immediate stop on the dead sensor is harsh (Fig 6.4-1)", "[faults]") {
  const vservo::Model stop = model_of("fig6_4_1.yaml");
  const vservo::Model partial = model_of("fig6_4_2.yaml");
  auto worst_after = [](const vservo::Model& m) {
    double w = 0;
    for (const Row& r : trace(m))
      if (r.t >= m.faults.recovery.time) w = std::max(w, std::abs(r.qd[1]));
    return w;
  };
  // With the harmonic stop joint 2 never moves faster than at the switch (4 rad/s); the
  // immediate stop without a working sensor does.
  CHECK(worst_after(partial) <= 4.0 * 1.05);
  CHECK(worst_after(stop) > 4.0 * 1.5);
}

TEST_CASE("a frozen sensor is detected within 50 ms, and recovery starts then", "[faults]") {
  for (bool noisy : {false, true}) {
    INFO("image noise " << noisy);
    const vservo::Model m = model_of(
        "fig6_3_2_detected.yaml",
        {std::string("errors.image_noise.enabled=") + (noisy ? "true" : "false")});
    vservo::RunResult r;
    const auto rows = trace(m, &r);
    const double latency = r.metrics.detected[1] - 1.5;
    CHECK(latency > 0.0);
    CHECK(latency < 0.05);
    CHECK(r.metrics.false_alarms == 0);
    CHECK(r.metrics.t_switch == r.metrics.detected[1]);
    double worst_after = 0;
    for (const Row& row : rows)
      if (row.t >= 1.6) worst_after = std::max(worst_after, std::abs(row.q_des[1] - row.q[1]));
    CHECK(worst_after < 0.01);
  }
}

TEST_CASE("no false alarm over 50 noisy 8 s runs without a fault", "[faults]") {
  for (int seed = 1; seed <= 50; ++seed) {
    const vservo::Model m = model_of(
        "fig6_3_2_detected.yaml",
        {"faults=[]", "errors.image_noise.enabled=true", "seed=" + std::to_string(seed)});
    const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
    REQUIRE(r.metrics.false_alarms == 0);
    REQUIRE(r.metrics.detected[1] < 0.0);
  }
}

TEST_CASE("the detection threshold bounds a healthy sensor's disagreement with the camera",
          "[faults]") {
  // Ideal sensor, no fault: the residual is the camera's digitisation error alone.
  const vservo::Model m = model_of("fig6_3_2_detected.yaml", {"faults=[]", "simulation.duration=2"});
  const Vec3 thr = vservo::detection_threshold(m);
  double worst = 0;
  vservo::run(m, 1, [&](const vservo::State& s) {
    for (int i = 0; i < 3; ++i) REQUIRE(s.residual[i] <= thr[i] / 1.25);
    worst = std::max(worst, s.residual[1]);
  });
  CHECK(worst > 0.3 * thr[1] / 1.25);  // the bound is not loose by an order of magnitude
}

TEST_CASE("bad fault specs are one-line errors naming key and line", "[faults]") {
  CHECK(error_of("faults:\n  - joint: 4\n    time: 1\n") ==
        "fixture.yaml:2: faults[0].joint: expected a whole number in [1, 3], got 4");
  CHECK(error_of("faults:\n  - joint: 2\n    time: -1\n") ==
        "fixture.yaml:3: faults[0].time: expected a number >= 0, got -1");
  CHECK(error_of("faults:\n  - joint: 2\n    mode: melt\n") ==
        "fixture.yaml:3: faults[0].mode: expected one of freeze, zero, silent, bias, drift, "
        "dropout, got 'melt'");
  CHECK(error_of("recovery:\n  policy: pray\n") ==
        "fixture.yaml:2: recovery.policy: expected one of none, stop, full, partial, got 'pray'");
  CHECK(error_of("recovery:\n  trigger: detection\n") ==
        "fixture.yaml:1: recovery.trigger: 'detection' needs detection.enabled: true");
  CHECK(error_of("sensors:\n  source: [sensor, camera, eye]\n") ==
        "fixture.yaml:2: sensors.source[2]: expected one of camera, sensor, got 'eye'");
  CHECK(error_of("faults:\n  - {joint: 2, probability: 1.5}\n") ==
        "fixture.yaml:2: faults[0].probability: expected a number in (0, 1], got 1.5");
  CHECK(error_of("faults:\n  - {joint: 2, when: 1}\n") ==
        "fixture.yaml:2: faults[0].when: unknown key (valid here: joint, mode, probability, "
        "time, value)");
}

TEST_CASE("switching a joint's source does not kick the differenced error rate", "[faults]") {
  // The joint-space error before the switch and the image-space error after it differ by the
  // digitisation; a difference across them would be a (jump / dt) kick.
  const vservo::Model m = model_of("fig6_3_2.yaml", {"controller.edot=difference",
                                                     "simulation.duration=1.6"});
  bool seen_switch = false;
  vservo::Source before = vservo::Source::sensor;
  vservo::run(m, 1, [&](const vservo::State& s) {
    if (s.source[1] != before) {
      seen_switch = true;
      CHECK(s.edot[1] == 0.0);
      before = s.source[1];
    }
  });
  CHECK(seen_switch);
}

TEST_CASE("an immediate stop takes effect in the step of the switch", "[faults]") {
  const vservo::Model m = model_of("fig6_4_1.yaml", {"simulation.duration=2.6"});
  for (const Row& r : trace(m))
    if (r.t >= m.faults.recovery.time) REQUIRE(r.qd_des == Vec3::Zero());
}
