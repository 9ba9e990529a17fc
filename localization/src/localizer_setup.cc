#include "twintag/localization/localizer_setup.h"

namespace twintag::localization {

std::string LocalizerSetup::Check() const {
  if (grid == nullptr || field == nullptr) return "a localizer needs a map and its distance field";
  if (const std::string why = params.Check(); !why.empty()) return why;
  if (const std::string why = fix.Check(); !why.empty()) return "tag fix: " + why;
  return "";
}

}  // namespace twintag::localization
