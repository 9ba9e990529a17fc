#include "report/chromium.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace twintag::testing {

std::string ChromiumPath() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

std::string DumpDom(const std::string& html_path, const std::string& profile_dir) {
  // The flags keep Chromium off the (closed) network and out of any sandbox
  // the CI container cannot give it.
  const std::string command = ChromiumPath() +
                              " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                              " --disable-background-networking --disable-component-update --disable-sync"
                              " --user-data-dir=" +
                              profile_dir + " --dump-dom 'file://" +
                              std::filesystem::absolute(html_path).string() + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  std::string dom;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) dom.append(buffer.data(), n);
  return dom;
}

}  // namespace twintag::testing
