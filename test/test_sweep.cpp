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

TEST_CASE("zip and list-valued axes parse: commas inside brackets and quotes do not split",
          "[sweep]") {
  const auto z = vservo::parse_zip("controller.kp.0=1000,2000,4000,controller.kd.0=25, 50 ,100");
  REQUIRE(z.size() == 2);
  CHECK(z[0].key == "controller.kp.0");
  CHECK(z[0].values == std::vector<std::string>{"1000", "2000", "4000"});
  CHECK_FALSE(z[0].zip);
  CHECK(z[1].key == "controller.kd.0");
  CHECK(z[1].values == std::vector<std::string>{"25", "50", "100"});
  CHECK(z[1].zip);
  CHECK(vservo::parse_grid("controller.kp=[100,50,10],[200, 100, 20]").values ==
        std::vector<std::string>{"[100,50,10]", "[200, 100, 20]"});
  // A quoted value may hold a comma or look like key=value; an apostrophe inside a word is text.
  CHECK(vservo::parse_grid("description=\"a, b\",it's").values ==
        std::vector<std::string>{"\"a, b\"", "it's"});
  const auto q = vservo::parse_zip("description='x=1',\"y=2\",seed=1,2");
  REQUIRE(q.size() == 2);
  CHECK(q[0].values == std::vector<std::string>{"'x=1'", "\"y=2\""});
  CHECK(q[1].key == "seed");

  CHECK(error_of([] { vservo::parse_zip("1,2"); }) ==
        "--zip 1,2: expected key.path=v1,v2,...,key.path=w1,w2,...");
  CHECK(error_of([] { vservo::parse_zip("a=1,b="); }) == "--zip a=1,b=: empty value in the axis");
  CHECK(error_of([] { vservo::parse_grid("a=[1,2]],3"); }) ==
        "--grid a=[1,2]],3: ']' without its opening bracket");
  CHECK(error_of([] { vservo::parse_grid("a=\"1,2"); }) == "--grid a=\"1,2: unclosed \" in the values");
  auto sp = small_spec();
  for (auto& a : vservo::parse_zip("controller.kp.2=1,2,3,controller.kd.2=4,5")) sp.axes.push_back(a);
  CHECK(error_of([&] { vservo::Sweep s(sp); }) ==
        "--zip controller.kp.2=1,2,3,controller.kd.2=4,5: 'controller.kd.2' has 2 values but varies "
        "together (zip) with 'controller.kp.2', which has 3 values: give each key of a zip as many");
}

TEST_CASE("zipped axes pair their values, zip groups and plain axes multiply", "[sweep]") {
  vservo::SweepSpec sp;
  sp.scenario = std::string(VSERVO_SOURCE_DIR) + "/scenarios/traj3.yaml";
  sp.sets = {"simulation.duration=0.05"};
  const std::vector<std::string> kp1 = {"2000", "3000"}, kp0 = {"1000", "2000", "4000"},
                                 kd0 = {"25", "50", "100"}, kp2 = {"10000", "30000"},
                                 kd2 = {"150", "250"};
  sp.axes = {vservo::parse_grid("controller.kp.1=2000,3000")};
  for (const char* z : {"controller.kp.0=1000,2000,4000,controller.kd.0=25,50,100",
                        "controller.kp.2=10000,30000,controller.kd.2=150,250"})
    for (auto& a : vservo::parse_zip(z)) sp.axes.push_back(a);
  sp.seeds = 2;
  const vservo::Sweep sw(sp);
  // The runs computed here: plain axis x zip group 1 x zip group 2 x seeds, the last fastest.
  std::vector<std::vector<std::string>> want;
  for (const auto& a : kp1)
    for (std::size_t i = 0; i < kp0.size(); ++i)
      for (std::size_t j = 0; j < kp2.size(); ++j)
        for (int k = 0; k < 2; ++k)
          want.push_back({a, kp0[i], kd0[i], kp2[j], kd2[j], std::to_string(k)});
  REQUIRE(sw.total_runs() == 2 * 3 * 2 * 2);
  REQUIRE(sw.runs().size() == want.size());
  CHECK(sw.groups() == std::vector<std::size_t>{0, 1, 3});
  for (std::size_t r = 0; r < want.size(); ++r) {
    INFO("run " << r);
    std::vector<std::string> got = sw.runs()[r].values;
    got.push_back(std::to_string(sw.runs()[r].seed_index));
    CHECK(got == want[r]);
    // The decoded model holds the pair: Kp1 and Kd1 (and Kp3, Kd3) move together.
    const auto c = sw.scenario_of(r).model.controller;
    CHECK(c.kp[1] == std::stod(want[r][0]));
    CHECK(c.kp[0] == std::stod(want[r][1]));
    CHECK(c.kd[0] == std::stod(want[r][2]));
    CHECK(c.kp[2] == std::stod(want[r][3]));
    CHECK(c.kd[2] == std::stod(want[r][4]));
  }
  // One summary column per key, zipped ones too.
  const auto h = sw.header();
  CHECK(std::vector<std::string>(h.begin(), h.begin() + 7) ==
        std::vector<std::string>{"run", "controller.kp.1", "controller.kp.0", "controller.kd.0",
                                 "controller.kp.2", "controller.kd.2", "seed"});
}

TEST_CASE("a sweep file's zip and list values give the runs of the command line's", "[sweep]") {
  TempDir d("file");
  fs::create_directories(d.path);
  const fs::path f = d.path / "study.yaml";
  std::ofstream(f) << "scenario: " << VSERVO_SOURCE_DIR << "/scenarios/traj3.yaml\n"
                   << "set: [simulation.duration=0.05]\n"
                   << "axes:\n"
                   << "  - key: controller.kd\n"
                   << "    values: [[100, 100, 200], [50, 60, 70]]\n"
                   << "  - zip:\n"
                   << "      - key: controller.kp.0\n"
                   << "        values: [1000, 2000, 4000]\n"
                   << "      - key: controller.kp.1\n"
                   << "        range: [500, 1500, 500]\n";
  const vservo::Sweep file(vservo::load_sweep_file(f));
  vservo::SweepSpec cli;
  cli.scenario = std::string(VSERVO_SOURCE_DIR) + "/scenarios/traj3.yaml";
  cli.sets = {"simulation.duration=0.05"};
  cli.axes = {vservo::parse_grid("controller.kd=[100,100,200],[50,60,70]")};
  for (auto& a : vservo::parse_zip("controller.kp.0=1000,2000,4000,controller.kp.1=500,1000,1500"))
    cli.axes.push_back(a);
  const vservo::Sweep line(cli);
  REQUIRE(file.total_runs() == 2 * 3);
  REQUIRE(line.total_runs() == 2 * 3);
  for (std::size_t r = 0; r < 6; ++r) {
    INFO("run " << r);
    const auto a = file.scenario_of(r).model.controller, b = line.scenario_of(r).model.controller;
    CHECK(a.kp == b.kp);
    CHECK(a.kd == b.kd);
  }
  // The list value as the file wrote it, one flow text; run 3 is the second Kd vector with the
  // first pair (the zip group varies fastest).
  CHECK(file.runs()[3].values == std::vector<std::string>{"[50, 60, 70]", "1000", "500"});
  CHECK(file.scenario_of(3).model.controller.kd[2] == 70);

  // Bad entries name the file, the line and the key.
  std::ofstream(f) << "scenario: x.yaml\naxes:\n  - zip:\n      - key: a\n        values: [1]\n    key: b\n";
  CHECK(error_of([&] { vservo::load_sweep_file(f); }) ==
        f.string() + ":3: axes[0]: a zip entry holds only zip: [axes]");
  std::ofstream(f) << "scenario: x.yaml\naxes:\n  - zip:\n      - key: a\n        vals: [1]\n";
  CHECK(error_of([&] { vservo::load_sweep_file(f); }) ==
        f.string() + ":5: axes[0].zip[0].vals: unknown key (valid here: key, values, range, zip)");
}
