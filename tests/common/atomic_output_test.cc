#include "twintag/common/atomic_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

TEST(AtomicFile, NothingAppearsUntilCommit) {
  TempDir dir;
  {
    AtomicFile file(dir / "out.txt");
    file.stream() << "partial";
    EXPECT_FALSE(fs::exists(dir / "out.txt"));
  }  // Destroyed without Commit: nothing left behind.
  EXPECT_FALSE(fs::exists(dir / "out.txt"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
  WriteStringAtomically(dir / "out.txt", "whole");
  EXPECT_EQ(ReadText(dir / "out.txt"), "whole");
}

TEST(AtomicDirectory, FailedJobLeavesNoFolder) {
  TempDir dir;
  try {
    AtomicDirectory out(dir / "dataset", /*replace_existing=*/false);
    WriteText(out.staging_path() + "/a.txt", "x");
    throw std::runtime_error("job failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(AtomicDirectory, RefusesToClobberUnlessAsked) {
  TempDir dir;
  fs::create_directories(dir / "dataset");
  WriteText(dir / "dataset/old.txt", "old");
  EXPECT_THROW(AtomicDirectory(dir / "dataset", false), InputError);
  AtomicDirectory out(dir / "dataset", /*replace_existing=*/true);
  WriteText(out.staging_path() + "/new.txt", "new");
  out.Commit();
  EXPECT_TRUE(fs::exists(dir / "dataset/new.txt"));
  EXPECT_FALSE(fs::exists(dir / "dataset/old.txt"));
}

}  // namespace
}  // namespace twintag
