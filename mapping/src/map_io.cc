#include "twintag/mapping/map_io.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/errors.h"
#include "twintag/common/files.h"

namespace twintag::mapping {

namespace fs = std::filesystem;

namespace {

struct PgmImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // Row 0 = top.
};

// Reads one header token, skipping whitespace and '#' comments.
bool NextToken(const std::string& data, size_t* pos, std::string* token) {
  while (*pos < data.size()) {
    const char c = data[*pos];
    if (c == '#') {
      while (*pos < data.size() && data[*pos] != '\n') ++*pos;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++*pos;
    } else {
      break;
    }
  }
  token->clear();
  while (*pos < data.size() && !std::isspace(static_cast<unsigned char>(data[*pos])) && data[*pos] != '#') {
    token->push_back(data[(*pos)++]);
  }
  return !token->empty();
}

int ParseHeaderInt(const std::string& path, const std::string& data, size_t* pos, const char* what) {
  std::string token;
  if (!NextToken(data, pos, &token)) throw InputError({path, 0, what}, "PGM header is truncated");
  for (char c : token) {
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      throw InputError({path, 0, what}, "PGM header: expected a positive integer, got '" + token + "'");
    }
  }
  if (token.size() > 9) throw InputError({path, 0, what}, "PGM header: value too large");
  return std::stoi(token);
}

PgmImage ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot open image");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) {
    throw InputError({path, 0, ""}, "not a PGM image (expected magic P5 or P2); only PGM maps are supported");
  }
  const bool binary = data[1] == '5';
  size_t pos = 2;
  PgmImage image;
  image.width = ParseHeaderInt(path, data, &pos, "width");
  image.height = ParseHeaderInt(path, data, &pos, "height");
  const int maxval = ParseHeaderInt(path, data, &pos, "maxval");
  if (image.width <= 0 || image.height <= 0)
    throw InputError({path, 0, "width"}, "PGM size must be positive");
  if (maxval <= 0 || maxval > 255) {
    throw InputError({path, 0, "maxval"}, "PGM maxval must be 1..255, got " + std::to_string(maxval));
  }
  if (static_cast<long long>(image.width) * image.height > 400LL * 1000 * 1000) {
    throw InputError({path, 0, "width"}, "PGM is implausibly large");
  }
  const size_t count = static_cast<size_t>(image.width) * image.height;
  image.pixels.resize(count);
  if (binary) {
    ++pos;  // Exactly one whitespace byte separates the header from the data.
    if (data.size() - std::min(pos, data.size()) != count) {
      throw InputError({path, 0, ""},
                       "PGM data has " + std::to_string(data.size() - std::min(pos, data.size())) +
                           " bytes but the header says " + std::to_string(image.width) + " x " +
                           std::to_string(image.height) + " = " + std::to_string(count));
    }
    for (size_t i = 0; i < count; ++i) image.pixels[i] = static_cast<uint8_t>(data[pos + i]);
  } else {
    std::string token;
    for (size_t i = 0; i < count; ++i) {
      if (!NextToken(data, &pos, &token)) {
        throw InputError({path, 0, ""}, "PGM data ends after " + std::to_string(i) + " of " +
                                            std::to_string(count) + " pixels");
      }
      char* end = nullptr;
      const long v = std::strtol(token.c_str(), &end, 10);
      if (*end != '\0' || v < 0 || v > maxval)
        throw InputError({path, 0, ""}, "bad PGM pixel '" + token + "'");
      image.pixels[i] = static_cast<uint8_t>(v);
    }
    if (NextToken(data, &pos, &token))
      throw InputError({path, 0, ""}, "PGM has more pixels than its header says");
  }
  if (maxval != 255) {
    for (uint8_t& p : image.pixels) p = static_cast<uint8_t>(std::lround(p * 255.0 / maxval));
  }
  return image;
}

}  // namespace

OccupancyGrid ReadMap(const std::string& yaml_path, MapMetadata* metadata_out) {
  const ConfigNode root = ConfigNode::LoadFile(yaml_path);
  MapMetadata m;
  m.image = root.GetString("image");
  m.resolution_m = root.GetDouble("resolution");
  if (!(m.resolution_m > 0.0)) root.Fail("resolution", "must be positive");
  const std::vector<double> origin = root.GetDoubles("origin", 3);
  m.origin = {origin[0], origin[1], origin[2]};
  const int negate = root.GetInt("negate", 0);
  if (negate != 0 && negate != 1) root.Fail("negate", "must be 0 or 1");
  m.negate = negate == 1;
  m.occupied_thresh = root.GetDouble("occupied_thresh", 0.65);
  m.free_thresh = root.GetDouble("free_thresh", 0.196);
  if (!(m.occupied_thresh > 0.0 && m.occupied_thresh <= 1.0))
    root.Fail("occupied_thresh", "must be in (0, 1]");
  if (!(m.free_thresh >= 0.0 && m.free_thresh < m.occupied_thresh)) {
    root.Fail("free_thresh", "must be in [0, occupied_thresh)");
  }
  const std::string mode = root.GetString("mode", "trinary");
  if (mode == "trinary") {
    m.mode = MapMode::kTrinary;
  } else if (mode == "scale") {
    m.mode = MapMode::kScale;
  } else if (mode == "raw") {
    m.mode = MapMode::kRaw;
  } else {
    root.Fail("mode", "expected trinary, scale or raw, got '" + mode + "'");
  }
  root.CheckAllKeysUsed();

  fs::path image_path(m.image);
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  if (!IsRegularFile(image_path.string()))
    root.Fail("image", "image file '" + image_path.string() + "' does not exist");
  const PgmImage image = ReadPgm(image_path.string());

  OccupancyGrid grid(image.width, image.height, m.resolution_m, m.origin);
  for (int row_in_image = 0; row_in_image < image.height; ++row_in_image) {
    const int row = image.height - 1 - row_in_image;
    for (int col = 0; col < image.width; ++col) {
      const uint8_t v = image.pixels[static_cast<size_t>(row_in_image) * image.width + col];
      int8_t value = kUnknown;
      if (m.mode == MapMode::kRaw) {
        value = v <= 100 ? static_cast<int8_t>(v) : static_cast<int8_t>(kUnknown);
      } else {
        const double p = m.negate ? v / 255.0 : (255.0 - v) / 255.0;
        if (p > m.occupied_thresh) {
          value = kOccupied;
        } else if (p < m.free_thresh) {
          value = kFree;
        } else if (m.mode == MapMode::kScale) {
          value = static_cast<int8_t>(
              std::lround(99.0 * (p - m.free_thresh) / (m.occupied_thresh - m.free_thresh)));
        }
      }
      grid.set(col, row, value);
    }
  }
  if (metadata_out) *metadata_out = m;
  return grid;
}

void WriteMap(const std::string& yaml_path, const OccupancyGrid& grid) {
  const fs::path yaml(yaml_path);
  if (yaml.extension() != ".yaml") throw JobError("map path must end in .yaml: " + yaml_path);
  const fs::path pgm = fs::path(yaml).replace_extension(".pgm");

  AtomicFile image(pgm.string(), std::ios::binary);
  image.stream() << "P5\n# twintag occupancy grid\n" << grid.width() << " " << grid.height() << "\n255\n";
  std::vector<char> row_bytes(grid.width());
  for (int row = grid.height() - 1; row >= 0; --row) {
    for (int col = 0; col < grid.width(); ++col) {
      const int8_t v = grid.at(col, row);
      row_bytes[col] = static_cast<char>(v < 0 ? 205 : (v > 50 ? 0 : 254));
    }
    image.stream().write(row_bytes.data(), static_cast<std::streamsize>(row_bytes.size()));
  }

  std::ostringstream out;
  out.precision(10);
  out << "image: " << pgm.filename().string() << "\n"
      << "mode: trinary\n"
      << "resolution: " << grid.resolution() << "\n"
      << "origin: [" << grid.origin().x << ", " << grid.origin().y << ", " << grid.origin().yaw << "]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n";
  AtomicFile description(yaml.string());
  description.stream() << out.str();
  // The image first, so a reader never sees a YAML whose PGM is missing.
  image.Commit();
  description.Commit();
}

void WriteOdometryCalibration(const std::string& path, const OdometryCalibration& calibration) {
  char text[1024];
  int n =
      std::snprintf(text, sizeof(text),
                    "# The odometry's distance scale the map builder learnt from the scans: multiply the\n"
                    "# odometry's translation by it (twintag localize and the node start from it).\n"
                    "format: twintag-odometry\nversion: 1\ndistance_scale: %.6f\ncalibrated_travel_m: %.1f\n",
                    calibration.distance_scale, calibration.calibrated_travel_m);
  const OdometryNoise& noise = calibration.noise;
  if (noise.known()) {
    std::snprintf(text + n, sizeof(text) - n,
                  "# Its noise once scaled, standard deviations over 1 m driven or 1 rad turned (random\n"
                  "# walks), fitted on %d segments of the drive: what the localizer grows a pose the\n"
                  "# scans cannot fix by.\n"
                  "noise: {along_per_sqrt_m: %.6f, lateral_per_sqrt_m: %.6f, yaw_per_sqrt_m: %.6f, "
                  "yaw_per_sqrt_rad: %.6f, segments: %d}\n",
                  noise.segments, noise.along_per_sqrt_m, noise.lateral_per_sqrt_m, noise.yaw_per_sqrt_m,
                  noise.yaw_per_sqrt_rad, noise.segments);
  }
  WriteStringAtomically(path, text);
}

OdometryCalibration ReadOdometryCalibration(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  if (root.GetString("format") != "twintag-odometry") root.Fail("format", "must be twintag-odometry");
  if (root.GetInt("version") != 1) root.Fail("version", "must be 1");
  OdometryCalibration c;
  c.distance_scale = root.GetDouble("distance_scale");
  if (!(c.distance_scale >= 0.9 && c.distance_scale <= 1.1))
    root.Fail("distance_scale", "must be in [0.9, 1.1]");
  c.calibrated_travel_m = root.GetDouble("calibrated_travel_m", 0.0);
  if (!(c.calibrated_travel_m >= 0.0)) root.Fail("calibrated_travel_m", "must be >= 0");
  if (root.Has("noise")) {
    const ConfigNode n = root.Child("noise");
    OdometryNoise& noise = c.noise;
    const auto sigma = [&](const char* key) {
      const double v = n.GetDouble(key);
      if (!(v >= 0.0 && v < 1.0)) n.Fail(key, "must be in [0, 1)");
      return v;
    };
    noise.along_per_sqrt_m = sigma("along_per_sqrt_m");
    if (!(noise.along_per_sqrt_m > 0.0)) n.Fail("along_per_sqrt_m", "must be > 0");
    noise.lateral_per_sqrt_m = sigma("lateral_per_sqrt_m");
    noise.yaw_per_sqrt_m = sigma("yaw_per_sqrt_m");
    noise.yaw_per_sqrt_rad = sigma("yaw_per_sqrt_rad");
    noise.segments = n.GetInt("segments", 0);
    n.CheckAllKeysUsed();
  }
  root.CheckAllKeysUsed();
  return c;
}

}  // namespace twintag::mapping
