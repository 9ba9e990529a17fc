#pragma once
// Strict line-by-line CSV reading for the dataset's numeric tables. Every
// error names the file, the 1-based line and the column.

#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "twintag/common/errors.h"

namespace twintag {

enum class NonFinite {
  kReject,       // Only finite numbers.
  kAllowInfNan,  // "inf", "-inf" and "nan" accepted (scan ranges).
};

class CsvReader {
 public:
  // Opens the file and checks that the header equals `expected_header`
  // exactly (after trimming whitespace and a trailing '\r').
  CsvReader(const std::string& path, const std::vector<std::string>& expected_header);

  // Reads the next non-empty line into fields; false at end of file.
  bool Next();
  const std::vector<std::string_view>& fields() const { return fields_; }
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

  double Double(size_t column, NonFinite policy = NonFinite::kReject) const;
  // A finite timestamp that must not be earlier than the previous row's.
  double Timestamp(size_t column);
  std::string String(size_t column) const;
  [[noreturn]] void Fail(size_t column, const std::string& message) const;
  [[noreturn]] void FailLine(const std::string& message) const;

 private:
  std::string path_;
  std::vector<std::string> header_;
  std::ifstream in_;
  std::string line_;
  std::vector<std::string_view> fields_;
  int line_number_ = 0;
  double previous_timestamp_ = -1e300;
};

// Parses a whole token as a double; false if it is not one.
bool ParseDouble(std::string_view token, double* value);

// Reads whitespace-separated rows of finite numbers (TUM trajectories,
// benchmark relations): blank lines and '#' comments are skipped, every row
// must have exactly fields.size() numbers. Calls row(values, line) per row;
// errors name the file, line and field.
void ReadNumberRows(const std::string& path, const std::vector<std::string>& fields,
                    const std::function<void(const std::vector<double>& values, int line)>& row);

// Splits on ',' and trims spaces around each field.
std::vector<std::string_view> SplitCsvLine(std::string_view line);

}  // namespace twintag
