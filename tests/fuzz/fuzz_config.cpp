// libFuzzer target: the TOML input path (fuzz_inputs.hpp, config_input).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  return mesopart::fuzz::config_input(text) ? 0 : -1;  // -1: keep it out of the corpus
}
