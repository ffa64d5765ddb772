// libFuzzer target: the extxyz reader (fuzz_inputs.hpp, extxyz_input).
#include <cstddef>
#include <cstdint>

#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mesopart::fuzz::extxyz_input(data, size);
  return 0;
}
