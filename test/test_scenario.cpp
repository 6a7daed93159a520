// Scenario loading: strict decoding, includes, --set overrides, and one-line errors that name
// the file, the line and the key path.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/scenario.hpp"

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
