// Replays every saved fuzzer input (crashes found and fixed, and hand-made
// nasty cases) through its target in the normal test suite.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz/fuzz_targets.h"
#include "testing/temp_dir.h"

namespace twintag::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EverySavedInputIsHandled) {
  const fs::path root = fs::path(twintag::testing::SourceDir()) / "tests/fuzz/regressions";
  int replayed = 0;
  for (const NamedTarget& target : AllTargets()) {
    const fs::path dir = root / target.name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW(target.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace twintag::fuzz
