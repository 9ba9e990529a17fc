#include "twintag/report/run_folder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "twintag/common/csv.h"
#include "twintag/common/errors.h"

namespace twintag::report {

namespace fs = std::filesystem;

namespace {

std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

void ReadSummary(const std::string& path, RunFolder* run) {
  std::ifstream in(path);
  if (!in)
    throw InputError({path, 0, ""}, "cannot read the run summary (is this a twintag localize run folder?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    if (j.value("format", "") != "twintag-run") throw InputError({path, 0, "format"}, "not twintag-run");
    if (j.value("version", 0) != 1) throw InputError({path, 0, "version"}, "only version 1 is known");
    run->dataset_dir = j.value("dataset", "");
    run->map_yaml = j.value("map", "");
    run->tagdb_path = j.value("tagdb", "");
    if (j.contains("map_from_truth")) {
      const auto& m = j["map_from_truth"];
      run->map_from_truth = Pose2(m.at(0).get<double>(), m.at(1).get<double>(), m.at(2).get<double>());
    }
    RunFigures& f = run->figures;
    f.init = j.value("init", "");
    f.scans = j.value("scans", 0);
    f.updates = j.value("updates", 0);
    f.images = j.value("images", 0);
    f.detections = j.value("detections", 0);
    f.fixes_ok = j.at("tag_fixes").value("ok", 0);
    f.initializations = j.value("initializations", 0);
    f.relocalizations = j.value("reinitializations", 0);
    f.lost_events = j.value("lost_events", 0);
    f.update_ms_median = j.at("update_ms").value("median", 0.0);
    f.update_ms_max = j.at("update_ms").value("max", 0.0);
    f.wall_time_s = j.value("wall_time_s", 0.0);
    f.peak_particles = j.value("peak_particles", 0.0);
    f.time_to_first_fix_s = OptionalNumber(j, "time_to_first_fix_s");
    f.first_fix_t = OptionalNumber(j, "first_fix_t");
    if (j.contains("truth")) {
      const auto& t = j["truth"];
      f.first_fix_error_m = OptionalNumber(t, "first_fix_error_m");
      f.first_fix_error_deg = OptionalNumber(t, "first_fix_error_deg");
      f.ate_rmse_m = OptionalNumber(t, "ate_rmse_m");
      f.ate_max_m = OptionalNumber(t, "ate_max_m");
      f.yaw_rmse_deg = OptionalNumber(t, "yaw_rmse_deg");
      f.confidently_wrong_s = t.value("confidently_wrong_s", 0.0);
      f.tracking_s = t.value("tracking_s", 0.0);
    }
    if (j.contains("warnings")) f.warnings = j["warnings"].get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError({path, 0, ""}, std::string("malformed run summary: ") + e.what());
  }
}

std::vector<int> ParseIds(const CsvReader& csv, size_t column) {
  std::vector<int> ids;
  std::istringstream in(csv.String(column));
  std::string token;
  while (in >> token) {
    double v = 0.0;
    if (!ParseDouble(token, &v) || !(v >= 0 && v <= 1e6) || v != std::floor(v))
      csv.Fail(column, "'" + token + "' is not a tag id");
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

}  // namespace

RunFolder ReadRunFolder(const std::string& dir) {
  RunFolder run;
  run.dir = dir;
  if (!fs::is_directory(dir)) throw InputError({dir, 0, ""}, "run folder does not exist");
  ReadSummary((fs::path(dir) / "summary.json").string(), &run);
  const std::string poses_path = (fs::path(dir) / "poses.tum").string();
  for (const TimedPose3& p : ReadTum(poses_path)) run.poses.push_back({p.t, Pose2::FromIsometry3(p.pose)});

  CsvReader diagnostics((fs::path(dir) / "diagnostics.csv").string(),
                        {"t", "particles", "var_x", "var_y", "var_yaw", "state", "init_source"});
  while (diagnostics.Next()) {
    DiagnosticsRow r;
    r.t = diagnostics.Timestamp(0);
    const double particles = diagnostics.Double(1);
    if (!(particles >= 0 && particles <= 1e8) || particles != std::floor(particles))
      diagnostics.Fail(1, "particle count must be a whole number >= 0");
    r.particles = static_cast<int>(particles);
    r.var_x = diagnostics.Double(2);
    r.var_y = diagnostics.Double(3);
    r.var_yaw = diagnostics.Double(4);
    r.state = diagnostics.String(5);
    r.init_source = diagnostics.String(6);
    if (r.state != "uninitialized" && r.state != "tracking" && r.state != "lost")
      diagnostics.Fail(5, "unknown state '" + r.state + "'");
    run.diagnostics.push_back(r);
  }

  CsvReader fixes((fs::path(dir) / "tag_fixes.csv").string(),
                  {"t", "method", "status", "decision", "x", "y", "yaw", "tags", "fit", "reason"});
  while (fixes.Next()) {
    FixRow r;
    r.t = fixes.Double(0);
    r.method = fixes.String(1);
    r.status = fixes.String(2);
    r.decision = fixes.String(3);
    r.x = fixes.Double(4);
    r.y = fixes.Double(5);
    r.yaw = fixes.Double(6);
    r.tags = ParseIds(fixes, 7);
    run.fixes.push_back(r);
  }

  const fs::path snapshot_dir = fs::path(dir) / "snapshots";
  if (fs::is_directory(snapshot_dir)) {
    for (const auto& entry : fs::directory_iterator(snapshot_dir)) {
      const std::string name = entry.path().filename().string();
      int update = 0;
      char tail = 0;
      const bool by_update = std::sscanf(name.c_str(), "update_%d.cs%c", &update, &tail) == 2 && tail == 'v';
      const bool by_time =
          !by_update && std::sscanf(name.c_str(), "at_%d.cs%c", &update, &tail) == 2 && tail == 'v';
      if (!by_update && !by_time) continue;
      if (by_time) update = -1;  // Not a filter update; ordered by time below.
      std::ifstream in(entry.path());
      std::string first;
      std::getline(in, first);
      double t = 0.0;
      if (first.rfind("# t=", 0) != 0 || !ParseDouble(first.substr(4), &t))
        throw InputError({entry.path().string(), 1, ""}, "expected '# t=SECONDS'");
      run.snapshots.push_back({entry.path().string(), update, t});
    }
    std::sort(run.snapshots.begin(), run.snapshots.end(),
              [](const SnapshotFile& a, const SnapshotFile& b) { return a.t < b.t; });
  }
  return run;
}

std::vector<localization::Particle> ReadSnapshot(const std::string& path) {
  // The '# t=' line first, then a plain CSV table.
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot read the particle snapshot");
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  if (line != "x,y,yaw,weight") throw InputError({path, 2, ""}, "expected header 'x,y,yaw,weight'");
  std::vector<localization::Particle> particles;
  int number = 2;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string_view> f = SplitCsvLine(line);
    double v[4];
    if (f.size() != 4) throw InputError({path, number, ""}, "expected 4 fields");
    for (int i = 0; i < 4; ++i) {
      if (!ParseDouble(f[i], &v[i]))
        throw InputError({path, number, ""}, "'" + std::string(f[i]) + "' is not a number");
    }
    particles.push_back({Pose2(v[0], v[1], v[2]), v[3]});
  }
  return particles;
}

const DiagnosticsRow* DiagnosticsAt(const std::vector<DiagnosticsRow>& rows, double t) {
  auto it = std::upper_bound(rows.begin(), rows.end(), t,
                             [](double value, const DiagnosticsRow& r) { return value < r.t; });
  if (it == rows.begin()) return nullptr;
  return &*std::prev(it);
}

}  // namespace twintag::report
