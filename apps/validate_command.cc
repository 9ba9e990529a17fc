#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/files.h"
#include "twintag/mapping/map_io.h"
#include "twintag/qa/validation.h"

namespace twintag::apps {

namespace {

void Print(const qa::CheckResult& c) {
  std::printf("  %-7s %-22s %s\n", qa::CheckStatusName(c.status), c.name.c_str(), c.summary.c_str());
  for (const std::string& p : c.problems) std::printf("          - %s\n", p.c_str());
}

}  // namespace

int RunValidate(int argc, char** argv) {
  CLI::App app{"Check a map and a tag database against each other (and a recording); exit 0 only if all pass",
               "twintag validate"};
  std::string map_yaml, tagdb_path, dataset_dir, trajectory_path, json_path, options_path;
  bool quiet = false;
  app.add_option("--map", map_yaml, "map.yaml (nav2 map_server format)")->required();
  app.add_option("--tagdb", tagdb_path, "tag database (twintag-tagdb)")->required();
  app.add_option("--dataset", dataset_dir, "a recording to re-measure each tag's reprojection on");
  app.add_option("--trajectory", trajectory_path,
                 "map_from_base for --dataset (default: trajectory.tum beside map.yaml)");
  app.add_option("--json", json_path, "also write the report as JSON");
  app.add_option("--options", options_path, "YAML file of check limits (see docs/survey.md)");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("validate", [&]() {
    qa::ValidationOptions options;
    if (!options_path.empty()) options = qa::ReadValidationOptions(options_path);
    options.progress = !quiet;
    const mapping::OccupancyGrid map = mapping::ReadMap(map_yaml);
    qa::ValidationReport report;
    std::optional<tagdb::TagDatabase> database;
    try {
      database = tagdb::ReadTagDatabase(tagdb_path);
    } catch (const InputError& e) {
      // An unreadable database is the schema check failing, not a crash of QA.
      qa::CheckResult schema;
      schema.name = "schema";
      schema.status = qa::CheckStatus::kFail;
      schema.summary = "the tag database does not read";
      schema.problems.push_back(e.what());
      report.checks.push_back(schema);
    }
    if (database) {
      report = qa::ValidateMapAndTags(map, *database, options);
      if (!dataset_dir.empty()) {
        if (trajectory_path.empty()) {
          trajectory_path = (std::filesystem::path(map_yaml).parent_path() / "trajectory.tum").string();
        }
        if (!IsRegularFile(trajectory_path)) {
          throw InputError({trajectory_path, 0, ""},
                           "no trajectory for --dataset (run `twintag map`, or pass --trajectory)");
        }
        const Dataset dataset = Dataset::Load(dataset_dir);
        report.checks.push_back(qa::CheckDatasetReprojection(dataset, ReadTum(trajectory_path), *database,
                                                             options, &report.warnings));
      }
    }
    std::printf("validating %s against %s%s%s\n", tagdb_path.c_str(), map_yaml.c_str(),
                dataset_dir.empty() ? "" : " and ", dataset_dir.c_str());
    for (const qa::CheckResult& c : report.checks) Print(c);
    for (const std::string& w : report.warnings)
      std::fprintf(stderr, "twintag validate: warning: %s\n", w.c_str());
    if (!json_path.empty()) WriteStringAtomically(json_path, qa::ValidationReportJson(report));
    const int failed = report.Failed();
    std::printf("%s: %d of %zu checks failed\n", failed == 0 ? "PASSED" : "FAILED", failed,
                report.checks.size());
    if (!json_path.empty()) std::printf("wrote:\n  %s\n", json_path.c_str());
    return failed == 0 ? kExitOk : kExitJobFailed;
  });
}

}  // namespace twintag::apps
