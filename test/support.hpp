#pragma once
// What several test files share: the shipped scenarios, and the message of a bad input.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/scenario.hpp"

namespace vservo::test {

// A scenario of scenarios/ with overrides, as `vservo-sim run scenarios/NAME --set ...` reads it.
inline Scenario shipped(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/" + name, sets);
}

inline Model model_of(const std::string& name, const std::vector<std::string>& sets = {}) {
  return shipped(name, sets).model;
}

// The message of the ConfigError that loading `yaml` (named fixture.yaml) throws; "" if none.
inline std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    scenario_from_text(yaml, "fixture.yaml", sets);
  } catch (const cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

// A scratch folder, removed with everything in it.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("vservo-test-" + std::to_string(::getpid()) + "-" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

}  // namespace vservo::test
