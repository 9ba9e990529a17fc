#include "twintag/common/errors.h"

#include <utility>

namespace twintag {

std::string FormatInputError(const InputLocation& location, const std::string& message) {
  std::string out;
  if (!location.file.empty()) {
    out += location.file;
    if (location.line > 0) out += ":" + std::to_string(location.line);
    out += ": ";
  }
  if (!location.field.empty()) out += "field '" + location.field + "': ";
  out += message;
  return out;
}

InputError::InputError(InputLocation location, const std::string& message)
    : std::runtime_error(FormatInputError(location, message)),
      location_(std::move(location)),
      bare_message_(message) {}

}  // namespace twintag
