// The trace's outputs: output.columns' selection, the CSV encoded off the step loop (same bytes
// whatever the threads), write errors from a worker, the sidecar's column list.

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/sidecar.hpp"
#include "io/trace_writer.hpp"
#include "sim/simulation.hpp"
#include "support.hpp"

namespace {

using vservo::Column;
namespace fs = std::filesystem;

std::vector<std::string> names_of(const std::vector<Column>& cols) {
  std::vector<std::string> n;
  for (const Column& c : cols) n.push_back(c.name);
  return n;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every logged row's values through the columns' getters, as the engine hands them out.
std::vector<double> values_of(const vservo::Scenario& sc, const std::vector<Column>& cols) {
  std::vector<double> v;
  vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) {
    for (const Column& c : cols) v.push_back(c.get(s, c.joint));
  });
  return v;
}

std::string written(const vservo::Scenario& sc, const fs::path& path, int threads) {
  vservo::TraceWriter w(path.string(), vservo::trace_columns(sc), threads);
  vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) { w.row(s); });
  w.commit();
  return read(path);
}

}  // namespace

TEST_CASE("output.columns picks columns by name, joint stem, group and pattern", "[output]") {
  const vservo::Model m = vservo::test::model_of("traj3.yaml");
  const std::vector<Column> all = vservo::csv_columns(m);
  using V = std::vector<std::string>;
  CHECK(names_of(vservo::select_columns(all, {})) == names_of(all));
  CHECK(names_of(vservo::select_columns(all, {"errors"})) ==
        V{"t", "e1", "e2", "e3", "edot1", "edot2", "edot3", "e_true1", "e_true2", "e_true3"});
  CHECK(names_of(vservo::select_columns(all, {"q", "e"})) == V{"t", "q1", "q2", "q3", "e1", "e2", "e3"});
  // `t` first and once; each column once, in the order asked.
  CHECK(names_of(vservo::select_columns(all, {"e3", "t", "e3", "q1"})) == V{"t", "e3", "q1"});
  CHECK(names_of(vservo::select_columns(all, {"q_des?"})) == V{"t", "q_des1", "q_des2", "q_des3"});
  CHECK(names_of(vservo::select_columns(all, {"q_des*"})) ==
        V{"t", "q_des1", "q_des2", "q_des3", "q_des_img1", "q_des_img2", "q_des_img3"});
  CHECK(names_of(vservo::select_columns(all, {"?_des"})) == V{"t", "K_des", "x_des", "y_des", "z_des"});
  CHECK(names_of(vservo::select_columns(all, {"torques"})) ==
        V{"t", "tau1", "tau2", "tau3", "tau_dist1", "tau_dist2", "tau_dist3", "sat1", "sat2", "sat3"});
  std::size_t bad = 99;
  CHECK(vservo::select_columns(all, {"q", "nope", "e"}, &bad).empty());
  CHECK(bad == 1);
  // The groups cover the default trace's every column, for every kind of run; `all` is the whole set.
  for (const char* name : {"traj3.yaml", "puma560_cartesian.yaml", "free_camera.yaml", "puma_lines.yaml",
                           "vs/ibvs_4points.yaml", "hager/point_to_point.yaml", "koch/grasp.yaml"}) {
    INFO(name);
    const std::vector<Column> cols = vservo::csv_columns(vservo::test::model_of(name));
    std::size_t covered = 0;
    for (const std::string& g : vservo::column_groups())
      if (g != "all") covered += vservo::select_columns(cols, {g}).size() - (g == "state" ? 0 : 1);
    CHECK(covered == vservo::select_columns(cols, {}).size());
    CHECK(vservo::select_columns(cols, {"all"}).size() == cols.size());
  }
}

// The default trace drops only columns that hold nothing for the run: each column of `all` that
// is not in it keeps one value every row, or is its documented function of kept columns and
// constant ones (e_true = q_des - q, residual = |q_sens - q_img|); the thesis' default is the
// whole set.
TEST_CASE("the default trace holds the columns the run produces", "[output]") {
  using V = std::vector<std::string>;
  for (const char* name : {"traj3.yaml", "fig6_4_2_detected.yaml", "puma_lines.yaml"}) {
    INFO(name);
    const std::vector<Column> cols = vservo::csv_columns(vservo::test::model_of(name));
    CHECK(names_of(vservo::select_columns(cols, {})) == names_of(cols));
  }
  for (const char* name : {"vs/ibvs_4points.yaml", "vs/puma_ibvs_4points.yaml", "hager/point_to_point.yaml",
                           "koch/grasp.yaml", "free_camera.yaml", "puma560_joints.yaml"}) {
    INFO(name);
    const vservo::Scenario sc = vservo::test::shipped(name, {"simulation.duration=0.5", "output.columns=all"});
    const std::vector<Column> all = vservo::csv_columns(sc.model);
    const V kept = names_of(vservo::select_columns(all, {}));
    std::vector<std::vector<double>> rows;
    vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) {
      std::vector<double> r;
      for (const Column& c : all) r.push_back(c.get(s, c.joint));
      rows.push_back(std::move(r));
    });
    REQUIRE(rows.size() > 2);
    const auto index = [&](const std::string& n) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const Column& c) { return c.name == n; });
      REQUIRE(it != all.end());
      return static_cast<std::size_t>(it - all.begin());
    };
    const auto constant = [&](std::size_t c) {
      return std::all_of(rows.begin(), rows.end(), [&](const std::vector<double>& r) {
        return std::bit_cast<std::uint64_t>(r[c]) == std::bit_cast<std::uint64_t>(rows[0][c]);
      });
    };
    std::size_t dropped = 0;
    for (std::size_t c = 0; c < all.size(); ++c) {
      if (std::find(kept.begin(), kept.end(), all[c].name) != kept.end()) continue;
      ++dropped;
      const std::string& n = all[c].name;
      INFO(n);
      const std::string joint = std::to_string(all[c].joint + 1);
      if (n.rfind("e_true", 0) == 0 || n.rfind("residual", 0) == 0) {
        const bool e_true = n[0] == 'e';
        const std::size_t a = index(e_true ? "q_des" + joint : "q_sens" + joint);
        const std::size_t b = index(e_true ? "q" + joint : "q_img" + joint);
        CHECK(constant(e_true ? a : b));
        for (const auto& r : rows) CHECK(r[c] == (e_true ? r[a] - r[b] : std::abs(r[a] - r[b])));
        continue;
      }
      CHECK(constant(c));
    }
    CHECK(dropped > 0);
  }
  // The free camera's IBVS: no torque, saturation, fault or joint-error column; its goal in pixels.
  const V ibvs = names_of(vservo::trace_columns(vservo::test::shipped("vs/ibvs_4points.yaml")));
  for (const char* gone : {"tau1", "tau_dist1", "sat1", "qdd1", "fault1", "src1", "e1", "edot1", "e_true1",
                           "q_des1", "qd_des1", "q_img1", "q_des_img1", "residual1"})
    CHECK(std::find(ibvs.begin(), ibvs.end(), gone) == ibvs.end());
  for (const char* there : {"q1", "qd1", "q_sens1", "cam_p1_u", "cam_p1_u_des", "e_norm", "v_x"})
    CHECK(std::find(ibvs.begin(), ibvs.end(), there) != ibvs.end());
}

TEST_CASE("output.columns is checked against the run's columns when the scenario loads", "[output][loader]") {
  const std::string err = vservo::test::error_of("output:\n  columns: [t, q, nope]\n");
  CHECK(err.rfind("fixture.yaml:2: output.columns[2]: 'nope' is no column, joint stem or group", 0) == 0);
  CHECK(vservo::test::error_of("output: {columns: {a: 1}}\n").rfind("fixture.yaml:1: output.columns: expected a list", 0) == 0);
  // A listed camera's columns exist only where the scenario lists it.
  CHECK(vservo::test::error_of("output: {columns: [cam_*]}\n").find("'cam_*' is no column") != std::string::npos);
  // One comma-separated text, as --set gives it.
  const vservo::Scenario sc = vservo::test::shipped("traj3.yaml", {"output.columns=q, e"});
  CHECK(names_of(vservo::trace_columns(sc)) ==
        std::vector<std::string>{"t", "q1", "q2", "q3", "e1", "e2", "e3"});
  CHECK(sc.resolved["output"]["columns"] == nlohmann::json::array({"q", "e"}));
  // Re-read from the resolved scenario, the selection stays.
  const vservo::Scenario again = vservo::scenario_from_text(vservo::resolved_yaml(sc), "again.yaml");
  CHECK(names_of(vservo::trace_columns(again)) == names_of(vservo::trace_columns(sc)));
}

TEST_CASE("the CSV's bytes do not depend on the encoding threads and read back to the engine's doubles",
          "[output]") {
  vservo::test::TempDir dir;
  // 3000 rows (0.3 s at 0.1 ms) of 72 columns: several blocks, the last one partial.
  const vservo::Scenario sc = vservo::test::shipped("traj3.yaml", {"simulation.duration=0.3", "output.log_every=1"});
  const std::string one = written(sc, dir.path / "t0.csv", 0);
  CHECK(written(sc, dir.path / "t1.csv", 1) == one);
  CHECK(written(sc, dir.path / "t3.csv", 3) == one);
  // Parsed by the C library, each number is the double the engine held.
  const std::vector<Column> cols = vservo::trace_columns(sc);
  const std::vector<double> want = values_of(sc, cols);
  std::istringstream in(one);
  std::string line;
  std::getline(in, line);
  CHECK(line + "\n" == vservo::csv_header(cols));
  std::size_t k = 0, mismatches = 0;
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    for (std::size_t c = 0; c < cols.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (k >= want.size() || std::memcmp(&v, &want[k], sizeof v) != 0) ++mismatches;
      ++k;
      p = *end ? end + 1 : end;
    }
  }
  CHECK(k == want.size());
  CHECK(k == 3000 * cols.size());
  CHECK(mismatches == 0);
}

TEST_CASE("a repeated value's text is the one formatting it again gives", "[output]") {
  // Signed zeros, repeats, whole numbers and fractions in two columns.
  const std::vector<double> v = {0.0, 0.1, -0.0, 0.1, -0.0, 2.0, 0.0, 2.0, 1e-300, -1.5, 1e-300, -1.5};
  std::string got(vservo::csv_rows_bound(6, 2), '?'), want;
  got.resize(vservo::csv_rows(v.data(), 6, 2, got.data()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    vservo::append_number(want, v[i]);
    want += i % 2 ? '\n' : ',';
  }
  CHECK(got == want);
  CHECK(got.substr(0, 13) == "0,0.1\n-0,0.1\n");
}

TEST_CASE("a selected trace holds the selected columns of the full one", "[output]") {
  vservo::test::TempDir dir;
  const std::vector<std::string> sets = {"simulation.duration=0.2"};
  auto few_sets = sets;
  few_sets.push_back("output.columns=[e_true, t, sat2]");
  const vservo::Scenario full = vservo::test::shipped("traj3.yaml", sets);
  const vservo::Scenario few = vservo::test::shipped("traj3.yaml", few_sets);
  const std::vector<Column> all = vservo::trace_columns(full), some = vservo::trace_columns(few);
  REQUIRE(names_of(some) == std::vector<std::string>{"t", "e_true1", "e_true2", "e_true3", "sat2"});
  const std::vector<double> a = values_of(full, all), b = values_of(few, some);
  REQUIRE(a.size() / all.size() == b.size() / some.size());
  std::size_t differ = 0;
  for (std::size_t r = 0; r < b.size() / some.size(); ++r)
    for (std::size_t j = 0; j < some.size(); ++j) {
      std::size_t i = 0;
      while (all[i].name != some[j].name) ++i;
      differ += a[r * all.size() + i] != b[r * some.size() + j];
    }
  CHECK(differ == 0);
  // The sidecar lists what the file holds.
  const fs::path csv = dir.path / "few.csv";
  vservo::TraceWriter w(csv.string(), some);
  const vservo::RunResult r = vservo::run(few.model, few.output.log_every, [&](const vservo::State& s) { w.row(s); });
  vservo::publish_run(w, vservo::sidecar_json(few, r, csv.string(), w.rows()));
  const nlohmann::json side = nlohmann::json::parse(read(dir.path / "few.json"));
  std::vector<std::string> listed;
  for (const auto& c : side["columns"]) listed.push_back(c["name"]);
  CHECK(listed == names_of(some));
  CHECK(read(csv).substr(0, 26) == "t,e_true1,e_true2,e_true3,");
}

TEST_CASE("a write that fails on an encoding thread fails the run's writer", "[output]") {
  const vservo::Scenario sc = vservo::test::shipped("traj3.yaml", {"simulation.duration=0.2", "output.log_every=1"});
  const int fd = ::open("/dev/full", O_WRONLY);
  REQUIRE(fd >= 0);
  bool failed = false;
  try {
    vservo::TraceWriter w(fd, vservo::trace_columns(sc), 1);
    vservo::run(sc.model, 1, [&](const vservo::State& s) { w.row(s); });
    w.finish();
  } catch (const vservo::OutputError& e) {
    failed = std::string(e.what()) == "standard output: no space left on device";
  }
  ::close(fd);
  CHECK(failed);
}
