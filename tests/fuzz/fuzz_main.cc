// libFuzzer entry point; the target is chosen at compile time by
// TWINTAG_FUZZ_TARGET (one binary per parser).
#include <cstdint>
#include <cstdlib>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const twintag::fuzz::FuzzTarget target = twintag::fuzz::FindTarget(TWINTAG_FUZZ_TARGET);
  if (!target) std::abort();
  target(data, size);
  return 0;
}
