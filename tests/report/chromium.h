#pragma once
// Headless Chromium (Debian's `chromium`) for the report tests: loads a local
// page and returns the DOM after its load event.

#include <string>

namespace twintag::testing {

// Empty when chromium is not installed.
std::string ChromiumPath();
// The serialized DOM of file://path after load; empty on failure.
std::string DumpDom(const std::string& html_path, const std::string& profile_dir);

}  // namespace twintag::testing
