#pragma once
// The loader's error contract, checked by both harnesses: bad input throws cfg::ConfigError
// with a non-empty one-line message; any other exception escaping is a bug. A decoded
// scenario is checked lightly, never run (a valid scenario may ask for hours of work).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>
#include <typeinfo>

#include "io/config_tree.hpp"
#include "io/scenario.hpp"
#include "sim/simulation.hpp"

namespace vservo::fuzz {

[[noreturn]] inline void bug(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz: %s: [%.*s]\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

inline void check_decoded(const Scenario& sc) {
  if (vservo::step_count(sc.model) <= 0) bug("decoded scenario has no steps", sc.model.name);
}

// Runs `decode` (which returns a Scenario) under the contract.
template <class F>
void check_contract(F&& decode) {
  try {
    check_decoded(decode());
  } catch (const cfg::ConfigError& e) {
    const std::string_view msg = e.what();
    if (msg.empty()) bug("ConfigError with an empty message", msg);
    if (msg.find('\n') != std::string_view::npos)
      bug("ConfigError message is not one line", msg);
  } catch (const std::exception& e) {
    bug(typeid(e).name(), e.what());
  } catch (...) {
    bug("non-standard exception", "");
  }
}

}  // namespace vservo::fuzz
