// libFuzzer target: the checkpoint reader (fuzz_inputs.hpp, checkpoint_input), loading into
// simulations built from tests/fuzz/inputs.
#include <cstddef>
#include <cstdint>

#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mesopart::fuzz::checkpoint_input(data, size, MESOPART_FUZZ_INPUTS);
  return 0;
}
