#pragma once
// What several test files share: the shipped scenarios, and the message of a bad input.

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

}  // namespace vservo::test
