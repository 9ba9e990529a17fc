#include "twintag/common/files.h"

#include <filesystem>
#include <system_error>

namespace twintag {

namespace fs = std::filesystem;

bool IsRegularFile(const std::string& path) noexcept {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool IsDirectory(const std::string& path) noexcept {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

bool PathExists(const std::string& path) noexcept {
  std::error_code ec;
  return fs::exists(path, ec);
}

bool IsEmptyDirectory(const std::string& path) noexcept {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::is_empty(path, ec) && !ec;
}

}  // namespace twintag
