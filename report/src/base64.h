#pragma once
// Data URIs for the self-contained HTML report.

#include <string>
#include <vector>

namespace twintag::report {

std::string Base64(const std::vector<unsigned char>& bytes);

}  // namespace twintag::report
