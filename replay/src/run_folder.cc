#include "twintag/replay/run_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"
#include "twintag/common/errors.h"

namespace twintag::replay {

namespace fs = std::filesystem;
using localization::Particle;

namespace {

constexpr char kFormat[] = "twintag-run";
constexpr int kVersion = 1;
const std::vector<std::string> kDiagnosticsColumns = {
    "t",     "particles",   "var_x",       "var_y",       "var_yaw",
    "state", "init_source", "sigma_major", "sigma_minor", "degraded"};
const std::vector<std::string> kFixesColumns = {"t", "method", "status", "decision", "x",
                                                "y", "yaw",    "tags",   "fit",      "reason"};

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

std::string Header(const std::vector<std::string>& columns) {
  std::string line;
  for (const std::string& c : columns) line += (line.empty() ? "" : ",") + c;
  return line + "\n";
}

nlohmann::json Optional(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

template <typename E, size_t N>
E ParsedOrFail(const EnumName<E> (&table)[N], CsvReader& csv, size_t column, const char* what) {
  const std::string text = csv.String(column);
  const std::optional<E> value = ParseEnum(table, text);
  if (!value) csv.Fail(column, "unknown " + std::string(what) + " '" + text + "'");
  return *value;
}

template <typename E, size_t N>
E ParsedOrThrow(const EnumName<E> (&table)[N], const std::string& text, const std::string& path,
                const char* key) {
  const std::optional<E> value = ParseEnum(table, text);
  if (!value) throw InputError({path, 0, key}, "unknown value '" + text + "'");
  return *value;
}

std::vector<int> ParseIds(CsvReader& csv, size_t column) {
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

nlohmann::json ScoreJson(const evaluation::RunScore& s) {
  nlohmann::json t;
  t["first_fix_error_m"] = Optional(s.first_fix_error_m);
  t["first_fix_error_deg"] = Optional(s.first_fix_error_deg);
  t["ate_rmse_m"] = Optional(s.ate_rmse_m);
  t["ate_max_m"] = Optional(s.ate_max_m);
  t["ate_rmse_outside_kidnaps_m"] = Optional(s.ate_rmse_outside_kidnaps_m);
  t["ate_rmse_tracking_only_m"] = Optional(s.ate_rmse_tracking_only_m);
  t["yaw_rmse_deg"] = Optional(s.yaw_rmse_deg);
  t["tracking_s"] = s.tracking_s;
  t["confidently_wrong_s"] = s.confidently_wrong_s;
  t["tracking_error_above_0_2m_s"] = s.tracking_error_above_0_2m_s;
  t["doubtful_s"] = s.doubtful_s;
  t["doubtful_error_above_0_2m_s"] = s.doubtful_error_above_0_2m_s;
  t["degraded_s"] = s.degraded_s;
  t["max_error_not_degraded_m"] = Optional(s.max_error_not_degraded_m);
  t["position_nees_major"] = Optional(s.position_nees_major);
  t["position_nees_minor"] = Optional(s.position_nees_minor);
  nlohmann::json kidnaps = nlohmann::json::array();
  for (const evaluation::KidnapOutcome& k : s.kidnaps) {
    kidnaps.push_back({{"t_start", k.t_start},
                       {"t_end", k.t_end},
                       {"detected_t", Optional(k.detected_t)},
                       {"next_fix_t", Optional(k.next_fix_t)},
                       {"recovered_t", Optional(k.recovered_t)}});
  }
  t["kidnaps"] = kidnaps;
  return t;
}

evaluation::RunScore ScoreFromJson(const nlohmann::json& t) {
  evaluation::RunScore s;
  s.first_fix_error_m = OptionalNumber(t, "first_fix_error_m");
  s.first_fix_error_deg = OptionalNumber(t, "first_fix_error_deg");
  s.ate_rmse_m = OptionalNumber(t, "ate_rmse_m");
  s.ate_max_m = OptionalNumber(t, "ate_max_m");
  s.ate_rmse_outside_kidnaps_m = OptionalNumber(t, "ate_rmse_outside_kidnaps_m");
  s.ate_rmse_tracking_only_m = OptionalNumber(t, "ate_rmse_tracking_only_m");
  s.yaw_rmse_deg = OptionalNumber(t, "yaw_rmse_deg");
  s.tracking_s = t.value("tracking_s", 0.0);
  s.confidently_wrong_s = t.value("confidently_wrong_s", 0.0);
  s.tracking_error_above_0_2m_s = t.value("tracking_error_above_0_2m_s", 0.0);
  s.doubtful_s = t.value("doubtful_s", 0.0);
  s.doubtful_error_above_0_2m_s = t.value("doubtful_error_above_0_2m_s", 0.0);
  s.degraded_s = t.value("degraded_s", 0.0);
  s.max_error_not_degraded_m = OptionalNumber(t, "max_error_not_degraded_m");
  s.position_nees_major = OptionalNumber(t, "position_nees_major");
  s.position_nees_minor = OptionalNumber(t, "position_nees_minor");
  if (t.contains("kidnaps")) {
    for (const nlohmann::json& k : t.at("kidnaps")) {
      s.kidnaps.push_back({k.at("t_start").get<double>(), k.at("t_end").get<double>(),
                           OptionalNumber(k, "detected_t"), OptionalNumber(k, "next_fix_t"),
                           OptionalNumber(k, "recovered_t")});
    }
  }
  return s;
}

}  // namespace

void WriteDiagnostics(const std::string& path, const std::vector<DiagnosticsRow>& rows) {
  WriteFileAtomically(path, [&](std::ostream& s) {
    s << Header(kDiagnosticsColumns);
    for (const DiagnosticsRow& r : rows) {
      s << Fixed(r.t, 6) << ',' << r.particles << ',' << Fixed(r.var_x, 6) << ',' << Fixed(r.var_y, 6) << ','
        << Fixed(r.var_yaw, 6) << ',' << localization::LocalizerStateName(r.state) << ','
        << localization::InitSourceName(r.init_source) << ',' << Fixed(r.sigma_major, 6) << ','
        << Fixed(r.sigma_minor, 6) << ',' << (r.degraded ? 1 : 0) << '\n';
    }
  });
}

void WriteFixes(const std::string& path, const std::vector<FixRow>& rows) {
  WriteFileAtomically(path, [&](std::ostream& s) {
    s << Header(kFixesColumns);
    for (const FixRow& r : rows) {
      std::string ids;
      for (int id : r.tags) ids += (ids.empty() ? "" : " ") + std::to_string(id);
      std::string reason = r.reason;  // A CSV field: no commas.
      std::replace(reason.begin(), reason.end(), ',', ';');
      s << Fixed(r.t, 6) << ',' << localization::TagFixMethodName(r.method) << ','
        << localization::TagFixStatusName(r.status) << ',' << localization::TagDecisionName(r.decision) << ','
        << Fixed(r.map_from_base.x, 5) << ',' << Fixed(r.map_from_base.y, 5) << ','
        << Fixed(r.map_from_base.yaw, 6) << ',' << ids << ',' << Fixed(r.fit, 3) << ',' << reason << '\n';
    }
  });
}

void WriteRunSummary(const std::string& path, const RunSummary& summary) {
  const RunCounts& c = summary.counts;
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["dataset"] = summary.dataset_dir;
  j["map"] = summary.map_yaml;
  j["tagdb"] = summary.tagdb_path;
  j["init"] = NameOf(localization::kInitModeKindNames, summary.init);
  j["seed"] = summary.seed;
  j["scans"] = c.scans;
  j["updates"] = c.updates;
  j["update_ms"] = {{"mean", c.update_ms_mean}, {"median", c.update_ms_median}, {"max", c.update_ms_max}};
  j["scan_cpu_ms"] = {
      {"mean", c.scan_cpu_ms_mean}, {"median", c.scan_cpu_ms_median}, {"max", c.scan_cpu_ms_max}};
  j["images"] = c.images;
  j["images_unreadable"] = c.images_unreadable;
  j["detections"] = c.detections;
  j["unknown_tag_sightings"] = c.unknown_tag_sightings;
  j["tag_fixes"] = {{"ok", c.fixes_ok},
                    {"not_ok", c.fixes_not_ok},
                    {"gate_rejected", c.gate_rejections},
                    {"conflict_rejected", c.conflict_rejections},
                    {"confirmed", c.confirmations}};
  j["initializations"] = c.initializations;
  j["reinitializations"] = c.relocalizations;
  j["lost_events"] = c.lost_events;
  j["doubtful_events"] = c.doubtful_events;
  j["filter_reseeds"] = c.filter_reseeds;
  j["odometry_scale"] = c.odometry_scale;
  j["odometry_scale_travel_m"] = c.odometry_scale_travel_m;
  j["odometry_along_sigma"] = c.odometry_along_sigma;
  j["odometry_scale_from"] = summary.odometry_scale_from;
  j["covariance_growth"] = summary.covariance_growth;
  j["first_fix_t"] = Optional(c.first_fix_t);
  j["time_to_first_fix_s"] = Optional(c.time_to_first_fix_s);
  j["peak_particles"] = c.peak_particles;
  j["wall_time_s"] = summary.wall_time_s;
  int detected = 0;
  if (summary.score) {
    for (const evaluation::KidnapOutcome& k : summary.score->kidnaps) detected += k.detected_t ? 1 : 0;
    j["truth"] = ScoreJson(*summary.score);
  }
  j["kidnaps_detected"] = detected;
  if (summary.map_from_truth) {
    j["map_from_truth"] = {summary.map_from_truth->x, summary.map_from_truth->y, summary.map_from_truth->yaw};
  }
  j["scoring"] = {{"status", evaluation::ScoringStatusName(summary.scoring)},
                  {"reason", summary.scoring_skipped_reason}};
  j["warnings"] = summary.warnings;
  WriteStringAtomically(path, j.dump(2) + "\n");
}

std::string SnapshotName(int update, size_t scan_index) {
  char name[64];
  if (update >= 0) {
    std::snprintf(name, sizeof(name), "update_%06d.csv", update);
  } else {
    std::snprintf(name, sizeof(name), "at_%06zu.csv", scan_index);
  }
  return name;
}

void WriteSnapshot(const std::string& path, double t, const std::vector<Particle>& particles) {
  WriteFileAtomically(path, [&](std::ostream& s) {
    s << "# t=" << Fixed(t, 6) << "\nx,y,yaw,weight\n";
    for (const Particle& p : particles) {
      s << Fixed(p.map_from_base.x, 4) << ',' << Fixed(p.map_from_base.y, 4) << ','
        << Fixed(p.map_from_base.yaw, 4) << ',' << p.weight << '\n';
    }
  });
}

RunSummary ReadRunSummary(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError({path, 0, ""}, "cannot read the run summary (is this a twintag localize run folder?)");
  RunSummary run;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("format", "") != kFormat) throw InputError({path, 0, "format"}, "not twintag-run");
    if (j.value("version", 0) != kVersion) throw InputError({path, 0, "version"}, "only version 1 is known");
    run.dataset_dir = j.value("dataset", "");
    run.map_yaml = j.value("map", "");
    run.tagdb_path = j.value("tagdb", "");
    run.init = ParsedOrThrow(localization::kInitModeKindNames, j.value("init", "tags"), path, "init");
    run.seed = j.value("seed", uint64_t{1});
    if (j.contains("map_from_truth")) {
      const auto& m = j["map_from_truth"];
      run.map_from_truth = Pose2(m.at(0).get<double>(), m.at(1).get<double>(), m.at(2).get<double>());
    }
    RunCounts& c = run.counts;
    c.scans = j.value("scans", 0);
    c.updates = j.value("updates", 0);
    const nlohmann::json& update_ms = j.at("update_ms");
    c.update_ms_mean = update_ms.value("mean", 0.0);
    c.update_ms_median = update_ms.value("median", 0.0);
    c.update_ms_max = update_ms.value("max", 0.0);
    if (j.contains("scan_cpu_ms")) {  // Runs written before it have none.
      c.scan_cpu_ms_mean = j["scan_cpu_ms"].value("mean", 0.0);
      c.scan_cpu_ms_median = j["scan_cpu_ms"].value("median", 0.0);
      c.scan_cpu_ms_max = j["scan_cpu_ms"].value("max", 0.0);
    }
    c.images = j.value("images", 0);
    c.images_unreadable = j.value("images_unreadable", 0);
    c.detections = j.value("detections", 0);
    c.unknown_tag_sightings = j.value("unknown_tag_sightings", 0);
    const nlohmann::json& fixes = j.at("tag_fixes");
    c.fixes_ok = fixes.value("ok", 0);
    c.fixes_not_ok = fixes.value("not_ok", 0);
    c.gate_rejections = fixes.value("gate_rejected", 0);
    c.conflict_rejections = fixes.value("conflict_rejected", 0);
    c.confirmations = fixes.value("confirmed", 0);
    c.initializations = j.value("initializations", 0);
    c.relocalizations = j.value("reinitializations", 0);
    c.lost_events = j.value("lost_events", 0);
    c.doubtful_events = j.value("doubtful_events", 0);
    c.filter_reseeds = j.value("filter_reseeds", 0);
    c.odometry_scale = j.value("odometry_scale", 1.0);
    c.odometry_scale_travel_m = j.value("odometry_scale_travel_m", 0.0);
    c.odometry_along_sigma = j.value("odometry_along_sigma", 0.0);
    run.odometry_scale_from = j.value("odometry_scale_from", "");
    run.covariance_growth = j.value("covariance_growth", "");
    c.first_fix_t = OptionalNumber(j, "first_fix_t");
    c.time_to_first_fix_s = OptionalNumber(j, "time_to_first_fix_s");
    c.peak_particles = j.value("peak_particles", 0.0);
    run.wall_time_s = j.value("wall_time_s", 0.0);
    if (j.contains("truth")) run.score = ScoreFromJson(j["truth"]);
    if (j.contains("scoring")) {
      const nlohmann::json& scoring = j["scoring"];
      run.scoring = ParsedOrThrow(evaluation::kScoringStatusNames, scoring.value("status", "no_truth"), path,
                                  "scoring.status");
      run.scoring_skipped_reason = scoring.value("reason", "");
    }
    if (j.contains("warnings")) run.warnings = j["warnings"].get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError({path, 0, ""}, std::string("malformed run summary: ") + e.what());
  }
  return run;
}

RunFolder ReadRunFolder(const std::string& dir) {
  RunFolder run;
  run.dir = dir;
  if (!fs::is_directory(dir)) throw InputError({dir, 0, ""}, "run folder does not exist");
  run.summary = ReadRunSummary((fs::path(dir) / kSummaryFile).string());
  for (const TimedPose3& p : ReadTum((fs::path(dir) / kPosesFile).string()))
    run.poses.push_back({p.t, Pose2::FromIsometry3(p.pose)});

  CsvReader diagnostics((fs::path(dir) / kDiagnosticsFile).string(), kDiagnosticsColumns);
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
    r.state = ParsedOrFail(localization::kLocalizerStateNames, diagnostics, 5, "state");
    r.init_source = ParsedOrFail(localization::kInitSourceNames, diagnostics, 6, "init source");
    r.sigma_major = diagnostics.Double(7);
    r.sigma_minor = diagnostics.Double(8);
    const std::string degraded = diagnostics.String(9);
    if (degraded != "0" && degraded != "1") diagnostics.Fail(9, "degraded must be 0 or 1");
    r.degraded = degraded == "1";
    run.diagnostics.push_back(r);
  }

  CsvReader fixes((fs::path(dir) / kFixesFile).string(), kFixesColumns);
  while (fixes.Next()) {
    FixRow r;
    r.t = fixes.Double(0);
    r.method = ParsedOrFail(localization::kTagFixMethodNames, fixes, 1, "fix method");
    r.status = ParsedOrFail(localization::kTagFixStatusNames, fixes, 2, "fix status");
    r.decision = ParsedOrFail(localization::kTagDecisionNames, fixes, 3, "decision");
    r.map_from_base = Pose2(fixes.Double(4), fixes.Double(5), fixes.Double(6));
    r.tags = ParseIds(fixes, 7);
    r.fit = fixes.Double(8);
    r.reason = fixes.String(9);
    run.fixes.push_back(r);
  }

  const fs::path snapshot_dir = fs::path(dir) / kSnapshotDir;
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

std::vector<Particle> ReadSnapshot(const std::string& path) {
  // The '# t=' line first, then a plain CSV table.
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot read the particle snapshot");
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  if (line != "x,y,yaw,weight") throw InputError({path, 2, ""}, "expected header 'x,y,yaw,weight'");
  std::vector<Particle> particles;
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

}  // namespace twintag::replay
