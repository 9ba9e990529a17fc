#include "twintag/common/image_times.h"

#include <filesystem>
#include <fstream>
#include <vector>

#include "twintag/common/csv.h"
#include "twintag/common/errors.h"

namespace twintag {

namespace {

std::string Stem(std::string_view name) { return std::filesystem::path(std::string(name)).stem().string(); }

}  // namespace

std::map<std::string, double> ReadImageTimes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot open file");
  std::map<std::string, double> times;
  std::string line;
  int number = 0;
  double seconds_per_unit = 0.0;  // Set by the header.
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string_view> fields = SplitCsvLine(line);
    if (seconds_per_unit == 0.0) {
      if (!fields[0].empty() && fields[0].front() == '#') fields[0].remove_prefix(1);
      if (fields.size() == 2 && fields[0] == "t" && fields[1] == "file") {
        seconds_per_unit = 1.0;
      } else if (fields.size() == 2 && fields[0].rfind("timestamp", 0) == 0 && fields[1] == "filename") {
        seconds_per_unit = 1e-9;
      } else {
        throw InputError({path, number, ""},
                         "unknown header: expected 't,file' (a twintag images.csv, seconds) or "
                         "'#timestamp [ns],filename' (EuRoC / Kalibr, nanoseconds)");
      }
      continue;
    }
    if (fields.size() != 2) {
      throw InputError({path, number, ""}, "expected 2 fields, found " + std::to_string(fields.size()));
    }
    double t = 0.0;
    if (!ParseDouble(fields[0], &t)) throw InputError({path, number, "time"}, "not a number");
    const std::string stem = Stem(fields[1]);
    if (stem.empty()) throw InputError({path, number, "file"}, "empty file name");
    if (!times.emplace(stem, t * seconds_per_unit).second) {
      throw InputError({path, number, "file"}, "'" + stem + "' is listed twice");
    }
  }
  if (seconds_per_unit == 0.0) throw InputError({path, 0, ""}, "empty file");
  return times;
}

double ImageTime(const std::map<std::string, double>& times, const std::string& times_path,
                 const std::string& image) {
  const auto it = times.find(Stem(image));
  if (it == times.end()) {
    throw InputError({image, 0, ""}, "the image is not listed in " + times_path +
                                         " (matched by name, "
                                         "without folder and extension)");
  }
  return it->second;
}

double TimeFromImageName(const std::string& image) {
  const std::string stem = Stem(image);
  constexpr size_t kMinDigits = 10;
  if (stem.size() < kMinDigits || stem.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError({image, 0, ""},
                     "the image's name is not its time stamp in nanoseconds (EuRoC/Kalibr layout: "
                     "<timestamp_ns>.jpg; or give an index with --image-times)");
  }
  return std::stod(stem) * 1e-9;
}

std::vector<double> ImageTimesOf(const std::vector<std::string>& images, const std::string& times_path) {
  std::vector<double> times;
  times.reserve(images.size());
  if (times_path.empty()) {
    for (const std::string& image : images) times.push_back(TimeFromImageName(image));
    return times;
  }
  const std::map<std::string, double> listed = ReadImageTimes(times_path);
  for (const std::string& image : images) times.push_back(ImageTime(listed, times_path, image));
  return times;
}

}  // namespace twintag
