#pragma once
// "T1,T2,..." options (localize --snapshots at:, report --clouds-at): finite
// seconds, or an InputError naming the option.

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "twintag/common/errors.h"

namespace twintag::apps {

inline std::vector<double> ParseTimeList(const std::string& text, const std::string& option) {
  std::vector<double> times;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    char* end = nullptr;
    const double t = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(t))
      throw InputError({"", 0, option}, "'" + item + "' in '" + text + "' is not a time in seconds");
    times.push_back(t);
  }
  return times;
}

}  // namespace twintag::apps
