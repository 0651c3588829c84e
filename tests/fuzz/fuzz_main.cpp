// libFuzzer's entry points for one harness, chosen at build time (CONTACTFUSION_FUZZ_TARGET).
#include <cstdio>
#include <cstdlib>

#include "fuzz/harnesses.hpp"

namespace {
const contactfusion::fuzz::Harness* harness = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  harness = contactfusion::fuzz::FindHarness(CONTACTFUSION_FUZZ_TARGET);
  if (harness == nullptr) {
    std::fprintf(stderr, "fuzz: no harness named %s\n", CONTACTFUSION_FUZZ_TARGET);
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return harness->run(data, size); }
