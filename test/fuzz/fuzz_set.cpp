// libFuzzer harness: the input is a list of `--set key.path=value` assignments, one a line,
// applied as the CLI does to the tree of a shipped scenario, then decoded.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_contract.hpp"

namespace {
constexpr int kMaxAssignments = 16;  // keeps the work per input bounded

const vservo::cfg::Node& base_tree() {
  static const vservo::cfg::Node tree =
      vservo::cfg::load_file(VSERVO_SOURCE_DIR "/scenarios/traj3.yaml");
  return tree;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const vservo::cfg::Node& base = base_tree();  // outside the contract: a broken file is not fuzz
  vservo::fuzz::check_contract([&] {
    vservo::cfg::Node tree = base;
    std::size_t start = 0;
    // Every line is one assignment; a final newline does not start another.
    for (int n = 0; n < kMaxAssignments && start < input.size(); ++n) {
      const std::size_t end = std::min(input.find('\n', start), input.size());
      vservo::cfg::apply_override(tree, std::string(input.substr(start, end - start)));
      start = end + 1;
    }
    return vservo::decode_scenario(tree, "fuzz");
  });
  return 0;
}
