// Sweeps: axis parsing, the run grid, seeds, and results independent of jobs, interruption
// and sharding.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/sweep.hpp"

namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const vservo::cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("vservo-sweep-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

vservo::SweepSpec small_spec() {
  vservo::SweepSpec sp;
  sp.scenario = std::string(VSERVO_SOURCE_DIR) + "/scenarios/traj3.yaml";
  sp.sets = {"simulation.duration=0.05", "errors.image_noise.enabled=true"};
  sp.axes = {vservo::parse_grid("controller.kp.0=2000,4000"),
             vservo::parse_range("controller.kd.1=50:150:50")};
  sp.seeds = 3;
  return sp;
}

}  // namespace

TEST_CASE("grid and range axes parse into their values", "[sweep]") {
  const auto g = vservo::parse_grid("controller.kp.0=1, 2 ,3");
  CHECK(g.key == "controller.kp.0");
  CHECK(g.values == std::vector<std::string>{"1", "2", "3"});
  const auto r = vservo::parse_range("simulation.step=2e-4:2e-5:-6e-5");
  // 2e-4, 1.4e-4, 8e-5, 2e-5: the stop is reached, and each value is the decimal itself (the
  // sum start + i step rounded to 12 digits, then printed shortest), not merely close to it.
  CHECK(r.values == std::vector<std::string>{"2e-04", "0.00014", "8e-05", "2e-05"});
  CHECK(std::stod(r.values.back()) == 2e-5);
  // Range values print as the decimals a user would write, not 0.30000000000000004.
  CHECK(vservo::parse_range("a=0.1:0.3:0.1").values == std::vector<std::string>{"0.1", "0.2", "0.3"});
  int k = 0, n = 0;
  vservo::parse_shard("2/3", k, n);
  CHECK(k == 2);
  CHECK(n == 3);
}

TEST_CASE("bad sweep input is a one-line error before any run", "[sweep][errors]") {
  CHECK(error_of([] { vservo::parse_grid("controller.kp.0="); }) ==
        "--grid controller.kp.0=: empty value in the axis");
  CHECK(error_of([] { vservo::parse_grid("kp"); }) == "--grid kp: expected key.path=v1,v2,...");
  CHECK(error_of([] { vservo::parse_range("a=1:2"); }) == "--range a=1:2: expected key.path=start:stop:step");
  CHECK(error_of([] { vservo::parse_range("a=1:x:1"); }) == "--range a=1:x:1: 'x' is not a number");
  CHECK(error_of([] { vservo::parse_range("a=1:2:-1"); }) ==
        "--range a=1:2:-1: the step must be non-zero and lead from start to stop");
  CHECK(error_of([] {
          int k, n;
          vservo::parse_shard("4/3", k, n);
        }) == "--shard 4/3: shard K of N needs 1 <= K <= N, got 4/3");
  auto sp = small_spec();
  sp.axes.push_back(vservo::parse_grid("controller.kpp.0=1"));
  CHECK(error_of([&] { vservo::Sweep s(sp); }) ==
        "--grid controller.kpp.0=1: controller.kpp: unknown key (did you mean 'controller.kp'?)");
  sp = small_spec();
  sp.axes.push_back(vservo::parse_grid("controller.kp.0=5,6"));
  CHECK(error_of([&] { vservo::Sweep s(sp); }) ==
        "--grid controller.kp.0=5,6: 'controller.kp.0' is already an axis (--grid "
        "controller.kp.0=2000,4000)");
  sp = small_spec();
  sp.axes.push_back(vservo::parse_grid("controller.kd.2=100,fast"));
  CHECK(error_of([&] { vservo::Sweep s(sp); }) ==
        "--grid controller.kd.2=fast: controller.kd[2]: expected a number, got 'fast'");
}

TEST_CASE("the sweep is the product of its axes times its seeds, last axis fastest",
          "[sweep]") {
  const vservo::Sweep sw(small_spec());
  REQUIRE(sw.total_runs() == 2 * 3 * 3);
  const auto& runs = sw.runs();
  CHECK(runs[0].values == std::vector<std::string>{"2000", "50"});
  CHECK(runs[3].values == std::vector<std::string>{"2000", "100"});
  CHECK(runs[9].values == std::vector<std::string>{"4000", "50"});
  // Every grid point gets the same seeds; the first is the scenario's own.
  CHECK(runs[0].seed == 1);
  CHECK(runs[1].seed == runs[4].seed);
  CHECK(runs[1].seed != runs[2].seed);
  CHECK(sw.scenario_of(9).model.controller.kp[0] == 4000);
  CHECK(sw.scenario_of(4).model.controller.kd[1] == 100);
  CHECK(sw.scenario_of(4).model.seed == runs[4].seed);
}

TEST_CASE("a sweep gives the same summary for any number of jobs, after a resume, and merged from shards",
          "[sweep]") {
  TempDir a("a"), b("b"), c("c"), m("m");
  const vservo::Sweep sw(small_spec());
  vservo::run_sweep(sw, a.path, 2, false, nullptr, nullptr);
  vservo::run_sweep(sw, b.path, 1, false, nullptr, nullptr);
  const std::string ref = slurp(a.path / "summary.csv");
  CHECK(ref == slurp(b.path / "summary.csv"));
  CHECK(std::count(ref.begin(), ref.end(), '\n') == 1 + sw.total_runs());
  CHECK_FALSE(fs::exists(a.path / "summary.csv.partial"));

  // Interrupted: keep the header and 5 rows, cut the 6th in the middle; resume.
  fs::create_directories(c.path);
  fs::copy_file(a.path / "manifest.json", c.path / "manifest.json");
  {
    std::istringstream in(ref);
    std::ofstream out(c.path / "summary.csv.partial");
    std::string line;
    for (int i = 0; i < 6 && std::getline(in, line); ++i) out << line << '\n';
    std::getline(in, line);
    out << line.substr(0, line.size() / 2);
  }
  const auto o = vservo::run_sweep(sw, c.path, 2, true, nullptr, nullptr);
  CHECK(o.skipped == 5);
  CHECK(o.ran == sw.total_runs() - 5);
  CHECK(slurp(c.path / "summary.csv") == ref);
  CHECK_THROWS_WITH(vservo::run_sweep(sw, c.path, 2, false, nullptr, nullptr),
                    Catch::Contains("already holds a sweep"));

  std::vector<fs::path> shards;
  for (int k = 1; k <= 3; ++k) {
    auto sp = small_spec();
    sp.shard = k;
    sp.shards = 3;
    const vservo::Sweep part(sp);
    CHECK(part.runs().size() == 6);
    shards.push_back(m.path / ("shard" + std::to_string(k)));
    vservo::run_sweep(part, shards.back(), 1, false, nullptr, nullptr);
  }
  CHECK(vservo::merge_sweeps(shards, m.path / "merged") == sw.total_runs());
  CHECK(slurp(m.path / "merged" / "summary.csv") == ref);
  CHECK(slurp(m.path / "merged" / "manifest.json") == slurp(a.path / "manifest.json"));
  CHECK_THROWS_WITH(vservo::merge_sweeps(shards, shards[0]),
                    Catch::Contains("is one of the folders being merged"));
  shards.pop_back();
  CHECK_THROWS_WITH(vservo::merge_sweeps(shards, m.path / "merged2"),
                    Catch::Contains("shard 3/3 is missing"));
}
