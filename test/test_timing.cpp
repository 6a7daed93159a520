// Camera timing: frames at their own rate, held between frames, delivered with latency.

#include <catch2/catch.hpp>

#include <map>
#include <vector>

#include "io/scenario.hpp"
#include "sim/simulation.hpp"

namespace {

struct Row {
  long step;
  double t;
  long frame;
  vservo::ImagePoints img, shot;  // delivered image, and what the camera would see now
};

std::vector<Row> trace(const std::vector<std::string>& sets) {
  const vservo::Model m =
      vservo::load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/traj3.yaml", sets).model;
  std::vector<Row> rows;
  vservo::run(m, 1, [&](const vservo::State& s) {
    rows.push_back({s.step, s.t, s.frame_overhead, s.img, vservo::project(m.cameras, s.origins)});
  });
  return rows;
}

}  // namespace

TEST_CASE("a camera frame is taken at its rate and held until the next", "[timing]") {
  // 1 kHz camera, 0.1 ms control: a new frame every 10 steps.
  const auto rows = trace({"cameras.overhead.frame_rate=1000", "simulation.duration=0.1"});
  for (const Row& r : rows) {
    REQUIRE(r.frame == r.step / 10);
    if (r.step % 10 == 0) REQUIRE(r.img == r.shot);  // taken now
    else REQUIRE((r.img.I1 == rows[static_cast<std::size_t>(r.step - r.step % 10)].img.I1 &&
                  r.img.J2 == rows[static_cast<std::size_t>(r.step - r.step % 10)].img.J2));
  }
}

TEST_CASE("latency delivers the frame taken N frames before the newest", "[timing]") {
  constexpr int kLatency = 3;
  const auto rows = trace({"cameras.overhead.frame_rate=1000",
                           "cameras.overhead.latency=" + std::to_string(kLatency),
                           "simulation.duration=0.2"});
  std::map<long, vservo::ImagePoints> taken;  // frame index -> what the camera saw then
  for (const Row& r : rows)
    if (r.step % 10 == 0) taken[r.step / 10] = r.shot;
  for (const Row& r : rows) {
    const long newest = r.step / 10;
    const long want = std::max(0L, newest - kLatency);
    REQUIRE(r.frame == want);
    const vservo::ImagePoints& f = taken.at(want);
    REQUIRE((r.img.I1 == f.I1 && r.img.J1 == f.J1 && r.img.I2 == f.I2 && r.img.J2 == f.J2));
  }
}

TEST_CASE("a latency beyond the frame ring is a one-line error", "[timing]") {
  CHECK_THROWS_WITH(vservo::scenario_from_text("cameras:\n  side:\n    latency: 9\n", "f.yaml"),
                    "f.yaml:3: cameras.side.latency: expected a whole number in [0, 8], got 9");
  CHECK_THROWS_WITH(vservo::scenario_from_text("cameras:\n  side:\n    frame_rate: -30\n", "f.yaml"),
                    "f.yaml:3: cameras.side.frame_rate: expected a number in (0, 1e+09], got -30");
  CHECK_THROWS_WITH(vservo::scenario_from_text("cameras:\n  overhead:\n    frame_rate: 0\n", "f.yaml"),
                    "f.yaml:3: cameras.overhead.frame_rate: expected a number in (0, 1e+09], got 0");
  CHECK_THROWS_WITH(vservo::scenario_from_text("cameras:\n  side:\n    latency: -1\n", "f.yaml"),
                    "f.yaml:3: cameras.side.latency: expected a whole number in [0, 8], got -1");
  CHECK_THROWS_WITH(
      vservo::scenario_from_text("cameras:\n  measurement: rendered\n  render:\n    overhead_size: [0, 2048]\n", "f.yaml"),
      "f.yaml:4: cameras.render.overhead_size[0]: expected a whole number in [1, 16384], got 0");
  CHECK_THROWS_WITH(
      vservo::scenario_from_text("cameras:\n  render:\n    distortion: [1.5, 0]\n", "f.yaml"),
      "f.yaml:3: cameras.render.distortion[0]: expected a number in [-1, 1], got 1.5");
  CHECK_THROWS_WITH(
      vservo::scenario_from_text("cameras:\n  measurement: rendered\n  overhead:\n    center: [512, 512]\n", "f.yaml"),
      Catch::StartsWith("f.yaml:2: cameras.render: ") && Catch::Contains("reach"));
}

TEST_CASE("the side camera keeps its own rate and latency", "[timing]") {
  // Side camera at 500 Hz with 2 frames in flight, the overhead one at 1 kHz without latency:
  // at 0.1 ms steps a side frame every 20 steps, delivered 2 frames (40 steps) late, while the
  // overhead coordinates are each 10-step frame's own.
  const vservo::Model m = vservo::load_scenario(
      std::string(VSERVO_SOURCE_DIR) + "/scenarios/traj3.yaml",
      {"cameras.overhead.frame_rate=1000", "cameras.side.frame_rate=500",
       "cameras.side.latency=2", "simulation.duration=0.2"}).model;
  std::map<long, double> side_taken;  // side frame index -> K the camera saw
  std::map<long, vservo::ImagePoints> overhead_taken;
  struct Seen { long step, frame_o, frame_s; vservo::ImagePoints img; };
  std::vector<Seen> seen;
  vservo::run(m, 1, [&](const vservo::State& s) {
    const vservo::ImagePoints shot = vservo::project(m.cameras, s.origins);
    if (s.step % 20 == 0) side_taken[s.step / 20] = shot.K;
    if (s.step % 10 == 0) overhead_taken[s.step / 10] = shot;
    seen.push_back({s.step, s.frame_overhead, s.frame_side, s.img});
  });
  REQUIRE(seen.size() == 2000);
  long k_changes = 0;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const Seen& r = seen[k];
    const long side_want = std::max(0L, r.step / 20 - 2);
    REQUIRE(r.frame_s == side_want);
    REQUIRE(r.img.K == side_taken.at(side_want));
    REQUIRE(r.frame_o == r.step / 10);
    REQUIRE(r.img.I2 == overhead_taken.at(r.step / 10).I2);
    if (k > 0) k_changes += r.img.K != seen[k - 1].img.K;
  }
  // TRAJ3's q3 moves 0.1 m/s = 0.2 px per side frame at 0.5 mm/px: K does change.
  CHECK(k_changes > 0);
}
