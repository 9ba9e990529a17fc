#pragma once
// Error policy: InputError for bad files and user input (exit 2), JobError for
// a job that could not do its work on valid input (exit 1); assert for bugs.

#include <stdexcept>
#include <string>

namespace twintag {

// Where in an input the problem is. Any part may be empty / zero.
struct InputLocation {
  std::string file;   // Path as given by the user.
  int line = 0;       // 1-based; 0 = whole file.
  std::string field;  // YAML key path ("laser.beams") or CSV column ("r17").
};

class InputError : public std::runtime_error {
 public:
  InputError(InputLocation location, const std::string& message);
  const InputLocation& location() const { return location_; }
  const std::string& bare_message() const { return bare_message_; }

 private:
  InputLocation location_;
  std::string bare_message_;
};

class JobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line: field 'f': message", omitting the parts that are unknown.
std::string FormatInputError(const InputLocation& location, const std::string& message);

}  // namespace twintag
