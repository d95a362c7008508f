// libFuzzer entry (clang -fsanitize=fuzzer, the fuzz preset): fuzz_<target>, built with
// MIDAAS_FUZZ_TARGET naming one of the targets; see README.md.
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/can_frame_fuzz.hpp"
#include "tests/fuzz/input_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken = midaas::test::MIDAAS_FUZZ_TARGET(data, size);
  if (!broken.empty()) {
    std::fprintf(stderr, "property violated: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
