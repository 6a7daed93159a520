// The schema page documents every key the loader reads and every CSV column written.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/csv_writer.hpp"
#include "io/scenario.hpp"

namespace {

std::string schema_page() {
  std::ifstream in(std::string(VSERVO_SOURCE_DIR) + "/docs/scenario-schema.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Leaf keys of the resolved parameters, as "section.key" or "section.sub.key".
void leaves(const nlohmann::json& j, const std::string& path, std::vector<std::string>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string p = path.empty() ? k : path + "." + k;
    if (v.is_object())
      leaves(v, p, out);
    else
      out.push_back(p);
  }
}

}  // namespace

TEST_CASE("every CSV column is documented in the schema page", "[docs]") {
  const std::string doc = schema_page();
  REQUIRE_FALSE(doc.empty());
  for (const vservo::Column& c : vservo::csv_columns()) {
    std::string name = c.name;
    const bool joint = !name.empty() && name.back() >= '1' && name.back() <= '3' &&
                       name.rfind("I", 0) != 0 && name.rfind("J", 0) != 0;
    std::string want = "`";
    want += joint ? name.substr(0, name.size() - 1) + "1..3" : name;
    want += '`';
    INFO(c.name);
    CHECK(doc.find(want) != std::string::npos);
  }
}

TEST_CASE("every scenario key is documented in the schema page", "[docs]") {
  const std::string doc = schema_page();
  // All three trajectory types, so that every type's keys are read.
  for (const char* type : {"traj1", "traj2", "traj3"}) {
    const vservo::Scenario sc = vservo::scenario_from_text(
        std::string("trajectory: {type: ") + type +
            "}\ninitial: {q: [0, 0, 0]}\nfaults: [{joint: 2}]\n",
        "f.yaml");
    std::vector<std::string> keys;
    leaves(sc.resolved, "", keys);
    for (const std::string& k : keys) {
      // Documented as `leaf` in its section's table, `sub.leaf` (camera keys), or whole.
      const auto dot = k.find('.');
      const std::string in_section = dot == std::string::npos ? k : k.substr(dot + 1);
      const std::string leaf = k.substr(k.rfind('.') + 1);
      INFO(k);
      CHECK((doc.find("`" + in_section + "`") != std::string::npos ||
             doc.find("`" + k + "`") != std::string::npos ||
             doc.find("`" + leaf + "` (") != std::string::npos));
    }
  }
}

namespace {

std::string source_file(const std::string& rel) {
  std::ifstream in(std::string(VSERVO_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The words of `NAME=( ... )` in a bash script, or of "LABEL: `...`" in the README.
std::vector<std::string> words_after(const std::string& text, const std::string& open, char close) {
  const auto at = text.find(open);
  if (at == std::string::npos) return {};
  const auto start = at + open.size();
  std::istringstream is(text.substr(start, text.find(close, start) - start));
  std::vector<std::string> w;
  for (std::string s; is >> s;) w.push_back(s);
  return w;
}

}  // namespace

TEST_CASE("the README lists exactly the packages scripts/setup.sh installs", "[docs]") {
  const std::string setup = source_file("scripts/setup.sh"), readme = source_file("README.md");
  for (const auto& [array, label] : {std::pair{"run_packages=(", "Run packages: `"},
                                     std::pair{"all_packages=(", "Packages added by `--all`: `"}}) {
    INFO(label);
    const auto script = words_after(setup, array, ')');
    CHECK(script.size() >= 5);
    CHECK(words_after(readme, label, '`') == script);
  }
}

TEST_CASE("the docs stand on the repository alone", "[docs]") {
  namespace fs = std::filesystem;
  const fs::path root = VSERVO_SOURCE_DIR;
  std::vector<fs::path> files = {root / "README.md"};
  for (const char* dir : {"docs", "configs", "scenarios", "scripts", "sim", "io", "app", "vision", "test"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir))
      if (e.is_regular_file() && e.path().extension() != ".png" && e.path().filename() != "test_docs.cpp")
        files.push_back(e.path());
  CHECK(files.size() > 50);
  for (const auto& f : files) {
    const std::string text = source_file(fs::relative(f, root).string());
    INFO(f);
    CHECK(text.find("model-notes") == std::string::npos);
    CHECK(text.find("../shared") == std::string::npos);
  }
}
