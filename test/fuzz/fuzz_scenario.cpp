// libFuzzer harness: the input is a scenario YAML text, decoded as `vservo-sim` would decode
// a file without includes (text mode cannot include).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vservo::fuzz::check_contract([&] { return vservo::scenario_from_text(text, "fuzz.yaml", {}); });
  return 0;
}
