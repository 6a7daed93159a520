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
  // Measured: 0.27 mrad before; 34 rad at 3 s and 3000 rad at 8 s, the arm spinning away.
  CHECK(before < 0.001);
  CHECK(at_3 > 10.0);
  CHECK(at_end > 50 * at_3);
}

TEST_CASE("full recovery by vision completes the task (Fig 6.3-2)", "[faults]") {
  const vservo::Model m = model_of("fig6_3_2.yaml");
  double worst_after = 0;
  for (const Row& row : trace(m)) {
    REQUIRE((row.src2 == vservo::Source::camera) == (row.t >= 1.5));
    if (row.t >= 1.6) worst_after = std::max(worst_after, std::abs(row.q_des[1] - row.q[1]));
  }
  CHECK(worst_after < 0.01);  // rad, after the switch transient (measured 2.6 mrad)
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
    if (row.t >= ts + T + 0.5)  // measured 1.2e-4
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

TEST_CASE("a frozen sensor is detected within 20 ms, and recovery starts then", "[faults]") {
  for (bool noisy : {false, true}) {
    INFO("image noise " << noisy);
    const vservo::Model m = model_of(
        "fig6_3_2_detected.yaml",
        {std::string("errors.image_noise.enabled=") + (noisy ? "true" : "false")});
    vservo::RunResult r;
    const auto rows = trace(m, &r);
    // Joint 2 turns at 0.82 rad/s at the freeze: the residual passes the 6.8 mrad threshold
    // after about 8 ms (measured 6.1 ms, 7.8 ms with noise); the exact instant is checked by
    // the replay of the detector's rule below.
    const double latency = r.metrics.detected[1] - 1.5;
    CHECK(latency > 0.0);
    CHECK(latency < 0.02);
    CHECK(r.metrics.false_alarms == 0);
    CHECK(r.metrics.t_switch == r.metrics.detected[1]);
    double worst_after = 0;
    for (const Row& row : rows)
      if (row.t >= 1.6) worst_after = std::max(worst_after, std::abs(row.q_des[1] - row.q[1]));
    CHECK(worst_after < 0.01);  // measured 2.6 mrad, with noise 2.5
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
  CHECK(error_of("detection:\n  samples: 0\n") ==
        "fixture.yaml:2: detection.samples: expected a whole number in [1, 1000000], got 0");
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

namespace {

// The detector's threshold from the geometry of docs/model.md section 9.3, written out here:
// one overhead coordinate is off by at most d px (0.5 nearest, 1 floor, plus the noise clip),
// a point by e = sqrt(2) d p1 m; joint 1 turns by asin(e / a1), joint 2 by that plus
// asin(2 e / a2) (two points on link 2), joint 3 by d2 p2; plus half an encoder count and four
// sensor sigmas; times the margin 1.25.
Vec3 expected_threshold(const vservo::Model& m) {
  const auto& c1 = m.cameras.overhead;
  const auto& c2 = m.cameras.side;
  const auto& n = m.errors.image_noise;
  const double noise1 = n.enabled ? (n.in_pixels ? n.max : n.max / c1.pixel_size) : 0.0;
  const double noise2 = n.enabled ? (n.in_pixels ? n.max : n.max / c2.pixel_size) : 0.0;
  const double d1 = (c1.rounding == vservo::Rounding::floor ? 1.0 : 0.5) + noise1;
  const double d2 = (c2.rounding == vservo::Rounding::floor ? 1.0 : 0.5) + noise2;
  const double e = std::sqrt(2.0) * d1 * c1.pixel_size;
  Vec3 b(std::asin(e / m.robot.a1), std::asin(e / m.robot.a1) + std::asin(2 * e / m.robot.a2),
         d2 * c2.pixel_size);
  for (int i = 0; i < 3; ++i) {
    if (m.sensors.resolution[i] > 0) b[i] += 0.5 / m.sensors.resolution[i];
    b[i] += 4 * m.sensors.noise[i];
  }
  return 1.25 * b;
}

}  // namespace

TEST_CASE("the default detection threshold is 1.25 times the digitisation bound", "[faults]") {
  // Relative 1e-12: the same few operations in another order, rounding only.
  constexpr double kRel = 1e-12;
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"cameras.overhead.rounding=floor", "cameras.side.rounding=floor"},
      {"errors.image_noise.enabled=true", "errors.image_noise.max=0.4"},
      {"errors.image_noise.enabled=true", "errors.image_noise.unit=m",
       "errors.image_noise.max=0.0003"},
      {"cameras.overhead.pixel_size=0.002", "cameras.side.pixel_size=0.0001",
       "robot.link_lengths=[0.5, 0.3]"},
      {"sensors.resolution=[1000, 2000, 50000]", "sensors.noise=[1e-4, 2e-4, 1e-5]"},
  };
  for (const auto& sets : cases) {
    const vservo::Model m = model_of("fig6_3_2_detected.yaml", sets);
    const Vec3 got = vservo::detection_threshold(m), want = expected_threshold(m);
    INFO("case " << (sets.empty() ? "defaults" : sets.front()) << ": " << got.transpose()
                 << " vs " << want.transpose());
    for (int i = 0; i < 3; ++i) CHECK(got[i] == Approx(want[i]).epsilon(kRel));
  }
  // The docs' rounded figures for the thesis' cameras: 0.00208 rad, 0.00679 rad, 0.31 mm.
  const Vec3 t = vservo::detection_threshold(model_of("fig6_3_2_detected.yaml"));
  CHECK(t[0] == Approx(0.00208).margin(5e-6));
  CHECK(t[1] == Approx(0.00679).margin(5e-6));
  CHECK(t[2] == Approx(0.00031).margin(5e-6));
}

TEST_CASE("a configured threshold replaces the derived one on its own joint only", "[faults]") {
  const vservo::Model m =
      model_of("fig6_3_2_detected.yaml", {"detection.threshold=[0.5, 0, 0.002]"});
  const Vec3 t = vservo::detection_threshold(m), derived = expected_threshold(m);
  CHECK(t[0] == 0.5);
  CHECK(t[1] == Approx(derived[1]).epsilon(1e-12));
  CHECK(t[2] == 0.002);
}

TEST_CASE("a frozen sensor is declared at the samples-th step above the derived threshold",
          "[faults]") {
  // The detector's rule replayed on the trace with the threshold derived above: the first
  // run of `samples` consecutive steps with |q_sens - q_img| above it ends at the detection.
  for (int samples : {1, 3, 20}) {
    const vservo::Model m = model_of("fig6_3_2_detected.yaml",
                                     {"simulation.duration=1.7", "recovery.policy=none",
                                      "detection.samples=" + std::to_string(samples)});
    const double thr = expected_threshold(m)[1];
    double predicted = -1;
    int run = 0;
    const auto r = vservo::run(m, 1, [&](const vservo::State& s) {
      if (predicted >= 0) return;
      run = std::abs(s.q_sens[1] - s.q_img[1]) > thr ? run + 1 : 0;
      if (run == samples) predicted = s.t;
    });
    INFO("samples " << samples << ": predicted " << predicted << " s, detected "
                    << r.metrics.detected[1] << " s");
    REQUIRE(predicted > 1.5);
    CHECK(r.metrics.detected[1] == predicted);
    CHECK(r.metrics.detected[0] < 0);
    CHECK(r.metrics.detected[2] < 0);
  }
}

TEST_CASE("a silent sensor is declared failed after exactly `samples` missing readings",
          "[faults]") {
  // A missing reading counts as above the threshold whatever the residual: the k-th step of
  // silence, k = samples, is the declaration, samples - 1 steps after the fault.
  for (int samples : {1, 5, 40}) {
    const vservo::Model m = model_of("fig6_3_1.yaml",
                                     {"simulation.duration=1.6", "detection.enabled=true",
                                      "detection.samples=" + std::to_string(samples)});
    const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
    const long fault_step = std::lround(1.5 / m.sim.dt);
    INFO("samples " << samples << ": detected " << r.metrics.detected[1]);
    CHECK(r.metrics.detected[1] ==
          static_cast<double>(fault_step + samples - 1) * m.sim.dt);
    CHECK(r.metrics.false_alarms == 0);
  }
}

TEST_CASE("only consecutive samples above the threshold declare a fault", "[faults]") {
  vservo::Model m = model_of("fig6_3_1.yaml", {"faults=[]", "detection.enabled=true",
                                               "detection.samples=3"});
  vservo::State s = vservo::initial_state(m);
  // Readings equal to the camera's except where missing: missing, missing, present, then
  // missing three times. Only the third of the last run declares.
  const bool valid[] = {false, false, true, false, false, false};
  for (int k = 0; k < 6; ++k) {
    s.step = k;
    s.t = k * m.sim.dt;
    s.q_sens = s.q_img = Vec3(0.1, 0.2, 0.05);
    for (int i = 0; i < 3; ++i) s.sens_valid[i] = i != 1 || valid[k];
    vservo::detect_and_switch(m, s);
    INFO("sample " << k);
    CHECK(s.over[1] == (k < 2 ? k + 1 : k - 2));
    CHECK((s.detected[1] >= 0) == (k == 5));
  }
  CHECK(s.detected[1] == 5 * m.sim.dt);
  CHECK(s.false_alarms == 1);  // no fault is configured: the declaration is a false alarm
  CHECK(s.detected[0] < 0);
}

TEST_CASE("a threshold below the digitisation error raises one false alarm per joint",
          "[faults]") {
  // A healthy run with joint 2's threshold far below its camera error (1e-9 rad vs ~1e-3):
  // joint 2 alone is declared, within its first samples, and counted as a false alarm.
  const vservo::Model m =
      model_of("fig6_3_2_detected.yaml",
               {"faults=[]", "recovery.policy=none", "simulation.duration=0.5",
                "detection.threshold=[1, 1e-9, 1]"});
  const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
  CHECK(r.metrics.false_alarms == 1);
  CHECK(r.metrics.detected[0] < 0);
  CHECK(r.metrics.detected[1] >= 0);
  CHECK(r.metrics.detected[1] < 0.5);
  CHECK(r.metrics.detected[2] < 0);
}

TEST_CASE("recovery moves only the failed joint to the camera", "[faults]") {
  for (const char* name : {"fig6_3_2.yaml", "fig6_3_2_detected.yaml"}) {
    INFO(name);
    const vservo::Model m = model_of(name, {"simulation.duration=1.7"});
    bool switched = false;
    vservo::run(m, 1, [&](const vservo::State& s) {
      REQUIRE(s.source[0] == vservo::Source::sensor);
      REQUIRE(s.source[2] == vservo::Source::sensor);
      switched = switched || s.source[1] == vservo::Source::camera;
    });
    CHECK(switched);
  }
}
