// The stereo-skill law (sim/control/stereo_skill.*) closed around the kinematic tool, against
// what Hager 1997 derives: the sampled loop's decay (1 - k t) per period, the task done exactly
// under calibration error while the position-based comparator misses by more as the error
// grows, the delayed loop's onset of underdamping at the gain its characteristic polynomial
// gives, the singular sets stopping the run, the secondary motion leaving the error alone.

#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "io/scenario.hpp"
#include "sim/control/stereo_skill.hpp"
#include "sim/camera/pinhole_model.hpp"
#include "sim/simulation.hpp"
#include "support.hpp"

namespace vservo {
namespace {

// Hager's rig and a point-to-point task, analog images, no delay, a frame every 40 ms.
const std::string kRig = R"(
robot: {type: free_body}
stereo_rig:
  fixation: [0.5, 0.0, 0.1]
  direction: [1, 0, 0]
  distance: 0.8
  baseline: 0.3
  focal_length: [1250, 1250]
  frame_rate: 25
simulation: {step: 0.001, duration: 3.0}
scene:
  - {name: S, point: [0, 0, 0], frame: body}
  - {name: T, point: [0, 0.05, 0.03], frame: body}
  - {name: P, point: [0.5, 0.0, 0.1]}
  - {name: Q, point: [0.5, 0.08, 0.14]}
)";

const std::string kPointToPoint = kRig + R"(
controller:
  type: stereo_skill
  skills: [{type: point_to_point, tool: S, target: P}]
  motion: translation
  gain: 2.0
initial: {q: [0.46, 0.05, 0.14, 0, 0, 0]}
)";

struct Update {
  double t;
  ServoVec e;
  Vec3 task;
};

struct Trace {
  std::vector<Update> updates;  // one per control update
  std::vector<Vec3> tool;       // every step
  Mat3 last_rotation = Mat3::Identity();
  RunResult result;
};

Trace run_trace(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  const Scenario sc = scenario_from_text(yaml, "fixture.yaml", sets);
  Trace tr;
  long last = -1;
  tr.result = run(sc.model, 1, [&](const State& s) {
    tr.tool.push_back(s.tool_pose.translation());
    tr.last_rotation = s.tool_pose.linear();
    if (s.servo.iteration != last) {
      last = s.servo.iteration;
      tr.updates.push_back({s.t, s.servo.e, s.task_true.head<3>()});
    }
  });
  return tr;
}

// Where the images of S and P fall in the same pixels of both cameras, each true image
// coordinate of S is within 1 px of P's: |s - p| < 2 px / f over the four, and |S - P| is below
// that over the least singular value of the TRUE stereo Jacobian at P (to first order).
double one_pixel_bound(const Scenario& sc, const Vec3& P) {
  Eigen::Matrix<double, 4, 3> J;
  double f = 0.0;
  for (int c = 0; c < 2; ++c) {
    const CameraSpec& cam = sc.model.vision->cameras()[static_cast<std::size_t>(c)];
    const Pose& T = cam.mount_actual.frame_T_camera;
    const skills::StereoCamera sc_cam{T.linear().transpose(), T.translation()};
    J.middleRows<2>(2 * c) = skills::projection_jacobian(sc_cam, P);
    f = dynamic_cast<const PinholeModel&>(*cam.actual).intrinsics().fx;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 4, 3>> svd(J);
  return (2.0 / f) / svd.singularValues().minCoeff();
}

}  // namespace

TEST_CASE("perfect calibration, no delay: the image error shrinks by (1 - k t) each period, to first order",
          "[stereo_skill]") {
  // e(n+1) = e(n) + J (S(n+1) - S(n)) + O(|dS|^2), and S(n+1) - S(n) = -k t J+ e(n): the
  // linear part is (1 - k t) e(n) exactly; the rest is the projection's curvature, second order
  // in the step, so it falls with the offset.
  const double k = 2.0, t = 0.04, rate = 1.0 - k * t;
  const auto worst_deviation = [&](const char* start) {
    const Trace tr = run_trace(kPointToPoint, {std::string("initial.q=") + start});
    REQUIRE(tr.updates.size() > 40);
    double worst = 0.0;
    for (std::size_t n = 1; n < 40; ++n) {
      const ServoVec& e0 = tr.updates[n - 1].e;
      const ServoVec& e1 = tr.updates[n].e;
      REQUIRE(tr.updates[n].t - tr.updates[n - 1].t == Approx(t).margin(1e-12));
      worst = std::max(worst, (e1 - rate * e0).norm() / e0.norm());
    }
    return worst;
  };
  const double tiny = worst_deviation("[0.499999, 0.000001, 0.100001, 0, 0, 0]");   // 1.7 um off
  const double small = worst_deviation("[0.499, 0.001, 0.101, 0, 0, 0]");           // 1.7 mm
  const double large = worst_deviation("[0.49, 0.01, 0.11, 0, 0, 0]");              // 17 mm
  CHECK(tiny < 1e-5);
  // second order: ten times the offset, about ten times the relative deviation
  CHECK(large / small > 5.0);
  CHECK(large / small < 20.0);
  CHECK(small / tiny > 100.0);
}

TEST_CASE("miscalibrated rig: the skill ends on the target, the position-based comparator misses by more as the error grows",
          "[stereo_skill]") {
  // analog images: the skill's task error is the loop's residual; the comparator's is the
  // reconstruction error of P with the wrong calibration
  const auto final_error = [&](const char* feedback, double scale) {
    char rot[64], base[64], focal[64];
    std::snprintf(rot, sizeof rot, "stereo_rig.error.left_rotation=%.17g", 0.05 * scale);
    std::snprintf(base, sizeof base, "stereo_rig.error.baseline=%.17g", 0.03 * scale);
    std::snprintf(focal, sizeof focal, "stereo_rig.error.focal_length=%.17g", 25.0 * scale);
    const Trace tr = run_trace(kPointToPoint, {rot, base, focal, std::string("controller.feedback=") + feedback,
                                              "simulation.duration=8"});
    REQUIRE_FALSE(tr.result.failed);
    return tr.result.metrics.skill.task_error();
  };
  const double skill_1 = final_error("image", 1.0), skill_2 = final_error("image", 2.0);
  const double pbvs_1 = final_error("position", 1.0), pbvs_2 = final_error("position", 2.0);
  // (1 - k t)^200 of a 6 cm start: 1e-9 m; the skill sits there at both error levels
  CHECK(skill_1 < 1e-8);
  CHECK(skill_2 < 1e-8);
  CHECK(pbvs_1 > 1e-3);
  CHECK(pbvs_2 > 1.5 * pbvs_1);
}

TEST_CASE("digitised images: the skill stops where the tool's and the target's pixels coincide, within one pixel",
          "[stereo_skill]") {
  // Both images of S and P rounded to the same pixels: each true image coordinate of S within
  // 1 px of P's, so |s - p| < 2 px / f over the four coordinates, and |S - P| below that times
  // the norm of the true stereo Jacobian's pseudo-inverse at P (first order).
  const Scenario sc = scenario_from_text(kPointToPoint, "fixture.yaml",
                                         {"stereo_rig.digitise=true", "stereo_rig.error.left_rotation=0.05",
                                          "stereo_rig.error.baseline=-0.05", "simulation.duration=6"});
  const RunResult r = run(sc.model, 0, nullptr);
  REQUIRE(r.metrics.skill.e_norm_final == 0.0);
  const double bound = one_pixel_bound(sc, Vec3(0.5, 0.0, 0.1));
  CHECK(r.metrics.skill.task_error() > 0.0);
  CHECK(r.metrics.skill.task_error() < bound);
  // the split: depth along the true cameras' mean optical axis, the rest lateral
  const SkillMetrics& k = r.metrics.skill;
  Vec3 axis = Vec3::Zero();
  for (int c = 0; c < 2; ++c) axis += sc.model.vision->cameras()[static_cast<std::size_t>(c)].mount_actual.frame_T_camera.linear().col(2);
  axis.normalize();
  const Vec3 E = k.task_final.head<3>();
  CHECK(k.depth_error() == Approx(std::abs(E.dot(axis))).epsilon(1e-12));
  CHECK(k.lateral_error() == Approx(std::sqrt(E.squaredNorm() - E.dot(axis) * E.dot(axis))).epsilon(1e-9));
}

TEST_CASE("the delayed loop turns underdamped at the gain where its characteristic roots meet", "[stereo_skill]") {
  // A frame every T = 40 ms, each command acting two periods later: e(n+1) = e(n) - k T e(n-2),
  // z^3 - z^2 + k T = 0 has a double root at z = 2/3 when k T = (2/3)^2 / 3: below it the step
  // response never passes the goal, above it it does. A 1 mm step keeps the perspective's
  // curvature small.
  const double k_crit = (4.0 / 27.0) / 0.04;
  const auto overshoot = [&](double k) {
    char gain[64];
    std::snprintf(gain, sizeof gain, "controller.gain=%.17g", k);
    const Trace tr = run_trace(kPointToPoint, {gain, "controller.delay=0.08", "initial.q=[0.4994, 0.0006, 0.1006, 0, 0, 0]",
                                              "simulation.duration=8"});
    REQUIRE_FALSE(tr.result.failed);
    return tr.result.metrics.skill.overshoot;
  };
  // measured: 0 up to 0.99 k_crit, 3e-10 at 1.01, 6.5e-5 at 1.05, 1.1e-2 at 1.2
  CHECK(overshoot(0.9 * k_crit) == 0.0);
  CHECK(overshoot(0.99 * k_crit) == 0.0);
  CHECK(overshoot(1.01 * k_crit) > 0.0);
  CHECK(overshoot(1.05 * k_crit) > 1e-5);
  CHECK(overshoot(1.2 * k_crit) > 1e-3);
}

TEST_CASE("the speed limit bounds the tool's speed", "[stereo_skill]") {
  // 8 s: long enough for the commanded speed, k |S - P|, to fall below the limit (at 5 mm)
  const Trace tr = run_trace(kPointToPoint, {"controller.max_speed=0.02", "controller.gain=4", "simulation.duration=8"});
  REQUIRE(tr.result.metrics.skill.task_error() < 1e-6);
  double fastest = 0.0;
  for (std::size_t i = 1; i < tr.tool.size(); ++i) fastest = std::max(fastest, (tr.tool[i] - tr.tool[i - 1]).norm() / 0.001);
  CHECK(fastest <= 0.02 * (1.0 + 1e-9));
  CHECK(fastest > 0.0199);
}

TEST_CASE("a secondary motion in the constraint's free directions leaves the image error's path alone", "[stereo_skill]") {
  // point-to-point with the screw about S itself: turning about S does not move S, so a spin
  // superimposed through the null-space projector changes nothing the cameras see of S, up to
  // the free body's step (it holds the body-frame twist over a step, so S's world velocity
  // turns with the body: |v| |w| dt^2 / 2 per step, first order in dt over the run)
  const auto difference = [&](const char* step) {
    const std::vector<std::string> base{"controller.motion=screw", "controller.centre=S", step};
    std::vector<std::string> with = base;
    // a translation too: the constraint takes every translation of S, so the projector
    // removes it (unprojected, it would drag S off the target)
    with.push_back("controller.secondary=[0.02, -0.01, 0.01, 0.2, -0.1, 0.3]");
    const Trace plain = run_trace(kPointToPoint, base), spun = run_trace(kPointToPoint, with);
    REQUIRE(plain.updates.size() == spun.updates.size());
    double worst = 0.0;
    for (std::size_t n = 0; n < plain.updates.size(); ++n)
      worst = std::max(worst, (plain.updates[n].e - spun.updates[n].e).norm());
    // the tool did turn
    CHECK(Eigen::AngleAxisd(plain.last_rotation.transpose() * spun.last_rotation).angle() > 0.5);
    return worst;
  };
  const double coarse = difference("simulation.step=0.001"), fine = difference("simulation.step=0.0001");
  // the bound: 3000 steps of |v| <= k |S - P| = 0.154 m/s, |w| = 0.374 rad/s, as an image
  // error at 0.76 m (1 m there is 1.3 normalised units per camera coordinate, 2.6 for four)
  CHECK(coarse < 3000 * 0.154 * 0.374 * 1e-6 / 2 * 2.7);
  CHECK(fine < coarse / 5.0);
}

TEST_CASE("singular configurations stop the run with the singular set named", "[stereo_skill]") {
  // the target point on the baseline: at the midpoint between the cameras' centres
  SECTION("a point on the baseline") {
    const std::string yaml = kRig + R"(
controller:
  type: stereo_skill
  skills: [{type: point_to_point, tool: S, target: P}]
  singular_angle: 0.2
initial: {q: [0.46, 0.05, 0.14, 0, 0, 0]}
)";
    // a 0.2 rad margin: the target at 0.8 m sees the 0.3 m baseline under 0.37 rad; the tool
    // far out along the viewing direction under less
    const Trace tr = run_trace(yaml, {"initial.q=[-0.6, 0, 0.1, 0, 0, 0]"});
    REQUIRE(tr.result.failed);
    CHECK_THAT(tr.result.message, Catch::Contains("point S is on the camera baseline"));
  }
  SECTION("a line in an epipolar plane") {
    // P-Q along the baseline's direction (world y) through P: in the epipolar plane through P
    const std::string yaml = kRig + R"(
  - {name: R, point: [0.5, 0.1, 0.1]}
controller:
  type: stereo_skill
  skills: [{type: point_to_line, tool: S, target: [P, R]}]
initial: {q: [0.46, 0.05, 0.14, 0, 0, 0]}
)";
    const Trace tr = run_trace(yaml);
    REQUIRE(tr.result.failed);
    CHECK_THAT(tr.result.message, Catch::Contains("line P-R lies in an epipolar plane"));
  }
  SECTION("the same line turned out of the plane is regular") {
    const Trace tr = run_trace(kRig + R"(
controller:
  type: stereo_skill
  skills: [{type: point_to_line, tool: S, target: [P, Q]}]
initial: {q: [0.46, 0.05, 0.14, 0, 0, 0]}
)", {"simulation.duration=8"});
    CHECK_FALSE(tr.result.failed);
    CHECK(tr.result.metrics.skill.task_error() < 1e-6);  // e^(-k t) of 4 cm after 8 s: 5e-9 m
  }
}

TEST_CASE("the PUMA 560 carries the tool point onto the target through its dynamics", "[stereo_skill]") {
  // the shipped scenario: 27 Hz digitised images, 0.079 s, the inner PI loop, torque limits; the
  // images of S and P end in the same pixels, so S is within the one-pixel bound of P, and the
  // tool's path is not much longer than the start's offset
  const Scenario sc = test::shipped("hager/puma_point_to_point.yaml");
  const RunResult r = run(sc.model, 0, nullptr);
  REQUIRE_FALSE(r.failed);
  const SkillMetrics& k = r.metrics.skill;
  CHECK(k.converged);
  CHECK(k.e_norm_final == 0.0);
  CHECK(k.task_error() < one_pixel_bound(sc, Vec3(0.3656, -0.1201, 0.707)));
  const double start = k.task_initial.head<3>().norm();
  CHECK(start == Approx(std::sqrt(0.04 * 0.04 + 0.03 * 0.03 + 0.03 * 0.03)).epsilon(1e-3));
  CHECK(k.tool_path < 1.2 * start);
  for (int j = 0; j < 6; ++j) CHECK(r.metrics.saturated_time()[j] == 0.0);
}

TEST_CASE("the trace's skill columns follow the feedback: image rows in normalised units, the comparator's in m",
          "[stereo_skill]") {
  const auto unit_of = [](const Model& m, const std::string& name) {
    for (const Column& c : csv_columns(m))
      if (c.name == name) return std::string(c.unit);
    return std::string("absent");
  };
  const Model image = scenario_from_text(kPointToPoint, "fixture.yaml").model;
  const Model position = scenario_from_text(kPointToPoint, "fixture.yaml", {"controller.feedback=position"}).model;
  for (const char* c : {"e_pp1_x0", "e_pp1_y0", "e_pp1_x1", "e_pp1_y1", "e_norm"}) CHECK(unit_of(image, c) == "1");
  CHECK(unit_of(image, "e_pp1_x") == "absent");
  for (const char* c : {"e_pp1_x", "e_pp1_y", "e_pp1_z", "e_norm"}) CHECK(unit_of(position, c) == "m");
  CHECK(unit_of(position, "e_pp1_x0") == "absent");
  // the comparator's rows are its error, S (kinematics) - P (triangulated): exact calibration,
  // so S - P itself, the true task error
  const Trace tr = run_trace(kPointToPoint, {"controller.feedback=position"});
  REQUIRE(tr.updates.size() > 2);
  CHECK((tr.updates[1].e.head<3>() - tr.updates[1].task).norm() < 1e-12);
}

TEST_CASE("stereo_skill and stereo_rig bad input: one line naming the file, line and key", "[stereo_skill]") {
  const auto err = [&](const std::string& yaml, const std::vector<std::string>& sets = {}) {
    return test::error_of(yaml, sets);
  };
  // each: the text, and what the message must hold
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"controller.skills.0.type=point_to_plane"}, "controller.skills[0].type: expected one of point_to_point"},
      {{"controller.skills.0.tool=P"}, "controller.skills[0].tool: scene point 'P' is not on the tool's frame"},
      {{"controller.skills.0.target=S"}, "controller.skills[0].target: scene point 'S' is on the robot"},
      {{"controller.skills.0.target=Z"}, "controller.skills[0].target: no scene point 'Z' (points: S, T, P, Q)"},
      {{"controller.skills.0.type=point_to_line"}, "controller.skills[0].target: expected a line: two scene points [P, Q], got"},
      {{"controller.skills.0.type=point_to_line", "controller.skills.0.target=[P, P]"}, "a line needs two different points"},
      {{"controller.skills.0.type=rigid_link", "controller.skills.0.tool=[S, T]", "controller.skills.0.target=[P, Q, P]"},
       "controller.skills[0].tool[0]: expected a line: two scene points [A, B], got 'S'"},
      {{"controller.centre=P"}, "controller.centre: scene point 'P' is not on the tool's frame"},
      {{"controller.cameras=[left, left]"}, "the two cameras are the same"},
      {{"controller.cameras=[left, middle]"}, "controller.cameras[1]: no camera 'middle' in cameras"},
      {{"controller.feedback=both"}, "controller.feedback: expected one of image, position"},
      {{"controller.approach={tool: S, target: P}"}, "controller.approach.axis: missing"},
      {{"controller.skills.0.name=a-b"}, "controller.skills[0].name: expected a name"},
      {{"controller.skills=[{tool: S, target: P}, {tool: T, target: Q, name: pp1}]"}, "the skill name 'pp1' is taken"},
      {{"controller.delay=-1"}, "controller.delay"},
      {{"trajectory.type=traj1"}, "trajectory: a stereo_skill law's goal is its skills' constraints, not a trajectory"},
      {{"stereo_rig.error.tilt=0.1"}, "stereo_rig.error.tilt: unknown key"},
      {{"stereo_rig.up=[1, 0, 0]"}, "stereo_rig.up: expected `up` and `direction` non-zero and not parallel"},
      {{"stereo_rig.names=[left, left]"}, "the name 'left' is taken"},
      {{"controller.feedback=position", "controller.skills=[" + std::string(
            "{tool: S, target: P}, {tool: S, target: Q}, {tool: T, target: P}, {tool: T, target: Q}, "
            "{tool: S, target: P}, {tool: S, target: Q}, {tool: T, target: P}, {tool: T, target: Q}, "
            "{tool: S, target: P}, {tool: S, target: Q}, {tool: T, target: P}]")},
       "33 error rows (1 to 32)"},
      {{"scene.0.jitter=0.01"}, "scene[0].jitter: jitter places a point of the world target at random: this feature is not one"},
  };
  const std::string base = R"(robot: {type: free_body}
stereo_rig: {fixation: [0.5, 0, 0.1]}
scene:
  - {name: S, frame: body}
  - {name: T, point: [0, 0.05, 0.03], frame: body}
  - {name: P, point: [0.5, 0, 0.1]}
  - {name: Q, point: [0.5, 0.05, 0.14]}
controller: {type: stereo_skill, skills: [{tool: S, target: P}]}
)";
  REQUIRE(err(base).empty());
  for (const auto& [sets, want] : cases) {
    const std::string e = err(base, sets);
    INFO(sets.front() << " => " << e);
    CHECK_THAT(e, Catch::Contains(want));
    CHECK(e.find('\n') == std::string::npos);
    // the file and line, or the override that set the value
    CHECK((e.rfind("fixture.yaml:", 0) == 0 || e.rfind("--set controller.", 0) == 0 || e.rfind("--set stereo_rig.", 0) == 0 ||
           e.rfind("--set scene.", 0) == 0 || e.rfind("--set trajectory.", 0) == 0));
  }
  // a camera on the robot cannot be one of the pair
  CHECK_THAT(err(base + "cameras: [{name: eye, mount: {frame: body}}]\n", {"controller.cameras=[left, eye]"}),
             Catch::Contains("camera 'eye' is on the robot; the skills need fixed cameras"));
}

}  // namespace vservo
