#pragma once
// Non-throwing file queries for user-supplied paths: a name that is too long
// or unreadable must become an InputError at the call site, not a
// std::filesystem_error escaping it (found by fuzzing images.csv).

#include <string>

namespace twintag {

bool IsRegularFile(const std::string& path) noexcept;
bool IsDirectory(const std::string& path) noexcept;
bool PathExists(const std::string& path) noexcept;
bool IsEmptyDirectory(const std::string& path) noexcept;

}  // namespace twintag
