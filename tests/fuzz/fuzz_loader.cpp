// libFuzzer target for one loader, chosen at compile time by PBTUNE_FUZZ_TARGET (a name of
// fuzz_common.hpp's kTargets). Built by CMake with -DPBTUNE_BUILD_FUZZERS=ON (clang).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pbtune::fuzz::RunOne(PBTUNE_FUZZ_TARGET, std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
