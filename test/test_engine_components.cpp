// The engine's components wired together: a control law and the inner loop in the control
// stage, a kinematic robot in the integrate stage, listed cameras in the measure stage with
// their timing, each checked against an independent computation.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/trace_writer.hpp"
#include "io/scenario.hpp"
#include "sim/control/inner_loop.hpp"
#include "sim/simulation.hpp"
#include "sim/vision/feature_vision.hpp"
#include "support.hpp"

namespace {

using vservo::JointVec;
using vservo::State;
using vservo::test::error_of;

const std::string kConfigs = std::string(VSERVO_SOURCE_DIR) + "/configs/";

// A free body regulated by the Cartesian law to the pose `goal` (default the origin), from `q0`.
vservo::Model free_body(const std::string& q0, const std::string& extra = "",
                        const std::string& goal = "[0, 0, 0, 0, 0, 0]") {
  return vservo::scenario_from_text(
             "robot: {type: free_body}\n"
             "controller: {type: cartesian_velocity, frame: body, task: pose, gain: 2.0}\n"
             "trajectory: {type: joints, start: " + goal + "}\n"
             "initial: {q: " + q0 + "}\n"
             "simulation: {step: 0.001, duration: 1.0}\n" + extra,
             "probe.yaml")
      .model;
}

// Every evaluated state of a run (log_every 1).
std::vector<State> states(const vservo::Model& m) {
  std::vector<State> out;
  vservo::run(m, 1, [&](const State& s) { out.push_back(s); });
  return out;
}

double norm(const JointVec& v) { return v.norm(); }

}  // namespace

TEST_CASE("a free body under the Cartesian law closes its error by 1 - lambda dt per step",
          "[engine][free-body][laws]") {
  // Pure translation: the held body twist moves the origin on a straight line, so
  // e_(k+1) = (1 - lambda dt) e_k exactly; pure rotation: the angular velocity turns the body
  // about the error's own axis, the same. Rounding: one per step at most, 1000 x 2^-53 =
  // 1.1e-13 relative (measured 2.3e-15).
  const double lambda = 2.0, dt = 0.001;
  for (const char* q0 : {"[0.1, -0.2, 0.3, 0, 0, 0]", "[0, 0, 0, 0.1, -0.2, 0.3]"}) {
    const std::vector<State> rows = states(free_body(q0));
    REQUIRE(rows.size() == 1000);
    const double e0 = norm(rows[0].q);
    for (std::size_t k = 0; k < rows.size(); k += 100) {
      INFO(q0 << " step " << k);
      const double expect = std::pow(1.0 - lambda * dt, static_cast<double>(k));
      CHECK(std::abs(norm(rows[k].q) / e0 - expect) < 1.2e-13);
      CHECK(rows[k].tau.isZero(0.0));  // velocity-controlled: no torque
    }
  }
}

TEST_CASE("a free body's velocity limit clamps the commanded velocity", "[engine][free-body]") {
  // One axis, lambda e0 = 2 m/s against a bound of 0.1 m/s: the error falls linearly at the
  // bound, e_k = 1 - 0.1 k dt, until lambda e < 0.1 (e < 0.05, after 9500 steps). Rounding:
  // one ulp of 1 per step, 1000 x 2.2e-16 = 2.2e-13 (measured 1.1e-14).
  const vservo::Model m = free_body(
      "[1, 0, 0, 0, 0, 0]",
      "limits: {velocity: {enabled: true, max: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}}\n");
  const std::vector<State> rows = states(m);
  for (std::size_t k = 1; k < rows.size(); k += 97) {
    INFO("step " << k);
    CHECK(rows[k].qd[0] == -0.1);
    CHECK(std::abs(rows[k].q[0] - (1.0 - 0.1 * 0.001 * static_cast<double>(k))) < 2.3e-13);
  }
}

TEST_CASE("a listed camera delivers, at its rate, the frame taken latency frames before",
          "[engine][feature-vision]") {
  // The camera at 30 Hz with a latency of 2 frames on a free body moving under the law:
  // frame n is taken at the first step with t >= n / 30; at each step the delivered image is
  // the one the camera takes of the body's pose at the step frame (captured - 1 - 2) was
  // taken (an independent call of capture at that logged pose), the desired image that of
  // the reference now.
  const vservo::Model m = free_body(
      "[0.05, -0.04, -0.9, 0.05, -0.05, 0.3]",
      "cameras: [{name: cam, mount: {frame: body}, frame_rate: 30, latency: 2, digitise: true}]\n"
      "scene: [{name: p, point: [0.05, 0.02, 0]}, {name: s, type: segment, a: [-0.1, 0, 0], b: [0.1, 0.05, 0]}]\n",
      "[0, 0, -0.75, 0, 0, 0]");
  const std::vector<State> rows = states(m);
  const vservo::FeatureVision& v = *m.vision;
  const auto data = m.arm->make_data();
  std::vector<std::size_t> taken;  // the step of each frame
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = static_cast<double>(k) * m.sim.dt;
    if (taken.empty() || t + 1e-9 >= static_cast<double>(taken.size()) / 30.0) taken.push_back(k);
    const long delivered = std::max(0L, static_cast<long>(taken.size()) - 1 - 2);
    const State& at = rows[taken[static_cast<std::size_t>(delivered)]];
    vservo::Rng no_noise(1, vservo::Stream::cameras);
    vservo::CameraImage want, want_des;
    v.capture(0, m.arm.get(), data.get(), at.q, at.t, no_noise, want);
    v.desired(0, m.arm.get(), data.get(), rows[k].ref.q, rows[k].t, want_des);
    INFO("step " << k << ", frame " << delivered);
    REQUIRE(rows[k].image_frame[0] == delivered);
    CHECK(rows[k].images[0] == want);
    CHECK(rows[k].images_des[0] == want_des);
  }
  CHECK(taken.size() == 30);  // frames at 0, 1/30, ..., 29/30 s
  // The body moved: the delivered point crossed pixels, and was seen throughout.
  CHECK(rows.front().images[0][0].value != rows.back().images[0][0].value);
  for (const State& s : rows) CHECK(s.images[0][0].visible);
}

TEST_CASE("a listed camera's CSV columns hold its delivered and desired images row by row",
          "[engine][feature-vision][output]") {
  // A point, a segment and a line seen by a camera with two frames of latency on a moving
  // body, so that the delivered image lags the desired one: each CAM_FEAT column read back
  // from the CSV is the state's entry it names (the layout of docs/scenario-schema.md).
  const vservo::Model m = free_body(
      "[0.05, -0.04, -0.9, 0.05, -0.05, 0.3]",
      "cameras: [{name: cam, mount: {frame: body}, frame_rate: 100, latency: 2}]\n"
      "scene: [{name: p, point: [0.05, 0.02, 0]}, {name: s, type: segment, a: [-0.1, 0, 0], b: [0.1, 0.05, 0]},"
      " {name: l, type: line, point: [0, 0.1, 0], direction: [1, 0.2, 0]}]\n",
      "[0, 0, -0.75, 0, 0, 0]");
  vservo::test::TempDir dir;
  const std::string path = (dir.path / "run.csv").string();
  std::vector<State> rows;
  {
    vservo::TraceWriter w(path, vservo::csv_columns(m));
    vservo::run(m, 1, [&](const State& s) {
      w.row(s);
      rows.push_back(s);
    });
    w.commit();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  // column name => (feature, entry): entry 0-3 of value, 4 visibility; desired or delivered
  struct Want {
    std::string name;
    std::size_t f;
    int k;
    bool des;
  };
  const std::vector<Want> wants = {
      {"cam_p_u", 0, 0, false}, {"cam_p_v_des", 0, 1, true},     {"cam_p_seen", 0, 4, false},
      {"cam_s_u_des", 1, 0, true}, {"cam_s_length", 1, 2, false}, {"cam_s_angle_des", 1, 3, true},
      {"cam_l_rho", 2, 0, false}, {"cam_l_theta_des", 2, 1, true}, {"cam_l_seen", 2, 4, false}};
  std::vector<std::size_t> col;
  for (const Want& w : wants) {
    const auto it = std::find(header.begin(), header.end(), w.name);
    REQUIRE(it != header.end());
    col.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::size_t r = 0, differ = 0;
  for (; std::getline(in, line); ++r) {
    std::vector<double> cells;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) cells.push_back(std::stod(line));
    REQUIRE(r < rows.size());
    for (std::size_t j = 0; j < wants.size(); ++j) {
      const Want& w = wants[j];
      const vservo::FeatureImage& im = (w.des ? rows[r].images_des : rows[r].images)[0][w.f];
      const double want = w.k == 4 ? (im.visible ? 1.0 : 0.0) : im.value[static_cast<std::size_t>(w.k)];
      INFO("row " << r << " column " << w.name);
      CHECK(cells[col[j]] == want);  // shortest round-trip text: exact
    }
    differ += rows[r].images[0][0].value != rows[r].images_des[0][0].value ? 1 : 0;
  }
  CHECK(r == rows.size());
  CHECK(differ > rows.size() / 2);  // the delivered and desired images are told apart
}

TEST_CASE("the inner loop's integral settles where it balances the gravity the nominal model misses",
          "[engine][laws][kdl]") {
  // The PUMA under the joint-velocity law with the inner loop, the true link 3 0.5 kg heavier
  // than the nominal one, held at a fixed reference from a nearby start. At rest at q_des the
  // torque is the true gravity, tau = g_nom(q) + ki integral (qd_ref = qd = 0), so the
  // integral settles at (g_true - g_nom) / ki, g_true from the true chain's inverse dynamics
  // (RNE at rest: an independent computation). The slowest mode decays as exp(-t / 0.1 s)
  // (ki / kv = 10 1/s): after 4 s it is 4e-18 of its start, so what is left is rounding:
  // measured |e| 2.8e-14 rad, |ki integral - (g_true - g_nom)| 9e-14 N m, |tau - g_true|
  // 5e-16 N m; the bounds are 10x those.
  const vservo::Model m =
      vservo::scenario_from_text(
          "robot: {type: urdf, file: " + kConfigs + "puma560.urdf, offsets: {link3: {mass: 0.5}}}\n"
          "controller: {type: joint_velocity, gain: [20, 20, 20, 20, 20, 20],\n"
          "  inner: {kv: [100, 200, 100, 1, 1, 0.02], ki: [1000, 2000, 1000, 10, 10, 0.2]}}\n"
          "trajectory: {type: joints, start: [0, 0.78, -0.78, 0, 0.78, 0]}\n"
          "initial: {q: [0.01, 0.77, -0.77, 0.01, 0.79, 0.01]}\n"
          "simulation: {step: 1.0e-4, duration: 4.0, integrator: rk4}\n",
          "probe.yaml")
          .model;
  State last;
  vservo::run(m, 1, [&](const State& s) { last = s; });
  const auto truth = m.arm->with_offsets(m.arm_offsets);
  const auto td = truth->make_data(), nd = m.arm->make_data();
  const JointVec zero = JointVec::Zero(6);
  const JointVec g_true = truth->inverse_dynamics(*td, last.q, zero, zero);
  const JointVec g_nom = m.arm->inverse_dynamics(*nd, last.q, zero, zero);
  const JointVec ki = m.inner->ki;
  CHECK((last.ref.q - last.q).cwiseAbs().maxCoeff() < 3e-13);
  CHECK(std::abs(g_true[1] - g_nom[1]) > 1.0);  // the error is there to balance: N m
  for (int i = 0; i < 6; ++i) {
    INFO("joint " << i + 1);
    CHECK(std::abs(ki[i] * last.integral[i] - (g_true[i] - g_nom[i])) < 1e-12);
    CHECK(std::abs(last.tau[i] - g_true[i]) < 5e-15);
  }
}

TEST_CASE("laws, robots and camera lists that do not fit together are one-line errors",
          "[engine][scenario]") {
  const std::string puma = "robot: {type: urdf, file: " + kConfigs + "puma560.urdf}\n";
  CHECK_THAT(error_of("robot: {type: free_body}\n"),
             Catch::Contains("controller.type") && Catch::Contains("velocity-controlled"));
  CHECK_THAT(error_of(puma + "controller: {type: joint_velocity, gain: [1, 1, 1, 1, 1, 1]}\n"),
             Catch::Contains("controller.inner") && Catch::Contains("missing"));
  CHECK_THAT(error_of("robot: {type: free_body}\ncontroller: {type: joint_velocity, gain: [1, 1, 1, 1, 1, 1],"
                      " inner: {kv: [1, 1, 1, 1, 1, 1]}}\n"),
             Catch::Contains("controller.inner") && Catch::Contains("no inner loop"));
  CHECK_THAT(error_of("controller: {type: joint_velocity, gain: [1, 1, 1]}\n"),
             Catch::Contains("controller.type") && Catch::Contains("general robot"));
  CHECK_THAT(error_of("robot: {type: free_body}\ncontroller: {type: cartesian_velocity, frame: hand}\n"),
             Catch::Contains("fixture.yaml:2") && Catch::Contains("controller.frame") && Catch::Contains("body"));
  CHECK_THAT(error_of("robot: {type: free_body}\ncontroller: {type: cartesian_velocity}\n"
                      "errors: {disturbance: {amplitude: [1, 0, 0, 0, 0, 0]}}\n"),
             Catch::Contains("errors.disturbance") && Catch::Contains("velocity-controlled"));
  const std::string free = "robot: {type: free_body}\ncontroller: {type: cartesian_velocity}\n";
  CHECK_THAT(error_of(free + "cameras: [{name: a}, {name: a}]\nscene: [{name: p}]\n"),
             Catch::Contains("cameras[1].name") && Catch::Contains("taken"));
  CHECK_THAT(error_of(free + "cameras: [{name: a-b}]\nscene: [{name: p}]\n"),
             Catch::Contains("cameras[0].name"));
  CHECK_THAT(error_of(free + "cameras: [{name: a}]\n"), Catch::Contains("scene") && Catch::Contains("missing"));
  CHECK_THAT(error_of(free + "scene: [{name: p}]\n"), Catch::Contains("scene") && Catch::Contains("no camera"));
  CHECK_THAT(error_of(free + "cameras: [{name: a, mount: {frame: hand}}]\nscene: [{name: p}]\n"),
             Catch::Contains("cameras[0].mount.frame") && Catch::Contains("world, body"));
  CHECK_THAT(error_of(free + "cameras: [{name: a, type: scaled_orthographic}]\nscene: [{name: l, type: line}]\n"),
             Catch::Contains("cameras") && Catch::Contains("line"));
  CHECK_THAT(error_of(free + "cameras: [{name: a, error: {fx: 1, pixel_size: 2}}]\nscene: [{name: p}]\n"),
             Catch::Contains("cameras[0].error.pixel_size") && Catch::Contains("unknown key"));
  CHECK_THAT(error_of(free + "cameras: [{name: a_b}, {name: a}]\nscene: [{name: c}, {name: b_c}]\n"),
             Catch::Contains("fixture.yaml:4") && Catch::Contains("scene[1].name") && Catch::Contains("same CSV column"));
  CHECK_THAT(error_of("cameras: [{name: a}]\nscene: [{name: p}]\n"),
             Catch::Contains("cameras") && Catch::Contains("general robot"));
}
