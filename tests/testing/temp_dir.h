#pragma once
// A fresh temporary folder per test, removed afterwards; and the locations
// of the source tree, the built binary and the shared real data.

#include <string>

namespace twintag::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Writes `contents` to `path` (test fixtures; not atomic on purpose).
void WriteText(const std::string& path, const std::string& contents);
std::string ReadText(const std::string& path);

// A shell command's exit status and its stdout and stderr together.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult RunCommand(const std::string& command);

// Locations baked in by CMake; the environment variables TWINTAG_SOURCE_DIR,
// TWINTAG_BINARY and TWINTAG_SHARED_DATA override them.
std::string SourceDir();
std::string TwintagBinary();
// ../shared/data beside the checkout, or empty if it is absent.
std::string SharedDataDir();

}  // namespace twintag::testing
