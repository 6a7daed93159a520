// Scenario loading: strict decoding, includes, --set overrides, and one-line errors that name
// the file, the line and the key path.

#include <catch2/catch.hpp>

#include <cstring>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "io/scenario.hpp"
#include "sim/camera/orthographic.hpp"
#include "sim/camera/pinhole_model.hpp"
#include "sim/control/cartesian_velocity.hpp"
#include "sim/control/stereo_skill.hpp"
#include "sim/control/visual_servo.hpp"
#include "sim/control/inner_loop.hpp"
#include "sim/control/phases.hpp"
#include "sim/vision/tracker.hpp"
#include "sim/control/joint_velocity.hpp"
#include "sim/estimators/puma_lines_vision.hpp"
#include "sim/camera.hpp"
#include "sim/kinematics.hpp"
#include "sim/vision/feature_vision.hpp"
#include "vision/render.hpp"

#include "support.hpp"

namespace {

using vservo::test::error_of;
using vservo::test::model_of;
using vservo::test::shipped;

using vservo::cfg::ConfigError;


using vservo::test::TempDir;

}  // namespace

TEST_CASE("an empty scenario gets the thesis defaults", "[scenario]") {
  const vservo::Scenario sc = vservo::scenario_from_text("", "empty.yaml");
  const vservo::Model& m = sc.model;
  CHECK(m.name == "empty");
  CHECK(m.robot.a1 == 0.425);
  CHECK(m.robot.mass == vservo::Vec3(10, 5, 2.5));
  CHECK(m.controller.kp == vservo::Vec3(4000, 3000, 20000));
  CHECK(m.sim.dt == 1e-4);
  CHECK(m.sim.duration == 8.0);
  CHECK(sc.output.log_every == 8);
  // Every parameter used is recorded for the sidecar, defaults included.
  CHECK(sc.resolved["controller"]["kd"] == std::vector<double>{100, 100, 200});
  CHECK(sc.resolved["simulation"]["integrator"] == "semi_implicit_euler");
}

TEST_CASE("scenario keys reach the model", "[scenario]") {
  const vservo::Scenario sc = vservo::scenario_from_text(R"(
name: custom
seed: 42
robot: {link_lengths: [0.5, 0.3], masses: [1, 0.8, 0.5], friction_enabled: false}
cameras: {overhead: {pixel_size: 0.002, rounding: floor}, side: {pixel_size: 0.001}}
controller: {kp: [1, 2, 3], kd: [4, 5, 6], edot: filtered, filter_time_constant: 0.01}
trajectory: {type: traj2, peak_velocity: [2, 2, 0.2], frequency: [2, 2, 2], center3: 0.05}
simulation: {step: 2.0e-4, duration: 1, integrator: rk4}
initial: {q: [0.1, 0.2, 0.05]}
output: {log_every: 3, file: out.csv}
)",
                                                         "custom.yaml");
  const vservo::Model& m = sc.model;
  CHECK(sc.model.seed == 42);
  CHECK(m.robot.a1 == 0.5);
  CHECK(m.robot.a2 == 0.3);
  CHECK_FALSE(m.robot.friction_enabled);
  CHECK(m.cameras.overhead.pixel_size == 0.002);
  CHECK(m.cameras.overhead.rounding == vservo::Rounding::floor);
  CHECK(m.controller.edot == vservo::EdotSource::filtered);
  const auto* t2 = std::get_if<vservo::Traj2>(&m.trajectory);
  REQUIRE(t2 != nullptr);
  CHECK(t2->frequency == vservo::Vec3(2, 2, 2));
  CHECK(m.sim.integrator == vservo::Integrator::rk4);
  CHECK(m.sim.has_initial);
  CHECK(m.sim.q0 == vservo::Vec3(0.1, 0.2, 0.05));
  CHECK(sc.output.log_every == 3);
  CHECK(sc.output.file == "out.csv");
}

TEST_CASE("a command-line override sets any key, even one element of a list", "[scenario]") {
  const vservo::Scenario sc = vservo::scenario_from_text(
      "controller: {kp: [1, 2, 3]}\n", "f.yaml",
      {"controller.kp.1=20", "simulation.step=5e-5", "trajectory.type=traj3",
       "trajectory.z_velocity=0.2", "controller.kd=[7, 8, 9]"});
  CHECK(sc.model.controller.kp == vservo::Vec3(1, 20, 3));
  CHECK(sc.model.controller.kd == vservo::Vec3(7, 8, 9));
  CHECK(sc.model.sim.dt == 5e-5);
  const auto* t3 = std::get_if<vservo::Traj3>(&sc.model.trajectory);
  REQUIRE(t3 != nullptr);
  CHECK(t3->z_velocity == 0.2);
}

TEST_CASE("included files give defaults and the including file wins", "[scenario]") {
  TempDir dir;
  std::filesystem::create_directories(dir.path / "configs");
  dir.write("configs/robot.yaml", "robot:\n  masses: [1, 2, 3]\n  gravity: 1.5\n");
  dir.write("configs/both.yaml", "include: robot.yaml\ncontroller: {kp: [9, 9, 9]}\n");
  const auto main = dir.write("main.yaml",
                              "include: [configs/both.yaml]\nrobot:\n  gravity: 2.5\n");
  const vservo::Scenario sc = vservo::load_scenario(main);
  CHECK(sc.model.robot.mass == vservo::Vec3(1, 2, 3));
  CHECK(sc.model.robot.gravity == 2.5);
  CHECK(sc.model.controller.kp == vservo::Vec3(9, 9, 9));
}

TEST_CASE("an error in an included file names that file and line", "[scenario][errors]") {
  TempDir dir;
  const auto inc = dir.write("inc.yaml", "robot:\n  masses: [1, 2, -3]\n");
  const auto main = dir.write("main.yaml", "include: inc.yaml\n");
  try {
    vservo::load_scenario(main);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()) == inc.string() + ":2: robot.masses[2]: expected a number > 0, got -3");
  }
}

TEST_CASE("a missing file is a one-line error naming it", "[scenario][errors]") {
  TempDir dir;
  const auto missing = dir.path / "nope.yaml";
  CHECK_THROWS_WITH(vservo::load_scenario(missing), missing.string() + ": cannot open file (no such file or directory)");
  const auto main = dir.write("main.yaml", "seed: 1\ninclude: [gone.yaml]\n");
  CHECK_THROWS_WITH(vservo::load_scenario(main),
                    Catch::StartsWith(main.string() + ":2: include: " + (dir.path / "gone.yaml").string() + ": cannot open file"));
}

TEST_CASE("include cycles are reported", "[scenario][errors]") {
  TempDir dir;
  dir.write("a.yaml", "include: b.yaml\n");
  dir.write("b.yaml", "include: a.yaml\n");
  CHECK_THROWS_WITH(vservo::load_scenario(dir.path / "a.yaml"), Catch::Contains("include cycle"));
}

TEST_CASE("malformed YAML names the file and line", "[scenario][errors]") {
  CHECK_THROWS_WITH(vservo::scenario_from_text("robot:\n  masses: [1, 2\n", "bad.yaml"),
                    Catch::StartsWith("bad.yaml:") && Catch::Contains("malformed YAML"));
  CHECK(error_of("a: 1\na: 2\n") == "fixture.yaml:2: a: duplicate key");
}

TEST_CASE("an unknown key is an error suggesting the nearest valid key", "[scenario][errors]") {
  CHECK(error_of("controler:\n  kp: [1, 2, 3]\n") ==
        "fixture.yaml:1: controler: unknown key (did you mean 'controller'?)");
  CHECK(error_of("seed: 3\ncontroller:\n  kpp: [1, 2, 3]\n") ==
        "fixture.yaml:3: controller.kpp: unknown key (did you mean 'controller.kp'?)");
  // A key of another trajectory type is unknown for this one.
  CHECK(error_of("trajectory: {type: traj1, frequency: [1, 1, 1]}\n") ==
        "fixture.yaml:1: trajectory.frequency: unknown key (valid here: joint_velocity, type)");
  CHECK(error_of("", {"controler.kp=[1, 2, 3]"}) ==
        "--set controler.kp=[1, 2, 3]: controler: unknown key (did you mean 'controller'?)");
}

TEST_CASE("a wrong type is an error naming the key and line", "[scenario][errors]") {
  CHECK(error_of("simulation:\n  step: fast\n") ==
        "fixture.yaml:2: simulation.step: expected a number, got 'fast'");
  CHECK(error_of("controller:\n  kp: [1, 2]\n") ==
        "fixture.yaml:2: controller.kp: expected a list of 3 numbers, got a list of 2");
  CHECK(error_of("robot: 5\n") == "fixture.yaml:1: robot: expected a map, got '5'");
  CHECK(error_of("robot:\n  friction_enabled: maybe\n") ==
        "fixture.yaml:2: robot.friction_enabled: expected true or false, got 'maybe'");
  CHECK(error_of("cameras:\n  overhead:\n    rounding: up\n") ==
        "fixture.yaml:3: cameras.overhead.rounding: expected one of nearest, floor, got 'up'");
  CHECK(error_of("output:\n  log_every: 2.5\n") ==
        "fixture.yaml:2: output.log_every: expected a whole number, got '2.5'");
}

TEST_CASE("a value out of range is an error naming the key and line", "[scenario][errors]") {
  CHECK(error_of("robot:\n  masses: [10, -5, 2.5]\n") ==
        "fixture.yaml:2: robot.masses[1]: expected a number > 0, got -5");
  CHECK(error_of("simulation:\n  step: 0\n") ==
        "fixture.yaml:2: simulation.step: expected a number > 0, got 0");
  CHECK(error_of("simulation:\n  step: -1e-4\n") ==
        "fixture.yaml:2: simulation.step: expected a number > 0, got -1e-4");
  CHECK(error_of("cameras:\n  side:\n    pixel_size: 0\n") ==
        "fixture.yaml:3: cameras.side.pixel_size: expected a number in [1e-09, 1], got 0");
  CHECK(error_of("simulation: {step: 2, duration: 1}\n") ==
        "fixture.yaml:1: simulation.step: longer than simulation.duration");
  CHECK(error_of("robot:\n  stroke: [0.2, 0.1]\n") ==
        "fixture.yaml:2: robot.stroke: expected [min, max] with min < max");
  CHECK(error_of("robot:\n  friction: [0.1, nan, 0]\n") ==
        "fixture.yaml:2: robot.friction[1]: expected a number >= 0, got nan");
  CHECK(error_of("", {"simulation.step=0"}) ==
        "--set simulation.step=0: simulation.step: expected a number > 0, got 0");
}

TEST_CASE("a malformed override is an error", "[scenario][errors]") {
  CHECK(error_of("", {"simulation.step"}) == "--set simulation.step: expected key.path=value");
  CHECK(error_of("controller: {kp: [1, 2, 3]}\n", {"controller.kp.7=1"}) ==
        "--set controller.kp.7=1: controller.kp.7: index 7 past the end of a list of 3");
}

TEST_CASE("edit distance counts insertions, deletions and substitutions", "[scenario]") {
  CHECK(vservo::cfg::edit_distance("kp", "kp") == 0);
  CHECK(vservo::cfg::edit_distance("kpp", "kp") == 1);
  CHECK(vservo::cfg::edit_distance("controler", "controller") == 1);
  CHECK(vservo::cfg::edit_distance("kitten", "sitting") == 3);
}

// Every key the loader reads, set to a distinctive value at once, reaches the Model field
// it names. The list of keys checked is compared with the schema page's tables and with the
// keys the loader records (Scenario::resolved): a key added to either without a check here
// fails the test.
namespace {

// The keys of docs/scenario-schema.md's tables, from "Top level" to "CSV columns", full paths:
// a section's own keys get its name ("## `robot`: ..." gives robot.KEY); a section of several
// (the fault tolerance one) and "Top level" list full paths already.
std::set<std::string> documented_keys() {
  std::ifstream in(std::string(VSERVO_SOURCE_DIR) + "/docs/scenario-schema.md");
  std::set<std::string> keys;
  std::string prefix;
  bool on = false;
  const auto ticked = [](const std::string& text) {
    std::vector<std::string> out;
    for (std::size_t a = text.find('`'); a != std::string::npos; a = text.find('`', a + 1)) {
      const auto b = text.find('`', a + 1);
      if (b == std::string::npos) break;
      out.push_back(text.substr(a + 1, b - a - 1));
      a = b;
    }
    return out;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) {
      if (line == "## Top level") on = true;
      if (line == "## CSV columns") break;
      const auto words = ticked(line);
      prefix = words.size() == 1 ? words[0] + "." : "";
      continue;
    }
    if (!on || line.rfind("| `", 0) != 0) continue;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    for (const auto& k : ticked(first)) keys.insert(prefix + k);
  }
  return keys;
}

// The leaves of the resolved parameters as key paths; the maps of a list as KEY[i].SUB.
void leaf_keys(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string p = path.empty() ? k : path + "." + k;
    if (v.is_object()) {
      leaf_keys(v, p, out);
    } else if (v.is_array() && !v.empty() && v[0].is_object()) {
      for (const auto& item : v) leaf_keys(item, p + "[i]", out);
    } else {
      out.insert(p);
    }
  }
}

using vservo::Vec2;
using vservo::Vec3;

// What the rendered measurement (cameras.measurement: rendered) returns for one pose, with
// the loaded model's cameras and robot: the render keys are checked by what they change.
vservo::ImagePoints measured(const vservo::Model& m, const vservo::vision::RenderConfig* cfg) {
  const vservo::JointOrigins o = vservo::forward_kinematics(m.robot, Vec3(0.3, 0.9, 0.1));
  const vservo::ImagePoints predicted = vservo::project(m.cameras, o);
  const auto pm = cfg ? vservo::vision::make_pixel_measurement(m.cameras, *cfg, m.robot) : m.pixels;
  return pm->measure(o, &predicted, 12345);
}

// The render config the keys below ask for.
vservo::vision::RenderConfig probe_render() {
  vservo::vision::RenderConfig c;
  c.overhead_width = 2000, c.overhead_height = 1900;
  c.side_width = 250, c.side_height = 1900;
  c.marker_radius = 0.016;
  // The link width shows in the measurement only through the grey cap under each mark (radius
  // marker_radius + link_width / 2): within the blur's reach of the mark's edge, so thin.
  c.link_width = 0.003;
  c.cylinder_diameter = 0.041;
  c.ring_width = 0.0045;
  c.blur_sigma = 0.7;
  c.pixel_noise = 1.5;
  c.k1 = 0.011, c.k2 = -0.012;
  return c;
}

// A render key is in effect: the loaded measurement is the probe config's, and differs from
// the probe config with that one field back at its default.
bool render_key(const vservo::Scenario& sc, void (*reset)(vservo::vision::RenderConfig&)) {
  if (!sc.model.pixels) return false;
  const vservo::vision::RenderConfig want = probe_render();
  vservo::vision::RenderConfig back = want;
  reset(back);
  const vservo::ImagePoints got = measured(sc.model, nullptr);
  return got == measured(sc.model, &want) && !(got == measured(sc.model, &back));
}

const vservo::vision::RenderConfig kRenderDefault{};

struct KeyCheck {
  std::string key;                 // as the schema page names it (full path)
  std::vector<std::string> sets;   // --set overrides that give it a distinctive value
  std::function<bool(const vservo::Scenario&)> ok;
  int traj = 0;                    // 0: any trajectory type; 1, 2, 3: only that one
  std::string base = "";           // a scenario text the sets apply to ("": the SCARA's defaults)
};

const std::string kConfigs = std::string(VSERVO_SOURCE_DIR) + "/configs/";
// Bases of the keys of other robots than the analytic SCARA.
const std::string kScaraKdl = "robot: {dynamics: urdf, urdf: " + kConfigs + "scara.urdf}\n";
const std::string kPuma = "robot: {type: urdf, file: " + kConfigs + "puma560.urdf}\n"
                          "controller: {kp: [1, 1, 1, 1, 1, 1], kd: [1, 1, 1, 1, 1, 1]}\n";
// Two DH joints: a revolute one (a = 0.5) and a prismatic one (a = 0.3).
const std::string kDh = "robot: {type: dh, joints: [{a: 0.5}, {a: 0.3, kind: prismatic}]}\n"
                        "controller: {kp: [1, 1], kd: [1, 1]}\n";

// Thesis 6.3: the PUMA with its wrist locked, measured by its line marks.
const std::string kPumaLines = "robot: {type: urdf, file: " + kConfigs + "puma560.urdf, "
                               "lock: {joint4: 0, joint5: 0, joint6: 0}}\n"
                               "vision: {type: puma_lines}\n"
                               "controller: {kp: [1, 1, 1], kd: [1, 1, 1]}\n";
// A free-flying camera with a camera list and a scene of each kind of feature, and the PUMA
// under a velocity law with its inner loop: the bases of the camera-list, scene and law keys.
const std::string kFreeCam =
    "robot: {type: free_body}\n"
    "controller: {type: cartesian_velocity}\n"
    "cameras: [{name: cam, mount: {frame: body}}, {name: fixed}]\n"
    "scene: [{name: p}, {name: s, type: segment}, {name: l, type: line}, {name: m, frame: body}]\n";
// A free-flying camera servoing on four points and a line: the visual_servo keys' base.
const std::string kServo =
    "robot: {type: free_body}\n"
    "cameras: [{name: cam, mount: {frame: body}}, {name: cam2, mount: {frame: body}}]\n"
    "scene: [{name: p1, point: [-0.1, -0.1, 0]}, {name: p2, point: [0.1, -0.1, 0]},"
    " {name: p3, point: [0.1, 0.1, 0]}, {name: p4, point: [-0.1, 0.1, 0]},"
    " {name: l, type: line, point: [0, 0, 0], direction: [1, 0, 0]}]\n"
    "controller: {type: visual_servo, goal: {translation: [0, 0, 0.75]}}\n";
// Hager's rig, two tool points and three target points under a stereo skill: the stereo_rig and
// stereo_skill keys' base.
const std::string kSkill =
    "robot: {type: free_body}\n"
    "stereo_rig: {fixation: [0.5, 0, 0.1]}\n"
    "scene: [{name: S, frame: body}, {name: T, point: [0, 0.05, 0.03], frame: body},"
    " {name: P, point: [0.5, 0, 0.1]}, {name: Q, point: [0.5, 0.05, 0.14]}, {name: R, point: [0.5, -0.04, 0.2]}]\n"
    "controller: {type: stereo_skill, skills: [{tool: S, target: P}]}\n";
// A free camera over a box, the phases law with each behaviour once: the grasping scene's and the
// phases law's keys' base.
const std::string kGrasp =
    "robot: {type: free_body}\n"
    "cameras: [{name: eye, size: [640, 480], focal_length: [525, 525], mount: {frame: body}}, {name: aside}]\n"
    "objects: [{name: box, position: [0.03, -0.02]}, {name: ball, shape: sphere, position: [0.2, 0.1]}]\n"
    "hand: {frame: body}\n"
    "tracker: {object: box}\n"
    "controller: {type: phases, motion: jacobian, phases: ["
    "{name: c, do: center, until: {e_below: 1}}, {name: l, do: lateral}, {name: a, do: approach, until: {e_below: 0.001}},"
    " {name: m, do: move, until: {force_above: 2}}, {name: g, do: gripper, until: {after: 0.5}}]}\n"
    "initial: {q: [0, 0, 0.4, 3.141592653589793, 0, 0]}\n";
// Koch's arm: the Panda, velocity-resolved, started from a camera pose (scenarios/koch/grasp.yaml,
// its URDF's path made absolute: a scenario text has no folder).
std::string koch_text() {
  std::ifstream in(std::string(VSERVO_SOURCE_DIR) + "/scenarios/koch/grasp.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string rel = "../../configs/";
  text.replace(text.find(rel), rel.size(), kConfigs);
  return text;
}
const std::string kKoch = koch_text();
// A scaled orthographic camera (it sees no lines).
const std::string kOrtho = "robot: {type: free_body}\n"
                           "controller: {type: cartesian_velocity}\n"
                           "cameras: [{name: cam, type: scaled_orthographic}]\n"
                           "scene: [{name: p}]\n";
const std::string kPumaVel = "robot: {type: urdf, file: " + kConfigs + "puma560.urdf}\n"
                             "controller: {type: joint_velocity, gain: [1, 1, 1, 1, 1, 1],"
                             " inner: {kv: [1, 1, 1, 1, 1, 1]}}\n";
const vservo::CameraSpec& camera(const vservo::Scenario& s, std::size_t i = 0) {
  return s.model.vision->cameras().at(i);
}
const vservo::PinholeIntrinsics& pinhole(const vservo::Scenario& s, bool actual = false) {
  const auto& c = camera(s);
  return dynamic_cast<const vservo::PinholeModel&>(actual ? *c.actual : *c.nominal).intrinsics();
}
const vservo::OrthographicIntrinsics& ortho(const vservo::Scenario& s, bool actual = false) {
  const auto& c = camera(s);
  return dynamic_cast<const vservo::ScaledOrthographicModel&>(actual ? *c.actual : *c.nominal).intrinsics();
}
const vservo::SceneFeature& feature(const vservo::Scenario& s, std::size_t i) {
  return s.model.vision->scene().at(i);
}
const vservo::CartesianVelocityParams& cartesian(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::CartesianVelocityLaw&>(*s.model.law).params();
}
const vservo::VisualServoParams& servo(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::VisualServoLaw&>(*s.model.law).params();
}
const vservo::PhasedParams& phased(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::PhasedLaw&>(*s.model.law).params();
}
// A phase's behaviour's parameter by name (NaN: none of that name).
double phase_param(const vservo::Scenario& s, std::size_t i, const std::string& name) {
  for (const auto& [n, v] : phased(s).phases.at(i).behaviour->parameters())
    if (n == name) return v;
  return std::nan("");
}
const vservo::TrackerParams& tracker(const vservo::Scenario& s) { return s.model.tracker->params(); }
// The first camera's nominal world pose with the robot at its initial joints.
vservo::Pose camera_world(const vservo::Scenario& s) {
  auto d = s.model.arm->make_data();
  return s.model.vision->camera_pose(0, s.model.arm.get(), d.get(), s.model.sim.q0, false);
}
const vservo::StereoSkillParams& skill(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::StereoSkillLaw&>(*s.model.law).params();
}
// A listed camera's nominal or true world pose.
const vservo::Pose& mount(const vservo::Scenario& s, std::size_t i, bool actual = false) {
  return actual ? camera(s, i).mount_actual.frame_T_camera : camera(s, i).mount_nominal.frame_T_camera;
}
// The true camera's pose in the nominal camera's frame (the rig's error).
vservo::Pose rig_error(const vservo::Scenario& s, std::size_t i) {
  return mount(s, i).inverse(Eigen::Isometry) * mount(s, i, true);
}
double baseline_of(const vservo::Scenario& s, bool actual) {
  return (mount(s, 1, actual).translation() - mount(s, 0, actual).translation()).norm();
}
const vservo::JointVelocityParams& joint_law(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::JointVelocityLaw&>(*s.model.law).params();
}
// The rotation vector of a pose's rotation.
vservo::Vec3 rotation_vector(const vservo::Pose& p) {
  const Eigen::AngleAxisd a(p.linear());
  return a.angle() * a.axis();
}
bool near_vec(const vservo::Vec3& a, const vservo::Vec3& b) { return (a - b).norm() < 1e-12; }

const vservo::PumaLinesConfig& lines(const vservo::Scenario& s) {
  return dynamic_cast<const vservo::PumaLinesVision&>(*s.model.joint_vision).config();
}

// The tool frame's pose of a general arm at q.
vservo::Pose tool(const vservo::Scenario& s, const vservo::JointVec& q) {
  const auto& arm = *s.model.arm;
  const auto d = arm.make_data();
  return arm.frame_pose(*d, q, static_cast<int>(arm.frame_names().size()) - 1);
}
vservo::Pose tool(const vservo::Scenario& s) { return tool(s, vservo::JointVec::Zero(s.model.dof())); }
bool near(double a, double b) { return std::abs(a - b) < 1e-12; }

bool traj_is(const vservo::Scenario& sc, std::size_t index) { return sc.model.trajectory.index() == index; }

std::vector<KeyCheck> key_checks() {
  using vservo::Scenario;
  using RC = vservo::vision::RenderConfig;
  return {
      {"name", {"name=keys_probe"}, [](const Scenario& s) { return s.model.name == "keys_probe"; }},
      {"description", {"description=probe text"},
       [](const Scenario& s) { return s.resolved.at("description") == "probe text"; }},
      {"seed", {"seed=4242"}, [](const Scenario& s) { return s.model.seed == 4242; }},
      {"include", {},  // its own two files
       [](const Scenario&) {
         vservo::test::TempDir dir;
         dir.write("inc.yaml", "robot: {gravity: 3.25}\n");
         return vservo::load_scenario(dir.write("main.yaml", "include: inc.yaml\n")).model.robot.gravity == 3.25;
       }},
      // robot
      {"robot.link_lengths", {"robot.link_lengths=[0.51, 0.33]"},
       [](const Scenario& s) { return s.model.robot.a1 == 0.51 && s.model.robot.a2 == 0.33; }},
      {"robot.base_height", {"robot.base_height=0.91"}, [](const Scenario& s) { return s.model.robot.d1 == 0.91; }},
      {"robot.stroke", {"robot.stroke=[0.01, 0.19]"},
       [](const Scenario& s) { return s.model.robot.q3_min == 0.01 && s.model.robot.q3_max == 0.19; }},
      {"robot.masses", {"robot.masses=[9, 4, 2]"}, [](const Scenario& s) { return s.model.robot.mass == Vec3(9, 4, 2); }},
      {"robot.friction", {"robot.friction=[0.11, 0.13, 2.1]"},
       [](const Scenario& s) { return s.model.robot.friction == Vec3(0.11, 0.13, 2.1); }},
      {"robot.friction_enabled", {"robot.friction_enabled=false"},
       [](const Scenario& s) { return !s.model.robot.friction_enabled; }},
      {"robot.gravity", {"robot.gravity=9.7"}, [](const Scenario& s) { return s.model.robot.gravity == 9.7; }},
      {"robot.type", {"robot.type=scara"},
       [](const Scenario& s) { return !s.model.arm && s.model.cameras.enabled && s.model.dof() == 3; }},
      {"robot.dynamics", {}, [](const Scenario& s) { return s.model.arm && s.model.arm->type() == "kdl_chain"; },
       0, kScaraKdl},
      {"robot.urdf", {}, [](const Scenario& s) { return s.model.arm && s.model.arm->frame_index("link3") >= 0; },
       0, kScaraKdl},
      {"robot.file", {}, [](const Scenario& s) { return s.model.dof() == 6 && !s.model.cameras.enabled; }, 0, kPuma},
      {"robot.root", {"robot.root=link1", "controller.kp=[1, 1, 1, 1, 1]", "controller.kd=[1, 1, 1, 1, 1]"},
       [](const Scenario& s) { return s.model.dof() == 5; }, 0, kPuma},
      {"robot.tip", {"robot.tip=link4", "controller.kp=[1, 1, 1, 1]", "controller.kd=[1, 1, 1, 1]"},
       [](const Scenario& s) { return s.model.dof() == 4 && s.model.arm->frame_names().back() == "link4"; }, 0, kPuma},
      {"robot.offsets", {"robot.offsets.link3.mass=0.25"},
       [](const Scenario& s) {
         return s.model.arm_offsets.size() == 1 && s.model.arm_offsets[0].name == "link3.mass" &&
                s.model.arm_offsets[0].delta == 0.25;
       }, 0, kPuma},
      {"trajectory.type", {"trajectory.type=joints"}, [](const Scenario& s) { return traj_is(s, 3); }, 0, kPuma},
      {"trajectory.start", {"trajectory.start=[0.1, 0, 0, 0, 0, 0.2]"},
       [](const Scenario& s) { return std::get<vservo::JointCosine>(s.model.trajectory).start[5] == 0.2; }, 0, kPuma},
      {"trajectory.amplitude", {"trajectory.amplitude=[0.1, 0, 0, 0, 0.3, 0]"},
       [](const Scenario& s) { return std::get<vservo::JointCosine>(s.model.trajectory).amplitude[4] == 0.3; }, 0, kPuma},
      {"trajectory.frequency", {"trajectory.frequency=[2, 2, 2, 2, 2, 3]"},
       [](const Scenario& s) { return std::get<vservo::JointCosine>(s.model.trajectory).frequency[5] == 3; }, 0, kPuma},
      {"robot.joints", {}, [](const Scenario& s) { return s.model.dof() == 2; }, 0, kDh},
      {"robot.lock", {"robot.lock.joint5=0.3"},
       [](const Scenario& s) {  // joints 4, 6 at 0, joint 5 at 0.3: three joints left
         const auto d = s.model.arm->make_data();
         const double z5 = s.model.arm->frame_pose(*d, vservo::JointVec::Zero(3), s.model.arm->frame_index("link6")).linear()(0, 2);
         return s.model.dof() == 3 && std::abs(z5) > 0.1;
       }, 0, kPumaLines},
      {"vision.type", {}, [](const Scenario& s) { return s.model.joint_vision != nullptr; }, 0, kPumaLines},
      {"vision.camera.height", {"vision.camera.height=2.7"},
       [](const Scenario& s) { return lines(s).setup.camera.world_T_camera.translation().z() == 2.7; }, 0, kPumaLines},
      {"vision.camera.focal_length", {"vision.camera.focal_length=2000"},
       [](const Scenario& s) { return lines(s).setup.camera.k.fx == 2000 && lines(s).true_camera.k.fy == 2000; }, 0, kPumaLines},
      {"vision.camera.size", {"vision.camera.size=[2000, 1800]"},
       [](const Scenario& s) { return lines(s).setup.camera.k.height == 1800 && lines(s).setup.camera.k.cx == 1000; }, 0, kPumaLines},
      {"vision.camera.digitise", {"vision.camera.digitise=false"},
       [](const Scenario& s) { return !lines(s).true_camera.digitise; }, 0, kPumaLines},
      {"vision.camera.rounding", {"vision.camera.rounding=floor"},
       [](const Scenario& s) { return lines(s).true_camera.rounding == vservo::Rounding::floor; }, 0, kPumaLines},
      {"vision.mark_length", {"vision.mark_length=0.12"},
       [](const Scenario& s) { return lines(s).setup.marks.at(2).length == 0.12; }, 0, kPumaLines},
      {"vision.camera_error.translation", {"vision.camera_error.translation=[0.01, 0, 0]"},
       [](const Scenario& s) {
         const auto& c = lines(s);
         return near((c.true_camera.world_T_camera.translation() - c.setup.camera.world_T_camera.translation()).norm(), 0.01);
       }, 0, kPumaLines},
      {"vision.camera_error.rotation", {"vision.camera_error.rotation=[0, 0, 0.02]"},
       [](const Scenario& s) {
         const auto& c = lines(s);
         const Eigen::AngleAxisd d(c.setup.camera.world_T_camera.linear().transpose() * c.true_camera.world_T_camera.linear());
         return near(d.angle(), 0.02);
       }, 0, kPumaLines},
      {"vision.noise.sigma", {"vision.noise.sigma=0.2"}, [](const Scenario& s) { return lines(s).noise_sigma == 0.2; },
       0, kPumaLines},
      {"vision.noise.max", {"vision.noise.max=0.7"}, [](const Scenario& s) { return lines(s).noise_max == 0.7; },
       0, kPumaLines},
      {"robot.convention", {"robot.convention=modified"},
       [](const Scenario& s) {
         // Craig: the first a (0.5) before joint 1 turns, the second (0.3) after.
         const Eigen::Vector3d p = tool(s, vservo::joints(0.5, 0.0)).translation();
         return near(p.x(), 0.5 + 0.3 * std::cos(0.5)) && near(p.y(), 0.3 * std::sin(0.5));
       }, 0, kDh},
      {"robot.joints[i].kind", {"robot.joints.0.kind=prismatic"},
       [](const Scenario& s) { return s.model.joint_kind(0) == vservo::JointKind::prismatic; }, 0, kDh},
      {"robot.joints[i].a", {"robot.joints.0.a=0.7"},
       [](const Scenario& s) { return near(tool(s).translation().x(), 1.0); }, 0, kDh},
      {"robot.joints[i].alpha", {"robot.joints.1.alpha=1.5707963267948966"},
       [](const Scenario& s) { return near(tool(s).linear()(1, 2), -1.0); }, 0, kDh},
      {"robot.joints[i].d", {"robot.joints.1.d=0.2"},
       [](const Scenario& s) { return near(tool(s).translation().z(), 0.2); }, 0, kDh},
      {"robot.joints[i].theta", {"robot.joints.0.theta=0.5"},
       [](const Scenario& s) { return near(tool(s).translation().y(), 0.8 * std::sin(0.5)); }, 0, kDh},
      {"robot.joints[i].mass", {"robot.joints.1.mass=2"},
       [](const Scenario& s) { return s.model.arm->parameter("link2.mass") == 2; }, 0, kDh},
      {"robot.joints[i].com", {"robot.joints.1.com=[0.1, 0.2, 0.3]", "robot.joints.1.mass=1"},
       [](const Scenario& s) {
         return s.model.arm->parameter("link2.com_x") == 0.1 && s.model.arm->parameter("link2.com_z") == 0.3;
       }, 0, kDh},
      {"robot.joints[i].inertia", {"robot.joints.0.inertia=[1, 2, 3, 0, 0, 0]"},
       [](const Scenario& s) {
         const auto d = s.model.arm->make_data();  // massless otherwise: M11 = Izz of link 1
         return near(s.model.arm->mass_matrix(*d, vservo::JointVec::Zero(2))(0, 0), 3.0);
       }, 0, kDh},
      {"robot.joints[i].lower", {"robot.joints.0.lower=-1.5"},
       [](const Scenario& s) { return s.model.arm->joint_limits(0).lower == -1.5; }, 0, kDh},
      {"robot.joints[i].upper", {"robot.joints.0.upper=1.5"},
       [](const Scenario& s) { return s.model.arm->joint_limits(0).upper == 1.5; }, 0, kDh},
      {"robot.joints[i].max_velocity", {"robot.joints.0.max_velocity=2", "robot.joints.1.max_velocity=0.5"},
       [](const Scenario& s) { return s.model.limits.velocity == vservo::joints(2.0, 0.5); }, 0, kDh},
      {"robot.joints[i].max_effort", {"robot.joints.0.max_effort=50", "robot.joints.1.max_effort=60"},
       [](const Scenario& s) { return s.model.limits.torque == vservo::joints(50.0, 60.0); }, 0, kDh},
      {"robot.joints[i].friction", {"robot.joints.1.friction=0.4"},
       [](const Scenario& s) { return s.model.arm->friction_forces(vservo::joints(1.0, -1.0))[1] == -0.4; }, 0, kDh},
      {"robot.joints[i].name", {"robot.joints.0.name=upper_arm"},
       [](const Scenario& s) { return s.model.arm->frame_index("upper_arm") >= 0; }, 0, kDh},
      // the camera list and the scene
      {"cameras[i].name", {"cameras.0.name=hand"}, [](const Scenario& s) { return camera(s).name == "hand"; }, 0, kFreeCam},
      {"cameras[i].type", {}, [](const Scenario& s) { return camera(s).nominal->type() == "scaled_orthographic"; }, 0, kOrtho},
      {"cameras[i].size", {"cameras.0.size=[800, 600]"},
       [](const Scenario& s) { return pinhole(s).width == 800 && pinhole(s).height == 600 && pinhole(s).cx == 400; }, 0, kFreeCam},
      {"cameras[i].size", {"cameras.0.size=[100, 50]"},
       [](const Scenario& s) { return ortho(s).width == 100 && ortho(s).height == 50 && ortho(s).v0 == 25; }, 0, kOrtho},
      {"cameras[i].focal_length", {"cameras.0.focal_length=[810, 820]"},
       [](const Scenario& s) { return pinhole(s).fx == 810 && pinhole(s).fy == 820; }, 0, kFreeCam},
      {"cameras[i].center", {"cameras.0.center=[300, 200]"},
       [](const Scenario& s) { return pinhole(s).cx == 300 && pinhole(s).cy == 200; }, 0, kFreeCam},
      {"cameras[i].center", {"cameras.0.center=[7, 8]"}, [](const Scenario& s) { return ortho(s).u0 == 7 && ortho(s).v0 == 8; }, 0, kOrtho},
      {"cameras[i].skew", {"cameras.0.skew=0.5"}, [](const Scenario& s) { return pinhole(s).skew == 0.5; }, 0, kFreeCam},
      {"cameras[i].distortion", {"cameras.0.distortion=[0.1, 0.2, 0.3, 0.4, 0.5]"},
       [](const Scenario& s) {
         const auto& k = pinhole(s);
         return k.k1 == 0.1 && k.k2 == 0.2 && k.p1 == 0.3 && k.p2 == 0.4 && k.k3 == 0.5;
       }, 0, kFreeCam},
      {"cameras[i].near", {"cameras.0.near=0.05"},
       [](const Scenario& s) { return dynamic_cast<const vservo::PinholeModel&>(*camera(s).nominal).near() == 0.05; }, 0, kFreeCam},
      {"cameras[i].pixel_size", {"cameras.0.pixel_size=0.002"}, [](const Scenario& s) { return ortho(s).pixel_size == 0.002; }, 0, kOrtho},
      {"cameras[i].mount.frame", {}, [](const Scenario& s) { return camera(s).mount_nominal.frame == 0 && camera(s, 1).mount_nominal.frame == -1; }, 0, kFreeCam},
      {"cameras[i].mount.pose.translation", {"cameras.0.mount.pose.translation=[0.1, 0.2, 0.3]"},
       [](const Scenario& s) { return camera(s).mount_nominal.frame_T_camera.translation() == vservo::Vec3(0.1, 0.2, 0.3); }, 0, kFreeCam},
      {"cameras[i].mount.pose.rotation", {"cameras.0.mount.pose.rotation=[0.1, -0.2, 0.3]"},
       [](const Scenario& s) { return near_vec(rotation_vector(camera(s).mount_nominal.frame_T_camera), {0.1, -0.2, 0.3}); }, 0, kFreeCam},
      {"cameras[i].frame_rate", {"cameras.0.frame_rate=30"}, [](const Scenario& s) { return camera(s).timing.frame_rate == 30; }, 0, kFreeCam},
      {"cameras[i].latency", {"cameras.0.latency=2"}, [](const Scenario& s) { return camera(s).timing.latency == 2; }, 0, kFreeCam},
      {"cameras[i].digitise", {"cameras.0.digitise=true"}, [](const Scenario& s) { return camera(s).digitise; }, 0, kFreeCam},
      {"cameras[i].rounding", {"cameras.0.rounding=floor"}, [](const Scenario& s) { return camera(s).rounding == vservo::Rounding::floor; }, 0, kFreeCam},
      {"cameras[i].noise.sigma", {"cameras.0.noise.sigma=0.5"},
       [](const Scenario& s) { return camera(s).noise_sigma == 0.5 && camera(s).noise_max == 1.5; }, 0, kFreeCam},
      {"cameras[i].noise.max", {"cameras.0.noise.max=0.7"}, [](const Scenario& s) { return camera(s).noise_max == 0.7; }, 0, kFreeCam},
      {"cameras[i].error.fx", {"cameras.0.error.fx=3"},
       [](const Scenario& s) { return pinhole(s, true).fx == 803 && pinhole(s).fx == 800; }, 0, kFreeCam},
      {"cameras[i].error.fy", {"cameras.0.error.fy=-3"}, [](const Scenario& s) { return pinhole(s, true).fy == 797; }, 0, kFreeCam},
      {"cameras[i].error.cx", {"cameras.0.error.cx=2"}, [](const Scenario& s) { return pinhole(s, true).cx == 322; }, 0, kFreeCam},
      {"cameras[i].error.cy", {"cameras.0.error.cy=-2"}, [](const Scenario& s) { return pinhole(s, true).cy == 238; }, 0, kFreeCam},
      {"cameras[i].error.skew", {"cameras.0.error.skew=0.25"}, [](const Scenario& s) { return pinhole(s, true).skew == 0.25; }, 0, kFreeCam},
      {"cameras[i].error.k1", {"cameras.0.error.k1=0.01"}, [](const Scenario& s) { return pinhole(s, true).k1 == 0.01; }, 0, kFreeCam},
      {"cameras[i].error.k2", {"cameras.0.error.k2=0.02"}, [](const Scenario& s) { return pinhole(s, true).k2 == 0.02; }, 0, kFreeCam},
      {"cameras[i].error.k3", {"cameras.0.error.k3=0.03"}, [](const Scenario& s) { return pinhole(s, true).k3 == 0.03; }, 0, kFreeCam},
      {"cameras[i].error.p1", {"cameras.0.error.p1=0.004"}, [](const Scenario& s) { return pinhole(s, true).p1 == 0.004; }, 0, kFreeCam},
      {"cameras[i].error.p2", {"cameras.0.error.p2=0.005"}, [](const Scenario& s) { return pinhole(s, true).p2 == 0.005; }, 0, kFreeCam},
      {"cameras[i].error.pixel_size", {"cameras.0.error.pixel_size=0.0001"},
       [](const Scenario& s) { return ortho(s, true).pixel_size == 0.0011 && ortho(s).pixel_size == 0.001; }, 0, kOrtho},
      {"cameras[i].error.u0", {"cameras.0.error.u0=1.5"}, [](const Scenario& s) { return ortho(s, true).u0 == 1025.5; }, 0, kOrtho},
      {"cameras[i].error.v0", {"cameras.0.error.v0=-1.5"}, [](const Scenario& s) { return ortho(s, true).v0 == 1022.5; }, 0, kOrtho},
      {"cameras[i].error.mount.translation", {"cameras.0.error.mount.translation=[0.01, 0, 0]", "cameras.0.mount.pose.rotation=[0, 0, 1.5707963267948966]"},
       [](const Scenario& s) {
         // along the nominal camera's x axis, which the mount turned onto the body's y axis
         return near_vec(camera(s).mount_actual.frame_T_camera.translation(), {0, 0.01, 0});
       }, 0, kFreeCam},
      {"cameras[i].error.mount.rotation", {"cameras.0.error.mount.rotation=[0, 0, 0.01]"},
       [](const Scenario& s) { return near_vec(rotation_vector(camera(s).mount_actual.frame_T_camera), {0, 0, 0.01}); }, 0, kFreeCam},
      {"scene[i].name", {"scene.0.name=corner"}, [](const Scenario& s) { return feature(s, 0).name == "corner"; }, 0, kFreeCam},
      {"scene[i].type", {}, [](const Scenario& s) { return feature(s, 1).shape.index() == 1 && feature(s, 2).shape.index() == 2; }, 0, kFreeCam},
      {"scene[i].frame", {}, [](const Scenario& s) { return feature(s, 3).frame == 0 && feature(s, 0).frame == -1; }, 0, kFreeCam},
      {"scene[i].point", {"scene.0.point=[1, 2, 3]", "scene.2.point=[4, 5, 6]"},
       [](const Scenario& s) {
         return std::get<vservo::ScenePoint>(feature(s, 0).shape).p == vservo::Vec3(1, 2, 3) &&
                std::get<vservo::SceneLine>(feature(s, 2).shape).point == vservo::Vec3(4, 5, 6);
       }, 0, kFreeCam},
      {"scene[i].a", {"scene.1.a=[0.1, 0.2, 0.3]"},
       [](const Scenario& s) { return std::get<vservo::SceneSegment>(feature(s, 1).shape).a == vservo::Vec3(0.1, 0.2, 0.3); }, 0, kFreeCam},
      {"scene[i].b", {"scene.1.b=[0.4, 0.5, 0.6]"},
       [](const Scenario& s) { return std::get<vservo::SceneSegment>(feature(s, 1).shape).b == vservo::Vec3(0.4, 0.5, 0.6); }, 0, kFreeCam},
      {"scene[i].direction", {"scene.2.direction=[0, 1, 1]"},
       [](const Scenario& s) { return std::get<vservo::SceneLine>(feature(s, 2).shape).direction == vservo::Vec3(0, 1, 1); }, 0, kFreeCam},
      {"scene[i].pose.translation", {"scene.0.pose.translation=[1, 0, 2]"},
       [](const Scenario& s) { return feature(s, 0).target.pose0.translation() == vservo::Vec3(1, 0, 2); }, 0, kFreeCam},
      {"scene[i].pose.rotation", {"scene.0.pose.rotation=[0.3, 0, 0]"},
       [](const Scenario& s) { return near_vec(rotation_vector(feature(s, 0).target.pose0), {0.3, 0, 0}); }, 0, kFreeCam},
      {"scene[i].velocity", {"scene.0.velocity=[0.1, 0, 0]"},
       [](const Scenario& s) { return feature(s, 0).target.velocity == vservo::Vec3(0.1, 0, 0); }, 0, kFreeCam},
      {"scene[i].angular_velocity", {"scene.0.angular_velocity=[0, 0, 0.2]"},
       [](const Scenario& s) { return feature(s, 0).target.angular_velocity == vservo::Vec3(0, 0, 0.2); }, 0, kFreeCam},
      // the control laws
      {"controller.type", {},
       [](const Scenario& s) { return s.model.law && s.model.law->type() == "cartesian_velocity" && !s.model.inner; }, 0, kFreeCam},
      {"controller.gain", {"controller.gain=[1, 2, 3, 4, 5, 6]"},
       [](const Scenario& s) { return joint_law(s).lambda == vservo::joints(1, 2, 3, 4, 5, 6); }, 0, kPumaVel},
      {"controller.feedforward", {"controller.feedforward=false"},
       [](const Scenario& s) { return !joint_law(s).feed_forward; }, 0, kPumaVel},
      {"controller.frame", {"controller.frame=body"}, [](const Scenario& s) { return cartesian(s).frame == 0; }, 0, kFreeCam},
      {"controller.task", {"controller.task=position"},
       [](const Scenario& s) { return cartesian(s).task == vservo::CartesianTask::position; }, 0, kFreeCam},
      {"controller.damping", {"controller.damping=0.01"}, [](const Scenario& s) { return cartesian(s).damping == 0.01; }, 0, kFreeCam},
      // visual_servo
      {"controller.camera", {"controller.camera=cam2"}, [](const Scenario& s) { return servo(s).camera == 1; }, 0, kServo},
      {"controller.scheme", {"controller.scheme=pbvs"},
       [](const Scenario& s) { return servo(s).features.size() == 1 && servo(s).features[0].type == vservo::ServoFeatureType::pose; },
       0, kServo},
      {"controller.translation", {"controller.scheme=pbvs", "controller.translation=camera_to_target"},
       [](const Scenario& s) { return servo(s).features[0].translation == vservo::vs::PoseTranslation::camera_to_target; }, 0, kServo},
      {"controller.reference_point", {"controller.scheme=2.5d", "controller.reference_point=p3"},
       [](const Scenario& s) { return servo(s).features[0].type == vservo::ServoFeatureType::hybrid && servo(s).features[0].scene == 2; },
       0, kServo},
      {"controller.features", {"controller.features=[{of: p2}, {of: l, type: line}]"},
       [](const Scenario& s) { return servo(s).features.size() == 2 && servo(s).features[1].scene == 4; }, 0, kServo},
      {"controller.features[i].type", {"controller.features=[{of: p2, type: point3d}]"},
       [](const Scenario& s) { return servo(s).features[0].type == vservo::ServoFeatureType::point3d; }, 0, kServo},
      {"controller.features[i].of", {"controller.features=[{of: p3}]"},
       [](const Scenario& s) { return servo(s).features[0].scene == 2; }, 0, kServo},
      {"controller.features[i].name", {"controller.features=[{of: p3, name: q}]"},
       [](const Scenario& s) { return servo(s).features[0].name == "q"; }, 0, kServo},
      {"controller.features[i].translation", {"controller.features=[{type: pose, translation: camera_to_target}]"},
       [](const Scenario& s) { return servo(s).features[0].translation == vservo::vs::PoseTranslation::camera_to_target; }, 0, kServo},
      {"controller.goal.translation", {"controller.goal.translation=[0, 0.1, 0.5]"},
       [](const Scenario& s) { return servo(s).cd_T_o.translation() == vservo::Vec3(0, 0.1, 0.5); }, 0, kServo},
      {"controller.goal.rotation", {"controller.goal.rotation=[0, 0, 0.3]"},
       [](const Scenario& s) { return near_vec(rotation_vector(servo(s).cd_T_o), {0, 0, 0.3}); }, 0, kServo},
      {"controller.interaction", {"controller.interaction=mean"},
       [](const Scenario& s) { return servo(s).interaction == vservo::InteractionAt::mean; }, 0, kServo},
      {"controller.depth", {"controller.depth=estimated"},
       [](const Scenario& s) { return servo(s).depth == vservo::DepthFrom::estimated; }, 0, kServo},
      {"controller.depth_scale", {"controller.depth_scale=1.5"}, [](const Scenario& s) { return servo(s).depth_scale == 1.5; }, 0, kServo},
      {"controller.gain.at_zero", {"controller.gain={at_zero: 5}"},
       [](const Scenario& s) { return servo(s).adaptive && servo(s).adaptive_gain.at_zero == 5; }, 0, kServo},
      {"controller.gain.at_infinity", {"controller.gain={at_infinity: 0.3}"},
       [](const Scenario& s) { return servo(s).adaptive && servo(s).adaptive_gain.at_infinity == 0.3; }, 0, kServo},
      {"controller.gain.slope_at_zero", {"controller.gain={slope_at_zero: 20}"},
       [](const Scenario& s) { return servo(s).adaptive && servo(s).adaptive_gain.slope_at_zero == 20; }, 0, kServo},
      {"controller.smooth_start", {"controller.smooth_start=3"}, [](const Scenario& s) { return servo(s).mu == 3; }, 0, kServo},
      {"controller.secondary", {"controller.secondary=[0, 0, 0.1, 0, 0, 0]"},
       [](const Scenario& s) { return servo(s).secondary[2] == 0.1 && servo(s).secondary.norm() == 0.1; }, 0, kServo},
      {"controller.stop.e_norm", {"controller.stop.e_norm=0.002"}, [](const Scenario& s) { return servo(s).stop_e_norm == 0.002; }, 0, kServo},
      {"controller.stop.iterations", {"controller.stop.iterations=77"}, [](const Scenario& s) { return servo(s).max_iterations == 77; }, 0, kServo},
      {"controller.stop.at_convergence", {"controller.stop.at_convergence=false"},
       [](const Scenario& s) { return !servo(s).stop_at_convergence; }, 0, kServo},
      {"controller.pose_estimator", {"controller.scheme=pbvs", "controller.pose_estimator=gauss_newton"},
       [](const Scenario& s) { return dynamic_cast<const vservo::VisualServoLaw&>(*s.model.law).needs_pose(); }, 0, kServo},
      {"initial.camera_to_target.translation", {"initial.camera_to_target.translation=[0, 0, 2]"},
       [](const Scenario& s) { return feature(s, 0).target.pose0.translation() == vservo::Vec3(0, 0, 2); }, 0, kServo},
      {"initial.camera_to_target.rotation", {"initial.camera_to_target.rotation=[0, 0, 0.5]"},
       [](const Scenario& s) { return near_vec(rotation_vector(feature(s, 0).target.pose0), {0, 0, 0.5}); }, 0, kServo},
      // stereo_skill (the kSkill base)
      {"controller.type", {}, [](const Scenario& s) { return skill(s).skills.size() == 1; }, 0, kSkill},
      {"controller.cameras", {"controller.cameras=[right, left]"},
       [](const Scenario& s) { return skill(s).cameras[0] == 1 && skill(s).cameras[1] == 0; }, 0, kSkill},
      {"controller.frame", {"controller.frame=body"}, [](const Scenario& s) { return skill(s).frame == 0; }, 0, kSkill},
      {"controller.skills", {"controller.skills=[{tool: S, target: P}, {tool: T, target: Q}]"},
       [](const Scenario& s) { return skill(s).skills.size() == 2 && skill(s).groups.size() == 2; }, 0, kSkill},
      {"controller.skills[i].type", {"controller.skills.0.type=alignment", "controller.skills.0.tool=[S, T]", "controller.skills.0.target=[P, Q]"},
       [](const Scenario& s) {
         return skill(s).skills.size() == 2 && skill(s).groups[0].degree == 4 &&
                skill(s).skills[1].skill->type() == vservo::skills::SkillType::line_to_point;
       }, 0, kSkill},
      {"controller.skills[i].tool", {"controller.skills.0.tool=T"},
       [](const Scenario& s) { return skill(s).skills[0].skill->tool().a == 1; }, 0, kSkill},
      {"controller.skills[i].target", {"controller.skills.0.target=Q"},
       [](const Scenario& s) { return skill(s).skills[0].skill->target().a == 3; }, 0, kSkill},
      {"controller.skills[i].name", {"controller.skills.0.name=touch"},
       [](const Scenario& s) { return skill(s).skills[0].name == "touch" && s.model.skill.names[0] == "touch"; }, 0, kSkill},
      {"controller.feedback", {"controller.feedback=position"},
       [](const Scenario& s) { return skill(s).feedback == vservo::SkillFeedback::position; }, 0, kSkill},
      {"controller.motion", {"controller.motion=translation"},
       [](const Scenario& s) { return skill(s).motion == vservo::SkillMotion::translation; }, 0, kSkill},
      {"controller.centre", {"controller.centre=T"}, [](const Scenario& s) { return skill(s).centre == 1; }, 0, kSkill},
      {"controller.gain", {"controller.gain=3.5"}, [](const Scenario& s) { return skill(s).gain == 3.5; }, 0, kSkill},
      {"controller.delay", {"controller.delay=0.079"}, [](const Scenario& s) { return skill(s).delay == 0.079; }, 0, kSkill},
      {"controller.max_speed", {"controller.max_speed=0.08"}, [](const Scenario& s) { return skill(s).max_speed == 0.08; }, 0, kSkill},
      {"controller.secondary", {"controller.secondary=[0, 0, 0, 0, 0, 0.2]"},
       [](const Scenario& s) { return skill(s).secondary[5] == 0.2 && skill(s).secondary.norm() == 0.2; }, 0, kSkill},
      {"controller.approach.axis", {"controller.approach={axis: [Q, P], tool: S, target: R}"},
       [](const Scenario& s) { return skill(s).approach.enabled && skill(s).approach.from == 3 && skill(s).approach.to == 2; }, 0, kSkill},
      {"controller.approach.tool", {"controller.approach={axis: [Q, P], tool: T, target: R}"},
       [](const Scenario& s) { return skill(s).approach.tool == 1; }, 0, kSkill},
      {"controller.approach.target", {"controller.approach={axis: [Q, P], tool: T, target: R}"},
       [](const Scenario& s) { return skill(s).approach.target == 4; }, 0, kSkill},
      {"controller.approach.speed", {"controller.approach={axis: [Q, P], tool: S, target: R, speed: 0.02}"},
       [](const Scenario& s) { return skill(s).approach.speed == 0.02; }, 0, kSkill},
      {"controller.approach.gain", {"controller.approach={axis: [Q, P], tool: S, target: R, gain: 3}"},
       [](const Scenario& s) { return skill(s).approach.gain == 3; }, 0, kSkill},
      {"controller.approach.when_e_below", {"controller.approach={axis: [Q, P], tool: S, target: R, when_e_below: 0.002}"},
       [](const Scenario& s) { return skill(s).approach.when_e_below == 0.002; }, 0, kSkill},
      {"controller.approach.tolerance", {"controller.approach={axis: [Q, P], tool: S, target: R, tolerance: 0.001}"},
       [](const Scenario& s) { return skill(s).approach.tolerance == 0.001; }, 0, kSkill},
      {"controller.singular_angle", {"controller.singular_angle=0.1"},
       [](const Scenario& s) { return skill(s).singular_angle == 0.1; }, 0, kSkill},
      {"controller.stop.e_norm", {"controller.stop.e_norm=0.002"}, [](const Scenario& s) { return skill(s).stop_e_norm == 0.002; }, 0, kSkill},
      {"controller.stop.iterations", {"controller.stop.iterations=77"}, [](const Scenario& s) { return skill(s).max_iterations == 77; }, 0, kSkill},
      {"controller.stop.at_convergence", {"controller.stop.at_convergence=false"},
       [](const Scenario& s) { return !skill(s).stop_at_convergence; }, 0, kSkill},
      {"controller.damping", {"controller.damping=0.01"}, [](const Scenario& s) { return skill(s).damping == 0.01; }, 0, kSkill},
      // stereo_rig (the kSkill base)
      {"stereo_rig.names", {"stereo_rig.names=[a, b]"},
       [](const Scenario& s) { return camera(s, 0).name == "a" && camera(s, 1).name == "b"; }, 0, kSkill},
      {"stereo_rig.fixation", {"stereo_rig.fixation=[0.4, 0.1, 0.2]"},
       [](const Scenario& s) {  // the optical axes cross there
         const vservo::Vec3 f(0.4, 0.1, 0.2);
         for (std::size_t i = 0; i < 2; ++i) {
           const vservo::Vec3 to = (f - mount(s, i).translation()).normalized();
           if ((to - mount(s, i).linear().col(2)).norm() > 1e-12) return false;
         }
         return true;
       }, 0, kSkill},
      {"stereo_rig.direction", {"stereo_rig.direction=[0, -1, 0]"},
       [](const Scenario& s) { return std::abs(mount(s, 0).translation().y() + 0.8) < 1e-12; }, 0, kSkill},
      {"stereo_rig.up", {"stereo_rig.up=[0, 1, 0]"},
       [](const Scenario& s) { return near_vec(mount(s, 0).linear().col(1), {0, -1, 0}); }, 0, kSkill},
      {"stereo_rig.distance", {"stereo_rig.distance=0.5"},
       [](const Scenario& s) { return near(0.5 * (mount(s, 0).translation() + mount(s, 1).translation()).x(), 1.0); }, 0, kSkill},
      {"stereo_rig.baseline", {"stereo_rig.baseline=0.2"}, [](const Scenario& s) { return near(baseline_of(s, false), 0.2); }, 0, kSkill},
      {"stereo_rig.vergence", {"stereo_rig.vergence=0"},
       [](const Scenario& s) { return near_vec(mount(s, 0).linear().col(2), {-1, 0, 0}); }, 0, kSkill},
      {"stereo_rig.size", {"stereo_rig.size=[768, 493]"}, [](const Scenario& s) { return pinhole(s).width == 768 && pinhole(s).height == 493; }, 0, kSkill},
      {"stereo_rig.focal_length", {"stereo_rig.focal_length=[1000, 1100]"},
       [](const Scenario& s) { return pinhole(s).fx == 1000 && pinhole(s).fy == 1100; }, 0, kSkill},
      {"stereo_rig.center", {"stereo_rig.center=[300, 200]"}, [](const Scenario& s) { return pinhole(s).cx == 300 && pinhole(s).cy == 200; }, 0, kSkill},
      {"stereo_rig.near", {"stereo_rig.near=0.01"},
       [](const Scenario& s) { return dynamic_cast<const vservo::PinholeModel&>(*camera(s).nominal).near() == 0.01; }, 0, kSkill},
      {"stereo_rig.frame_rate", {"stereo_rig.frame_rate=27"}, [](const Scenario& s) { return camera(s, 1).timing.frame_rate == 27; }, 0, kSkill},
      {"stereo_rig.latency", {"stereo_rig.latency=2"}, [](const Scenario& s) { return camera(s, 1).timing.latency == 2; }, 0, kSkill},
      {"stereo_rig.digitise", {"stereo_rig.digitise=true"}, [](const Scenario& s) { return camera(s, 1).digitise; }, 0, kSkill},
      {"stereo_rig.rounding", {"stereo_rig.rounding=floor"}, [](const Scenario& s) { return camera(s, 1).rounding == vservo::Rounding::floor; }, 0, kSkill},
      {"stereo_rig.noise.sigma", {"stereo_rig.noise.sigma=0.2"},
       [](const Scenario& s) { return camera(s, 1).noise_sigma == 0.2 && near(camera(s, 1).noise_max, 0.6); }, 0, kSkill},
      {"stereo_rig.noise.max", {"stereo_rig.noise.sigma=0.2", "stereo_rig.noise.max=0.5"},
       [](const Scenario& s) { return camera(s, 1).noise_max == 0.5; }, 0, kSkill},
      {"stereo_rig.error.left_rotation", {"stereo_rig.error.left_rotation=0.1"},  // inward: toward +x of the left camera
       [](const Scenario& s) { return near_vec(rotation_vector(rig_error(s, 0)), {0, 0.1, 0}) && rig_error(s, 1).isApprox(vservo::Pose::Identity()); }, 0, kSkill},
      {"stereo_rig.error.right_rotation", {"stereo_rig.error.right_rotation=0.1"},
       [](const Scenario& s) { return near_vec(rotation_vector(rig_error(s, 1)), {0, -0.1, 0}); }, 0, kSkill},
      {"stereo_rig.error.vergence", {"stereo_rig.error.vergence=0.05"},
       [](const Scenario& s) {
         return near_vec(rotation_vector(rig_error(s, 0)), {0, 0.05, 0}) && near_vec(rotation_vector(rig_error(s, 1)), {0, -0.05, 0});
       }, 0, kSkill},
      {"stereo_rig.error.baseline", {"stereo_rig.error.baseline=-0.1"},
       [](const Scenario& s) { return near(baseline_of(s, true), 0.2) && near(baseline_of(s, false), 0.3); }, 0, kSkill},
      {"stereo_rig.error.distance", {"stereo_rig.error.distance=-0.3"},
       [](const Scenario& s) { return near(mount(s, 0, true).translation().x(), 1.0) && near(mount(s, 1, true).translation().x(), 1.0); }, 0, kSkill},
      {"stereo_rig.error.focal_length", {"stereo_rig.error.focal_length=25"},
       [](const Scenario& s) { return pinhole(s, true).fx == 1275 && pinhole(s, true).fy == 1275 && pinhole(s).fx == 1250; }, 0, kSkill},
      {"stereo_rig.error.center", {"stereo_rig.error.center=[3, -2]"},
       [](const Scenario& s) { return pinhole(s, true).cx == 323 && pinhole(s, true).cy == 238; }, 0, kSkill},
      {"stereo_rig.error.left.translation", {"stereo_rig.error.left.translation=[0.01, 0, 0]"},
       [](const Scenario& s) { return near_vec(rig_error(s, 0).translation(), {0.01, 0, 0}); }, 0, kSkill},
      {"stereo_rig.error.left.rotation", {"stereo_rig.error.left.rotation=[0, 0, 0.02]"},
       [](const Scenario& s) { return near_vec(rotation_vector(rig_error(s, 0)), {0, 0, 0.02}); }, 0, kSkill},
      {"stereo_rig.error.right.translation", {"stereo_rig.error.right.translation=[0, 0.01, 0]"},
       [](const Scenario& s) { return near_vec(rig_error(s, 1).translation(), {0, 0.01, 0}); }, 0, kSkill},
      {"stereo_rig.error.right.rotation", {"stereo_rig.error.right.rotation=[0.03, 0, 0]"},
       [](const Scenario& s) { return near_vec(rotation_vector(rig_error(s, 1)), {0.03, 0, 0}); }, 0, kSkill},
      {"stereo_rig.error.random.rotation", {"stereo_rig.error.random.rotation=0.02"},
       [](const Scenario& s) {
         const double a = rotation_vector(rig_error(s, 0)).norm(), b = rotation_vector(rig_error(s, 1)).norm();
         return a > 0 && a <= 0.06 * std::sqrt(3.0) && b > 0 && a != b && rig_error(s, 0).translation().norm() < 1e-12;
       }, 0, kSkill},
      {"stereo_rig.error.random.translation", {"stereo_rig.error.random.translation=0.01"},
       [](const Scenario& s) {
         const double a = rig_error(s, 0).translation().norm();
         return a > 0 && a <= 0.03 * std::sqrt(3.0) && rotation_vector(rig_error(s, 0)).norm() < 1e-12;
       }, 0, kSkill},
      {"scene[i].jitter", {"scene.2.jitter=0.005"},
       [](const Scenario& s) {
         const vservo::Vec3 d = std::get<vservo::ScenePoint>(feature(s, 2).shape).p - vservo::Vec3(0.5, 0, 0.1);
         return d.lpNorm<Eigen::Infinity>() <= 0.005 && d.norm() > 0;
       }, 0, kSkill},
      // the grasping scene and the phases law (the kGrasp base; Koch's arm: kKoch)
      {"robot.kinematic", {}, [](const Scenario& s) { return s.model.arm->kinematic() && s.model.arm->dof() == 7; }, 0, kKoch},
      {"initial.camera_pose.position", {"initial.camera_pose.position=[0.37, -0.01, 0.31]"},
       [](const Scenario& s) { return (vservo::Vec3(0.37, -0.01, 0.31) - camera_world(s).translation()).norm() < 1e-6; }, 0, kKoch},
      {"initial.camera_pose.look_at", {"initial.camera_pose.look_at=[0.6, 0.1, 0.0]"},
       [](const Scenario& s) {
         const vservo::Pose c = camera_world(s);
         const vservo::Vec3 to = (vservo::Vec3(0.6, 0.1, 0.0) - c.translation()).normalized();
         return to.dot(c.linear().col(2)) > 1 - 1e-9 && std::abs(c.linear().col(0).z()) < 1e-6;
       }, 0, kKoch},
      {"initial.camera_pose.seed", {"initial.camera_pose.seed=[0.5, -0.3, 0, -2.2, 0, 2.0, 0.785]"},
       [](const Scenario& s) {
         const vservo::JointVec q_default = vservo::scenario_from_text(kKoch, "probe.yaml").model.sim.q0;
         return (s.model.sim.q0 - q_default).norm() > 1e-3 && (camera_world(s).translation() - vservo::Vec3(0.36, -0.02, 0.30)).norm() < 1e-6;
       }, 0, kKoch},
      {"initial.camera_pose.camera", {"initial.camera_pose.camera=hand_cam"},
       [](const Scenario& s) { return (camera_world(s).translation() - vservo::Vec3(0.36, -0.02, 0.30)).norm() < 1e-6; }, 0, kKoch},
      {"cameras[i].error.random.rotation", {"cameras.0.error.random.rotation=0.01"},
       [](const Scenario& s) {
         const double a = rotation_vector(camera(s).mount_nominal.frame_T_camera.inverse() * camera(s).mount_actual.frame_T_camera).norm();
         return a > 0 && a < 0.1;
       }, 0, kGrasp},
      {"cameras[i].error.random.translation", {"cameras.0.error.random.translation=0.002"},
       [](const Scenario& s) {
         const vservo::Pose d = camera(s).mount_nominal.frame_T_camera.inverse() * camera(s).mount_actual.frame_T_camera;
         return d.translation().norm() > 0 && d.translation().norm() < 0.02 && rotation_vector(d).norm() < 1e-12;
       }, 0, kGrasp},
      {"table.height", {"table.height=0.1"}, [](const Scenario& s) { return s.model.grasp.table == 0.1; }, 0, kGrasp},
      {"objects[i].name", {"objects.1.name=orb"}, [](const Scenario& s) { return s.model.grasp.objects[1].name == "orb"; }, 0, kGrasp},
      {"objects[i].label", {"objects.0.label=cube"}, [](const Scenario& s) { return s.model.grasp.objects[0].label == "cube"; }, 0, kGrasp},
      {"objects[i].shape", {"objects.0.shape=cylinder", "objects.0.size=[0.05, 0.2, 0.05]"},
       [](const Scenario& s) { return s.model.grasp.objects[0].shape == vservo::grasp::Shape::cylinder; }, 0, kGrasp},
      {"objects[i].size", {"objects.0.size=[0.07, 0.04, 0.03]"},
       [](const Scenario& s) { return s.model.grasp.objects[0].size == vservo::Vec3(0.07, 0.04, 0.03); }, 0, kGrasp},
      {"objects[i].position", {"objects.0.position=[0.1, 0.2]"},
       [](const Scenario& s) { return s.model.grasp.objects[0].position == Eigen::Vector2d(0.1, 0.2); }, 0, kGrasp},
      {"objects[i].yaw", {"objects.0.yaw=0.4"}, [](const Scenario& s) { return s.model.grasp.objects[0].yaw == 0.4; }, 0, kGrasp},
      {"objects[i].mass", {"objects.0.mass=1.5"}, [](const Scenario& s) { return s.model.grasp.objects[0].mass == 1.5; }, 0, kGrasp},
      {"objects[i].features", {"objects.0.features=12"}, [](const Scenario& s) { return tracker(s).features.size() == 12; }, 0, kGrasp},
      {"hand.frame", {"hand.frame=body"}, [](const Scenario& s) { return s.model.grasp.hand.frame == 0; }, 0, kGrasp},
      {"hand.tcp.translation", {"hand.tcp.translation=[0, 0, 0.1]"},
       [](const Scenario& s) { return s.model.grasp.hand.frame_T_tcp.translation() == vservo::Vec3(0, 0, 0.1) && phased(s).frame_T_tcp.translation().z() == 0.1; }, 0, kGrasp},
      {"hand.tcp.rotation", {"hand.tcp.rotation=[0, 0, 0.5]"},
       [](const Scenario& s) { return near_vec(rotation_vector(s.model.grasp.hand.frame_T_tcp), {0, 0, 0.5}); }, 0, kGrasp},
      {"hand.opening", {"hand.opening=0.1"}, [](const Scenario& s) { return s.model.grasp.hand.opening == 0.1; }, 0, kGrasp},
      {"hand.finger_length", {"hand.finger_length=0.06"}, [](const Scenario& s) { return s.model.grasp.hand.finger_length == 0.06; }, 0, kGrasp},
      {"hand.finger_width", {"hand.finger_width=0.03"}, [](const Scenario& s) { return s.model.grasp.hand.finger_width == 0.03; }, 0, kGrasp},
      {"hand.palm_size", {"hand.palm_size=0.05"}, [](const Scenario& s) { return s.model.grasp.hand.palm_size == 0.05; }, 0, kGrasp},
      {"hand.grip_force", {"hand.grip_force=30"}, [](const Scenario& s) { return s.model.grasp.hand.grip_force == 30; }, 0, kGrasp},
      {"hand.friction", {"hand.friction=0.7"}, [](const Scenario& s) { return s.model.grasp.hand.friction == 0.7; }, 0, kGrasp},
      {"hand.lifted", {"hand.lifted=0.02"}, [](const Scenario& s) { return s.model.grasp.lifted == 0.02; }, 0, kGrasp},
      {"contact.stiffness", {"contact.stiffness=2000"}, [](const Scenario& s) { return s.model.grasp.contact.stiffness == 2000; }, 0, kGrasp},
      {"contact.damping", {"contact.damping=5"}, [](const Scenario& s) { return s.model.grasp.contact.damping == 5; }, 0, kGrasp},
      {"force_sensor.noise", {"force_sensor.noise=0.2"}, [](const Scenario& s) { return s.model.grasp.force_noise == 0.2; }, 0, kGrasp},
      {"tracker.camera", {"tracker.camera=aside", "cameras.1.mount.frame=body"}, [](const Scenario& s) { return tracker(s).camera == 1; }, 0, kGrasp},
      {"tracker.object", {"tracker.object=ball"},
       [](const Scenario& s) { return s.model.grasp.target == 1 && tracker(s).features.front() == 8; }, 0, kGrasp},
      {"tracker.drift", {"tracker.drift=0.7"}, [](const Scenario& s) { return tracker(s).drift == 0.7; }, 0, kGrasp},
      {"tracker.loss_rate", {"tracker.loss_rate=0.1"}, [](const Scenario& s) { return tracker(s).loss_rate == 0.1; }, 0, kGrasp},
      {"tracker.border", {"tracker.border=6"}, [](const Scenario& s) { return tracker(s).border == 6; }, 0, kGrasp},
      {"tracker.occluded", {"tracker.occluded=[[0, 0, 640, 40], [0, 400, 100, 480]]"},
       [](const Scenario& s) { return tracker(s).occluded.size() == 2 && tracker(s).occluded[1] == Eigen::Vector4d(0, 400, 100, 480); }, 0, kGrasp},
      {"tracker.min_features", {"tracker.min_features=5"}, [](const Scenario& s) { return tracker(s).min_features == 5; }, 0, kGrasp},
      {"tracker.jumps", {"tracker.jumps=[{time: 1, shift: [2, 3]}, {time: 2, shift: [-2, -3]}]"},
       [](const Scenario& s) { return tracker(s).jumps.size() == 2; }, 0, kGrasp},
      {"tracker.jumps[i].time", {"tracker.jumps=[{time: 1.5}]"}, [](const Scenario& s) { return tracker(s).jumps[0].time == 1.5; }, 0, kGrasp},
      {"tracker.jumps[i].shift", {"tracker.jumps=[{shift: [4, 5]}]"},
       [](const Scenario& s) { return tracker(s).jumps[0].shift == Eigen::Vector2d(4, 5); }, 0, kGrasp},
      {"controller.period", {"controller.period=0.05"}, [](const Scenario& s) { return phased(s).period == 0.05; }, 0, kGrasp},
      {"controller.motion", {"controller.motion=inverse_kinematics"},
       [](const Scenario& s) { return phased(s).motion == vservo::JointMotion::inverse_kinematics; }, 0, kKoch},
      {"controller.ik_seed", {"controller.ik_seed=[0, 0, 0, -1.5, 0, 1.5, 0]"},
       [](const Scenario& s) { return !phased(s).ik_seed_current && phased(s).ik_seed[3] == -1.5; }, 0, kKoch},
      {"controller.centering", {"controller.centering=0.2"}, [](const Scenario& s) { return phased(s).centering == 0.2; }, 0, kGrasp},
      {"controller.excursion", {"controller.excursion=0.5"}, [](const Scenario& s) { return phased(s).excursion == 0.5; }, 0, kGrasp},
      {"controller.damping", {"controller.damping=0.01"}, [](const Scenario& s) { return phased(s).damping == 0.01; }, 0, kGrasp},
      {"controller.rays", {"controller.rays=centre"},
       [](const Scenario& s) { return phase_param(s, 1, "rays") == 1 && phase_param(s, 2, "rays") == 1; }, 0, kGrasp},
      {"controller.phases", {}, [](const Scenario& s) { return phased(s).phases.size() == 5 && s.model.grasp.phase_names[4] == "g"; }, 0, kGrasp},
      {"controller.phases[i].name", {"controller.phases.0.name=centre_it"},
       [](const Scenario& s) { return phased(s).phases[0].name == "centre_it"; }, 0, kGrasp},
      {"controller.phases[i].do", {"controller.phases.0.do=gripper"},
       [](const Scenario& s) { return phased(s).phases[0].behaviour->type() == "gripper"; }, 0, kGrasp},
      {"controller.phases[i].gain", {"controller.phases.0.gain=2.5", "controller.phases.2.gain=0.3"},
       [](const Scenario& s) { return phase_param(s, 0, "gain") == 2.5 && phase_param(s, 2, "gain") == 0.3; }, 0, kGrasp},
      {"controller.phases[i].baseline", {"controller.phases.1.baseline=0.04"},
       [](const Scenario& s) { return phase_param(s, 1, "baseline") == 0.04 && phased(s).phases[1].until.travelled == 0.04; }, 0, kGrasp},
      {"controller.phases[i].speed", {"controller.phases.1.speed=0.03", "controller.phases.3.speed=0.015"},
       [](const Scenario& s) { return phase_param(s, 1, "speed") == 0.03 && phase_param(s, 3, "speed") == 0.015; }, 0, kGrasp},
      {"controller.phases[i].axis", {"controller.phases.1.axis=y"}, [](const Scenario& s) { return phase_param(s, 1, "axis") == 1; }, 0, kGrasp},
      {"controller.phases[i].sign", {"controller.phases.1.sign=-1"}, [](const Scenario& s) { return phase_param(s, 1, "sign") == -1; }, 0, kGrasp},
      {"controller.phases[i].min_disparity", {"controller.phases.1.min_disparity=5"},
       [](const Scenario& s) { return phase_param(s, 1, "min_disparity") == 5; }, 0, kGrasp},
      {"controller.phases[i].offset", {"controller.phases.2.offset=[0, 0.01, 0.12]"},
       [](const Scenario& s) { return phase_param(s, 2, "offset_y") == 0.01 && phase_param(s, 2, "offset_z") == 0.12 && s.model.grasp.approach_offset.z() == 0.12; }, 0, kGrasp},
      {"controller.phases[i].max_speed", {"controller.phases.2.max_speed=0.04"},
       [](const Scenario& s) { return phase_param(s, 2, "max_speed") == 0.04; }, 0, kGrasp},
      {"controller.phases[i].rotation_gain", {"controller.phases.2.rotation_gain=2"},
       [](const Scenario& s) { return phase_param(s, 2, "rotation_gain") == 2; }, 0, kGrasp},
      {"controller.phases[i].excitation.gain", {"controller.phases.2.excitation.gain=0.4"},
       [](const Scenario& s) { return phase_param(s, 2, "excitation_gain") == 0.4; }, 0, kGrasp},
      {"controller.phases[i].excitation.max", {"controller.phases.2.excitation.max=0.03"},
       [](const Scenario& s) { return phase_param(s, 2, "excitation_max") == 0.03; }, 0, kGrasp},
      {"controller.phases[i].excitation.frequency", {"controller.phases.2.excitation.frequency=0.3"},
       [](const Scenario& s) { return phase_param(s, 2, "excitation_frequency") == 0.3; }, 0, kGrasp},
      {"controller.phases[i].triangulation.method", {"controller.phases.2.triangulation.method=midpoint"},
       [](const Scenario& s) { return phase_param(s, 2, "method") == 1; }, 0, kGrasp},
      {"controller.phases[i].triangulation.window", {"controller.phases.2.triangulation.window=40"},
       [](const Scenario& s) { return phase_param(s, 2, "window") == 40; }, 0, kGrasp},
      {"controller.phases[i].triangulation.min_angle", {"controller.phases.2.triangulation.min_angle=0.01"},
       [](const Scenario& s) { return phase_param(s, 2, "min_angle") == 0.01; }, 0, kGrasp},
      {"controller.phases[i].freeze_within", {"controller.phases.2.freeze_within=0.02"},
       [](const Scenario& s) { return phase_param(s, 2, "freeze_within") == 0.02; }, 0, kGrasp},
      {"controller.phases[i].direction", {"controller.phases.3.direction=[0, 0, -2]"},
       [](const Scenario& s) { return phase_param(s, 3, "direction_z") == -1; }, 0, kGrasp},
      {"controller.phases[i].close", {"controller.phases.4.close=false"}, [](const Scenario& s) { return phase_param(s, 4, "close") == 0; }, 0, kGrasp},
      {"controller.phases[i].until.e_below", {"controller.phases.0.until.e_below=2"},
       [](const Scenario& s) { return phased(s).phases[0].until.e_below == 2; }, 0, kGrasp},
      {"controller.phases[i].until.updates", {"controller.phases.0.until.updates=4"},
       [](const Scenario& s) { return phased(s).phases[0].until.updates == 4; }, 0, kGrasp},
      {"controller.phases[i].until.travelled", {"controller.phases.3.until.travelled=0.1"},
       [](const Scenario& s) { return phased(s).phases[3].until.travelled == 0.1; }, 0, kGrasp},
      {"controller.phases[i].until.force_above", {"controller.phases.3.until.force_above=4"},
       [](const Scenario& s) { return phased(s).phases[3].until.force_above == 4 && s.model.grasp.force_threshold == 4 && s.model.grasp.descent_phase == 3; }, 0, kGrasp},
      {"controller.phases[i].until.after", {"controller.phases.4.until.after=0.7"},
       [](const Scenario& s) { return phased(s).phases[4].until.after == 0.7; }, 0, kGrasp},
      {"controller.phases[i].timeout", {"controller.phases.0.timeout=3"}, [](const Scenario& s) { return phased(s).phases[0].timeout == 3; }, 0, kGrasp},
      {"controller.phases[i].max_travel", {"controller.phases.3.max_travel=0.2"},
       [](const Scenario& s) { return phased(s).phases[3].max_travel == 0.2; }, 0, kGrasp},
      {"controller.phases[i].on_limit", {"controller.phases.3.on_limit=no_contact"},
       [](const Scenario& s) { return phased(s).phases[3].on_limit == vservo::GraspFailure::no_contact; }, 0, kGrasp},
      {"controller.inner.type", {"controller.inner.type=computed_torque"},
       [](const Scenario& s) { return s.model.inner->type == vservo::InnerLoopType::computed_torque; }, 0, kPumaVel},
      {"controller.inner.kv", {"controller.inner.kv=[1, 2, 3, 4, 5, 6]"},
       [](const Scenario& s) { return s.model.inner->kv == vservo::joints(1, 2, 3, 4, 5, 6); }, 0, kPumaVel},
      {"controller.inner.ki", {"controller.inner.ki=[6, 5, 4, 3, 2, 1]"},
       [](const Scenario& s) { return s.model.inner->ki == vservo::joints(6, 5, 4, 3, 2, 1); }, 0, kPumaVel},
      {"controller.inner.gravity", {"controller.inner.gravity=false"},
       [](const Scenario& s) { return !s.model.inner->gravity; }, 0, kPumaVel},
      // cameras
      {"cameras.overhead.pixel_size", {"cameras.overhead.pixel_size=0.0013"},
       [](const Scenario& s) { return s.model.cameras.overhead.pixel_size == 0.0013; }},
      {"cameras.overhead.center", {"cameras.overhead.center=[1001, 950]"},
       [](const Scenario& s) { return s.model.cameras.overhead.I0 == 1001 && s.model.cameras.overhead.J0 == 950; }},
      {"cameras.overhead.rounding", {"cameras.overhead.rounding=floor"},
       [](const Scenario& s) { return s.model.cameras.overhead.rounding == vservo::Rounding::floor; }},
      {"cameras.side.pixel_size", {"cameras.side.pixel_size=0.00051"},
       [](const Scenario& s) { return s.model.cameras.side.pixel_size == 0.00051; }},
      {"cameras.side.center", {"cameras.side.center=7"}, [](const Scenario& s) { return s.model.cameras.side.K0 == 7; }},
      {"cameras.side.rounding", {"cameras.side.rounding=floor"},
       [](const Scenario& s) { return s.model.cameras.side.rounding == vservo::Rounding::floor; }},
      {"cameras.overhead.frame_rate", {"cameras.overhead.frame_rate=480"},
       [](const Scenario& s) { return s.model.cameras.overhead.timing.frame_rate == 480; }},
      {"cameras.side.frame_rate", {"cameras.side.frame_rate=240"},
       [](const Scenario& s) { return s.model.cameras.side.timing.frame_rate == 240; }},
      {"cameras.overhead.latency", {"cameras.overhead.latency=2"},
       [](const Scenario& s) { return s.model.cameras.overhead.timing.latency == 2; }},
      {"cameras.side.latency", {"cameras.side.latency=3"},
       [](const Scenario& s) { return s.model.cameras.side.timing.latency == 3; }},
      {"cameras.joint2", {"cameras.joint2=inverse_kinematics"},
       [](const Scenario& s) { return s.model.cameras.joint2 == vservo::Joint2From::inverse_kinematics; }},
      {"cameras.measurement", {"cameras.measurement=rendered"}, [](const Scenario& s) { return s.model.pixels != nullptr; }},
      {"cameras.render.overhead_size", {"cameras.render.overhead_size=[2000, 1900]"},
       [](const Scenario& s) {
         return render_key(s, [](RC& c) { c.overhead_width = kRenderDefault.overhead_width; }) &&
                render_key(s, [](RC& c) { c.overhead_height = kRenderDefault.overhead_height; });
       }},
      {"cameras.render.side_size", {"cameras.render.side_size=[250, 1900]"},
       [](const Scenario& s) {
         return render_key(s, [](RC& c) { c.side_width = kRenderDefault.side_width; }) &&
                render_key(s, [](RC& c) { c.side_height = kRenderDefault.side_height; });
       }},
      {"cameras.render.marker_radius", {"cameras.render.marker_radius=0.016"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.marker_radius = kRenderDefault.marker_radius; }); }},
      {"cameras.render.link_width", {"cameras.render.link_width=0.003"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.link_width = kRenderDefault.link_width; }); }},
      {"cameras.render.cylinder_diameter", {"cameras.render.cylinder_diameter=0.041"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.cylinder_diameter = kRenderDefault.cylinder_diameter; }); }},
      {"cameras.render.ring_width", {"cameras.render.ring_width=0.0045"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.ring_width = kRenderDefault.ring_width; }); }},
      {"cameras.render.blur", {"cameras.render.blur=0.7"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.blur_sigma = kRenderDefault.blur_sigma; }); }},
      {"cameras.render.pixel_noise", {"cameras.render.pixel_noise=1.5"},
       [](const Scenario& s) { return render_key(s, [](RC& c) { c.pixel_noise = kRenderDefault.pixel_noise; }); }},
      {"cameras.render.distortion", {"cameras.render.distortion=[0.011, -0.012]"},
       [](const Scenario& s) {
         return render_key(s, [](RC& c) { c.k1 = kRenderDefault.k1; }) &&
                render_key(s, [](RC& c) { c.k2 = kRenderDefault.k2; });
       }},
      // controller
      {"controller.kp", {"controller.kp=[4100, 3100, 21000]"},
       [](const Scenario& s) { return s.model.controller.kp == Vec3(4100, 3100, 21000); }},
      {"controller.kd", {"controller.kd=[101, 102, 203]"},
       [](const Scenario& s) { return s.model.controller.kd == Vec3(101, 102, 203); }},
      {"controller.edot", {"controller.edot=filtered"},
       [](const Scenario& s) { return s.model.controller.edot == vservo::EdotSource::filtered; }},
      {"controller.filter_time_constant", {"controller.filter_time_constant=0.002"},
       [](const Scenario& s) { return s.model.controller.filter_tau == 0.002; }},
      // trajectory, one type at a time
      {"trajectory.type", {"trajectory.type=traj1"}, [](const Scenario& s) { return traj_is(s, 0); }, 1},
      {"trajectory.type", {"trajectory.type=traj2"}, [](const Scenario& s) { return traj_is(s, 1); }, 2},
      {"trajectory.type", {"trajectory.type=traj3"}, [](const Scenario& s) { return traj_is(s, 2); }, 3},
      {"trajectory.joint_velocity", {"trajectory.joint_velocity=[1.1, 0.9, 0.12]"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj1>(&s.model.trajectory);
         return t && t->velocity == Vec3(1.1, 0.9, 0.12);
       }, 1},
      {"trajectory.peak_velocity", {"trajectory.peak_velocity=[1.2, 0.8, 0.11]"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj2>(&s.model.trajectory);
         return t && t->peak_velocity == Vec3(1.2, 0.8, 0.11);
       }, 2},
      {"trajectory.frequency", {"trajectory.frequency=[1.3, 1.4, 1.5]"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj2>(&s.model.trajectory);
         return t && t->frequency == Vec3(1.3, 1.4, 1.5);
       }, 2},
      {"trajectory.center3", {"trajectory.center3=0.09"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj2>(&s.model.trajectory);
         return t && t->d3 == 0.09;
       }, 2},
      {"trajectory.angular_velocity", {"trajectory.angular_velocity=1.7"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj3>(&s.model.trajectory);
         return t && t->angular_velocity == 1.7;
       }, 3},
      {"trajectory.z_velocity", {"trajectory.z_velocity=0.13"},
       [](const Scenario& s) {
         const auto* t = std::get_if<vservo::Traj3>(&s.model.trajectory);
         return t && t->z_velocity == 0.13;
       }, 3},
      // errors
      {"errors.image_noise.enabled", {"errors.image_noise.enabled=true"},
       [](const Scenario& s) { return s.model.errors.image_noise.enabled; }},
      {"errors.image_noise.unit", {"errors.image_noise.unit=m"},
       [](const Scenario& s) { return !s.model.errors.image_noise.in_pixels; }},
      {"errors.image_noise.max", {"errors.image_noise.max=0.0004"},
       [](const Scenario& s) { return s.model.errors.image_noise.max == 0.0004; }},
      {"errors.image_noise.sigma", {"errors.image_noise.sigma=0.0001"},
       [](const Scenario& s) { return s.model.errors.image_noise.sigma == 0.0001; }},
      {"errors.link_length.enabled", {"errors.link_length.enabled=true"},
       [](const Scenario& s) { return s.model.errors.link_length.enabled; }},
      {"errors.link_length.max", {"errors.link_length.max=0.003"},
       [](const Scenario& s) { return s.model.errors.link_length.max == 0.003; }},
      {"errors.link_length.sigma", {"errors.link_length.sigma=0.0007"},
       [](const Scenario& s) { return s.model.errors.link_length.sigma == 0.0007; }},
      {"errors.link_length.redraw_period", {"errors.link_length.redraw_period=0.25"},
       [](const Scenario& s) { return s.model.errors.link_length.redraw_period == 0.25; }},
      {"errors.disturbance.amplitude", {"errors.disturbance.amplitude=[1, 2, 3]"},
       [](const Scenario& s) { return s.model.errors.disturbance.amplitude == Vec3(1, 2, 3); }},
      {"errors.disturbance.frequency", {"errors.disturbance.frequency=[4, 6, 8]"},
       [](const Scenario& s) { return s.model.errors.disturbance.frequency == Vec3(4, 6, 8); }},
      {"errors.disturbance.phase", {"errors.disturbance.phase=[0.1, 0.2, 0.3]"},
       [](const Scenario& s) { return s.model.errors.disturbance.phase == Vec3(0.1, 0.2, 0.3); }},
      // limits
      {"limits.velocity.enabled", {"limits.velocity.enabled=true"},
       [](const Scenario& s) { return s.model.limits.velocity_enabled; }},
      {"limits.velocity.max", {"limits.velocity.max=[5, 5.5, 1.2]"},
       [](const Scenario& s) { return s.model.limits.velocity == Vec3(5, 5.5, 1.2); }},
      {"limits.torque.enabled", {"limits.torque.enabled=true"},
       [](const Scenario& s) { return s.model.limits.torque_enabled; }},
      {"limits.torque.max", {"limits.torque.max=[90, 95, 99]"},
       [](const Scenario& s) { return s.model.limits.torque == Vec3(90, 95, 99); }},
      // sensors, faults, recovery, detection
      {"sensors.source", {"sensors.source=[sensor, camera, sensor]"},
       [](const Scenario& s) {
         const auto& src = s.model.sensors.source;
         using vservo::Source;
         return src[0] == Source::sensor && src[1] == Source::camera && src[2] == Source::sensor;
       }},
      {"sensors.resolution", {"sensors.resolution=[1000, 2000, 3000]"},
       [](const Scenario& s) { return s.model.sensors.resolution == Vec3(1000, 2000, 3000); }},
      {"sensors.noise", {"sensors.noise=[1.0e-5, 2.0e-5, 3.0e-5]"},
       [](const Scenario& s) { return s.model.sensors.noise == Vec3(1e-5, 2e-5, 3e-5); }},
      {"sensors.velocity", {"sensors.velocity=difference"},
       [](const Scenario& s) { return s.model.sensors.velocity == vservo::VelocitySensor::difference; }},
      {"faults", {"faults=[{}, {}]"}, [](const Scenario& s) { return s.model.faults.list.size() == 2; }},
      {"faults[i].joint", {"faults.0.joint=3", "faults.1.joint=1"},
       [](const Scenario& s) { return s.model.faults.list.at(0).joint == 2 && s.model.faults.list.at(1).joint == 0; }},
      {"faults[i].time", {"faults.0.time=0.6", "faults.1.time=0.9"},
       [](const Scenario& s) { return s.model.faults.list.at(0).time == 0.6 && s.model.faults.list.at(1).time == 0.9; }},
      {"faults[i].mode", {"faults.0.mode=drift", "faults.1.mode=bias"},
       [](const Scenario& s) {
         return s.model.faults.list.at(0).mode == vservo::FaultMode::drift &&
                s.model.faults.list.at(1).mode == vservo::FaultMode::bias;
       }},
      {"faults[i].value", {"faults.0.value=0.002", "faults.1.value=-0.003"},
       [](const Scenario& s) { return s.model.faults.list.at(0).value == 0.002 && s.model.faults.list.at(1).value == -0.003; }},
      {"faults[i].probability", {"faults.0.probability=0.25", "faults.1.probability=0.75"},
       [](const Scenario& s) {
         return s.model.faults.list.at(0).probability == 0.25 && s.model.faults.list.at(1).probability == 0.75;
       }},
      {"recovery.policy", {"recovery.policy=partial"},
       [](const Scenario& s) { return s.model.faults.recovery.policy == vservo::RecoveryPolicy::partial; }},
      {"recovery.trigger", {"recovery.trigger=detection"}, [](const Scenario& s) { return s.model.faults.recovery.on_detection; }},
      {"recovery.time", {"recovery.time=1.25"}, [](const Scenario& s) { return s.model.faults.recovery.time == 1.25; }},
      {"recovery.decel_time", {"recovery.decel_time=0.75"},
       [](const Scenario& s) { return s.model.faults.recovery.decel_time == 0.75; }},
      {"recovery.stop_speed", {"recovery.stop_speed=[0.002, 0.003, 0.004]"},
       [](const Scenario& s) { return s.model.faults.recovery.stop_speed == Vec3(0.002, 0.003, 0.004); }},
      {"recovery.stop_uses_camera", {"recovery.stop_uses_camera=true"},
       [](const Scenario& s) { return s.model.faults.recovery.stop_uses_camera; }},
      {"detection.enabled", {"detection.enabled=true"}, [](const Scenario& s) { return s.model.faults.detection.enabled; }},
      {"detection.threshold", {"detection.threshold=[0.01, 0.02, 0.03]"},
       [](const Scenario& s) { return s.model.faults.detection.threshold == Vec3(0.01, 0.02, 0.03); }},
      {"detection.samples", {"detection.samples=5"}, [](const Scenario& s) { return s.model.faults.detection.samples == 5; }},
      // simulation
      {"simulation.step", {"simulation.step=2.0e-4"}, [](const Scenario& s) { return s.model.sim.dt == 2e-4; }},
      {"simulation.duration", {"simulation.duration=3"}, [](const Scenario& s) { return s.model.sim.duration == 3; }},
      {"simulation.integrator", {"simulation.integrator=rk4"},
       [](const Scenario& s) { return s.model.sim.integrator == vservo::Integrator::rk4; }},
      {"simulation.max_velocity", {"simulation.max_velocity=5000"},
       [](const Scenario& s) { return s.model.sim.max_velocity == 5000; }},
      // initial
      {"initial.q", {"initial.q=[0.1, 0.2, 0.05]"},
       [](const Scenario& s) { return s.model.sim.has_initial && s.model.sim.q0 == Vec3(0.1, 0.2, 0.05); }},
      {"initial.qd", {"initial.qd=[0.3, 0.4, 0.06]"},
       [](const Scenario& s) { return s.model.sim.has_initial && s.model.sim.qd0 == Vec3(0.3, 0.4, 0.06); }},
      // output
      {"output.file", {"output.file=probe.csv"}, [](const Scenario& s) { return s.output.file == "probe.csv"; }},
      {"output.log_every", {"output.log_every=3"}, [](const Scenario& s) { return s.output.log_every == 3; }},
      {"output.columns", {"output.columns=[e, sat2]"},
       [](const Scenario& s) { return s.output.columns == std::vector<std::string>{"e", "sat2"}; }},
      // metrics
      {"metrics.transient", {"metrics.transient=0.75"}, [](const Scenario& s) { return s.model.metrics.transient == 0.75; }},
      {"metrics.settling_band", {"metrics.settling_band=[0.004, 0.005, 0.006]"},
       [](const Scenario& s) { return s.model.metrics.settling_band == Vec3(0.004, 0.005, 0.006); }},
  };
}

}  // namespace

TEST_CASE("every documented key reaches its Model field", "[scenario]") {
  const std::vector<KeyCheck> checks = key_checks();
  std::set<std::string> checked;
  for (const KeyCheck& c : checks) checked.insert(c.key);

  // The keys checked are the schema page's keys, no more, no fewer.
  const std::set<std::string> documented = documented_keys();
  CHECK(documented.size() > 80);
  for (const auto& k : documented) {
    INFO("documented key " << k << " is not checked here");
    CHECK(checked.count(k) == 1);
  }
  for (const auto& k : checked) {
    INFO("key " << k << " is checked here but not documented");
    CHECK(documented.count(k) == 1);
  }

  // The keys of the other robots, each on its base; every key such a base reads is checked.
  for (const KeyCheck& c : checks) {
    if (c.base.empty()) continue;
    INFO(c.key << " on " << c.base);
    CHECK(c.ok(vservo::scenario_from_text(c.base, "probe.yaml", c.sets)));
  }
  for (const std::string& base : {kScaraKdl, kPuma, kDh, kPumaLines, kFreeCam, kOrtho, kPumaVel, kServo, kSkill, kGrasp, kKoch}) {
    std::set<std::string> resolved;
    leaf_keys(vservo::scenario_from_text(base, "probe.yaml").resolved, "", resolved);
    for (std::string k : resolved) {
      // maps keyed by the robot's own names: one documented key each
      for (const char* by_name : {"robot.lock.", "robot.offsets."})
        if (k.rfind(by_name, 0) == 0) k = std::string(by_name, std::strlen(by_name) - 1);
      INFO(base << ": the loader reads " << k << ", not checked here");
      CHECK(checked.count(k) == 1);
    }
  }

  for (int type = 1; type <= 3; ++type) {
    std::vector<std::string> sets;
    for (const KeyCheck& c : checks)
      if (c.base.empty() && (c.traj == 0 || c.traj == type)) sets.insert(sets.end(), c.sets.begin(), c.sets.end());
    const vservo::Scenario sc = vservo::scenario_from_text("", "probe.yaml", sets);
    // Every key the loader recorded is one checked here.
    std::set<std::string> resolved;
    leaf_keys(sc.resolved, "", resolved);
    for (const auto& k : resolved) {
      INFO("trajectory type " << type << ": the loader reads " << k << ", not checked here");
      CHECK(checked.count(k) == 1);
    }
    for (const KeyCheck& c : checks) {
      if (!c.base.empty() || (c.traj != 0 && c.traj != type)) continue;
      INFO("trajectory type " << type << ": " << c.key);
      CHECK(c.ok(sc));
    }
  }
}

TEST_CASE("each mass set's preset brings its friction: the thesis' table", "[scenario]") {
  // docs/model.md, section 1-2: heavy masses (10, 5, 2.5) kg with the chosen friction
  // (0.15, 0.15, 2.5); light masses (1, 0.8, 0.5) kg with the thesis' (0.2, 0.2, 0.8).
  TempDir dir;
  const std::string configs = std::string(VSERVO_SOURCE_DIR) + "/configs/";
  const auto heavy = vservo::load_scenario(dir.write("h.yaml", "include: " + configs + "thesis_heavy.yaml\n"));
  CHECK(heavy.model.robot.mass == vservo::Vec3(10, 5, 2.5));
  CHECK(heavy.model.robot.friction == vservo::Vec3(0.15, 0.15, 2.5));
  const auto light = vservo::load_scenario(dir.write("l.yaml", "include: " + configs + "thesis_light.yaml\n"));
  CHECK(light.model.robot.mass == vservo::Vec3(1, 0.8, 0.5));
  CHECK(light.model.robot.friction == vservo::Vec3(0.2, 0.2, 0.8));
  // Everything else is the shipped scenarios' setup: the robot file and the defaults included
  // one by one resolve to the same parameters.
  for (const char* set : {"heavy", "light"}) {
    INFO(set);
    const auto preset = vservo::load_scenario(
        dir.write("p.yaml", "name: x\ninclude: " + configs + "thesis_" + set + ".yaml\n"));
    const auto apart = vservo::load_scenario(dir.write(
        "a.yaml", "name: x\ninclude: [" + configs + "scara_" + set + ".yaml, " + configs + "thesis_defaults.yaml]\n"));
    CHECK(preset.resolved == apart.resolved);
  }
  // Masses alone keep the default (heavy) friction: what the presets are for.
  const auto masses = vservo::scenario_from_text("robot: {masses: [1, 0.8, 0.5]}\n", "m.yaml");
  CHECK(masses.model.robot.friction == vservo::Vec3(0.15, 0.15, 2.5));
}
