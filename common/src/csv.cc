#include "twintag/common/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace twintag {

namespace {
std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

std::vector<std::string_view> SplitCsvLine(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(Trim(line.substr(start)));
      return out;
    }
    out.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool ParseDouble(std::string_view token, double* value) {
  if (token.empty() || token.size() > 64) return false;
  char buffer[65];
  token.copy(buffer, token.size());
  buffer[token.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(buffer, &end);
  if (end != buffer + token.size()) return false;
  // Reject hex floats and other strtod extensions that are not CSV numbers.
  for (char c : token) {
    if (c == 'x' || c == 'X' || c == 'p' || c == 'P') return false;
  }
  // Overflow ("1e400") is not a way to write inf; underflow rounds to ~0.
  if (errno == ERANGE && std::isinf(parsed)) return false;
  *value = parsed;
  return true;
}

void ReadNumberRows(const std::string& path, const std::vector<std::string>& fields,
                    const std::function<void(const std::vector<double>&, int)>& row) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot open file");
  std::string expected;
  for (const std::string& f : fields) expected += (expected.empty() ? "" : " ") + f;
  std::string line;
  std::vector<double> values(fields.size());
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream tokens(line);
    size_t count = 0;
    for (std::string token; tokens >> token; ++count) {
      if (count >= fields.size()) continue;
      if (!ParseDouble(token, &values[count]) || !std::isfinite(values[count])) {
        throw InputError({path, line_number, fields[count]}, "expected a finite number, got '" + token + "'");
      }
    }
    if (count != fields.size()) {
      throw InputError({path, line_number, ""}, "expected " + std::to_string(fields.size()) + " values '" +
                                                    expected + "', got " + std::to_string(count));
    }
    row(values, line_number);
  }
}

CsvReader::CsvReader(const std::string& path, const std::vector<std::string>& expected_header)
    : path_(path), header_(expected_header), in_(path) {
  if (!in_) throw InputError({path, 0, ""}, "cannot open file");
  std::string header_line;
  if (!std::getline(in_, header_line)) throw InputError({path, 1, ""}, "file is empty, expected a header");
  line_number_ = 1;
  const std::vector<std::string_view> got = SplitCsvLine(header_line);
  bool same = got.size() == expected_header.size();
  for (size_t i = 0; same && i < got.size(); ++i) same = got[i] == expected_header[i];
  if (!same) {
    std::string expected;
    for (size_t i = 0; i < expected_header.size() && i < 4; ++i) {
      expected += (i ? "," : "") + expected_header[i];
    }
    if (expected_header.size() > 4) expected += ",...," + expected_header.back();
    throw InputError({path, 1, ""}, "wrong header: expected '" + expected + "' (" +
                                        std::to_string(expected_header.size()) + " columns), got " +
                                        std::to_string(got.size()) + " columns");
  }
}

bool CsvReader::Next() {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (Trim(line_).empty()) continue;
    fields_ = SplitCsvLine(line_);
    if (fields_.size() != header_.size()) {
      FailLine("expected " + std::to_string(header_.size()) + " columns, got " +
               std::to_string(fields_.size()));
    }
    return true;
  }
  if (in_.bad()) FailLine("read error");
  return false;
}

double CsvReader::Double(size_t column, NonFinite policy) const {
  double value = 0.0;
  const std::string_view token = fields_.at(column);
  if (!ParseDouble(token, &value)) Fail(column, "expected a number, got '" + std::string(token) + "'");
  if (policy == NonFinite::kReject && !std::isfinite(value)) {
    Fail(column, "expected a finite number, got '" + std::string(token) + "'");
  }
  return value;
}

double CsvReader::Timestamp(size_t column) {
  const double t = Double(column);
  if (t < previous_timestamp_) Fail(column, "timestamp goes backwards");
  previous_timestamp_ = t;
  return t;
}

std::string CsvReader::String(size_t column) const { return std::string(fields_.at(column)); }

void CsvReader::Fail(size_t column, const std::string& message) const {
  throw InputError({path_, line_number_, column < header_.size() ? header_[column] : ""}, message);
}

void CsvReader::FailLine(const std::string& message) const {
  throw InputError({path_, line_number_, ""}, message);
}

}  // namespace twintag
