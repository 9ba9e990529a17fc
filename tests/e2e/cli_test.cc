// The built `twintag` binary, end to end: exit codes, messages, and the
// README's demo command producing a loadable dataset.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/mapping/map_io.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::SourceDir;
using twintag::testing::TempDir;
using twintag::testing::TwintagBinary;
using twintag::testing::WriteText;

using RunResult = twintag::testing::CommandResult;
using twintag::testing::RunCommand;

std::string Twintag() { return "'" + TwintagBinary() + "'"; }

TEST(Cli, HelpVersionAndUnknownCommands) {
  EXPECT_EQ(RunCommand(Twintag() + " help").exit_code, 0);
  EXPECT_NE(RunCommand(Twintag() + " help").output.find("simulate"), std::string::npos);
  EXPECT_EQ(RunCommand(Twintag() + " --version").exit_code, 0);
  EXPECT_EQ(RunCommand(Twintag() + " simulate --help").exit_code, 0);
  EXPECT_EQ(RunCommand(Twintag() + " frobnicate").exit_code, 2);
  EXPECT_EQ(RunCommand(Twintag()).exit_code, 2);
  EXPECT_EQ(RunCommand(Twintag() + " simulate").exit_code, 2);  // Missing arguments.
  EXPECT_EQ(RunCommand(Twintag() + " simulate w.yaml --out x --seed notanumber").exit_code, 2);
}

TEST(Cli, BadWorldExitsTwoNamingFileLineAndKeyAndWritesNothing) {
  TempDir dir;
  WriteText(dir / "w.yaml",
            "format: twintag-world\nversion: 1\nname: w\nrobot: {start: [0, 0, 0], path: [[1, 0]]}\n"
            "camera: {rate: 2, colour: true}\n");
  const RunResult r = RunCommand(Twintag() + " simulate " + (dir / "w.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir / "w.yaml:5: field 'camera.colour': unknown key"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const RunResult missing =
      RunCommand(Twintag() + " simulate " + (dir / "nope.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("cannot open file"), std::string::npos) << missing.output;
}

TEST(Cli, ImportAndEvalReportBadInputWithFileAndLine) {
  TempDir dir;
  WriteText(dir / "log.clf", "FLASER 2 1.0 2.0 0 0 0 0 0 0 5.0 host 5.0\nFLASER 2 1.0\n");
  const RunResult bad =
      RunCommand(Twintag() + " import carmen " + (dir / "log.clf") + " --out " + (dir / "d"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find(dir / "log.clf:2: field 'FLASER'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "d"));
  const RunResult skipped = RunCommand(Twintag() + " import carmen " + (dir / "log.clf") + " --out " +
                                       (dir / "d") + " --skip-bad-lines");
  EXPECT_EQ(skipped.exit_code, 0) << skipped.output;
  EXPECT_NE(skipped.output.find("1 lines skipped"), std::string::npos) << skipped.output;

  WriteText(dir / "p.tum", "5.0 0 0 0 0 0 0 1\n6.0 1 0 0 0 0 0 1\n");
  WriteText(dir / "r.relations", "5.0 6.0 1 0 0 0 0 0\n");
  const RunResult eval = RunCommand(Twintag() + " eval relations --poses " + (dir / "p.tum") +
                                    " --relations " + (dir / "r.relations") + " --json " + (dir / "r.json"));
  EXPECT_EQ(eval.exit_code, 0) << eval.output;
  EXPECT_NE(eval.output.find("\"relations\": 1"), std::string::npos) << eval.output;
  EXPECT_TRUE(fs::exists(dir / "r.json"));
  // The check against the scans: the dataset has one scan (t = 5), so the
  // relation has no second scan; nothing checkable is an error, no JSON.
  const RunResult unchecked =
      RunCommand(Twintag() + " eval relations --poses " + (dir / "p.tum") + " --relations " +
                 (dir / "r.relations") + " --dataset " + (dir / "d") + " --json " + (dir / "c.json"));
  EXPECT_EQ(unchecked.exit_code, 2) << unchecked.output;
  EXPECT_NE(unchecked.output.find("1 without a scan or pose"), std::string::npos) << unchecked.output;
  EXPECT_FALSE(fs::exists(dir / "c.json"));
  const RunResult no_gap =
      RunCommand(Twintag() + " eval relations --poses " + (dir / "p.tum") + " --relations " +
                 (dir / "r.relations") + " --dataset " + (dir / "d") + " --max-gap 0");
  EXPECT_EQ(no_gap.exit_code, 2);
  EXPECT_NE(no_gap.output.find("--max-gap must be > 0"), std::string::npos) << no_gap.output;
  WriteText(dir / "r.relations", "5.0 7.0 1 0 0 0 0 0\n");
  EXPECT_EQ(RunCommand(Twintag() + " eval relations --poses " + (dir / "p.tum") + " --relations " +
                       (dir / "r.relations"))
                .exit_code,
            2);
}

// The README's first command ends in scripts/run-demo.sh; run exactly that.
// localize, its snapshots and eval ate through the binary, LiDAR only on the
// trap world without images (fast); bad usage exits 2 and writes nothing.
TEST(Cli, LocalizeSnapshotsAndEvalAte) {
  TempDir dir;
  const std::string data = dir / "trap";
  ASSERT_EQ(RunCommand(Twintag() + " simulate '" + SourceDir() +
                       "/data/worlds/trap.yaml' --variant fast --no-images --out " + data + " --quiet")
                .exit_code,
            0);
  const RunResult run = RunCommand(
      Twintag() + " localize " + data + " --map " + data +
      "/truth/map.yaml --init pose:4.0,4.0,0.0 --snapshots every:5 --quiet --out " + (dir / "run"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ATE rmse"), std::string::npos) << run.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "run/snapshots/update_000005.csv"));
  const RunResult ate = RunCommand(Twintag() + " eval ate " + data + "/groundtruth.tum " +
                                   (dir / "run/poses.tum") + " --align se2 --json " + (dir / "ate.json"));
  ASSERT_EQ(ate.exit_code, 0) << ate.output;
  EXPECT_NE(ReadText(dir / "ate.json").find("\"rmse_m\""), std::string::npos);
  EXPECT_EQ(RunCommand(Twintag() + " localize " + data + " --map " + data + "/truth/map.yaml --out " +
                       (dir / "bad") + " --init pose:1,2")
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Twintag() + " localize " + data + " --map " + data + "/truth/map.yaml --out " +
                       (dir / "bad") + " --snapshots every:0 --init global")
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Twintag() + " localize " + data + " --map " + data + "/truth/map.yaml --out " +
                       (dir / "bad") + " --snapshots at:1,abc --init global")
                .exit_code,
            2);
  const RunResult no_tags =
      RunCommand(Twintag() + " localize " + data + " --map " + data + "/truth/map.yaml --out " +
                 (dir / "bad"));  // --init tags by default, no tag database.
  EXPECT_EQ(no_tags.exit_code, 2);
  EXPECT_NE(no_tags.output.find("--tagdb"), std::string::npos) << no_tags.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  EXPECT_EQ(
      RunCommand(Twintag() + " eval ate " + (dir / "missing.tum") + " " + (dir / "run/poses.tum")).exit_code,
      2);

  // The report of that run: a GIF of the cloud; bad options exit 2, no output.
  const RunResult gif = RunCommand(Twintag() + " report " + (dir / "run") + " --video " + (dir / "run.gif"));
  ASSERT_EQ(gif.exit_code, 0) << gif.output;
  EXPECT_EQ(ReadText(dir / "run.gif").substr(0, 6), "GIF89a");
  EXPECT_EQ(RunCommand(Twintag() + " report " + (dir / "run")).exit_code, 2);  // Nothing to write.
  EXPECT_EQ(RunCommand(Twintag() + " report " + (dir / "run") + " --video " + (dir / "x.mkv")).exit_code, 2);
  EXPECT_EQ(
      RunCommand(Twintag() + " report " + (dir / "run") + " --out " + (dir / "r.html") + " --clouds-at 1,abc")
          .exit_code,
      2);
  const RunResult missing =
      RunCommand(Twintag() + " report " + (dir / "nope") + " --out " + (dir / "r.html"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nope"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "r.html"));
  EXPECT_EQ(RunCommand(Twintag() + " experiment kitchen --out " + (dir / "ex")).exit_code, 2);
  EXPECT_EQ(RunCommand(Twintag() + " experiment trap --seeds 0 --out " + (dir / "ex")).exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "ex"));
}

// QA after commissioning: survey (on the true trajectory), validate with and
// without the recording, coverage; and the exit codes of each failure kind.
TEST(Cli, SurveyValidateAndCoverage) {
  TempDir dir;
  const std::string data = dir / "trap";
  ASSERT_EQ(RunCommand(Twintag() + " simulate '" + SourceDir() +
                       "/data/worlds/trap.yaml' --variant fast --out " + data + " --quiet")
                .exit_code,
            0);
  fs::create_directories(dir / "truemap");
  fs::copy_file(data + "/groundtruth.tum", dir / "truemap/trajectory.tum");
  fs::copy_file(data + "/truth/map.yaml", dir / "truemap/map.yaml");
  fs::copy_file(data + "/truth/map.pgm", dir / "truemap/map.pgm");
  const std::string map = dir / "truemap/map.yaml";
  const RunResult survey = RunCommand(Twintag() + " survey " + data + " --map " + (dir / "truemap") +
                                      " --out " + (dir / "tags.yaml") + " --quiet");
  ASSERT_EQ(survey.exit_code, 0) << survey.output;
  // A detector option out of range: exit 2, the option named, nothing written.
  const RunResult bad_upsample = RunCommand(Twintag() + " survey " + data + " --map " + (dir / "truemap") +
                                            " --out " + (dir / "up.yaml") + " --upsample 3 --quiet");
  EXPECT_EQ(bad_upsample.exit_code, 2) << bad_upsample.output;
  EXPECT_NE(bad_upsample.output.find("upsample must be 1 or 2"), std::string::npos) << bad_upsample.output;
  EXPECT_FALSE(fs::exists(dir / "up.yaml"));

  const RunResult good = RunCommand(Twintag() + " validate --map " + map + " --tagdb " + (dir / "tags.yaml") +
                                    " --dataset " + data + " --quiet --json " + (dir / "v.json"));
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("pass    dataset_reprojection"), std::string::npos) << good.output;
  EXPECT_NE(ReadText(dir / "v.json").find("\"passed\": true"), std::string::npos);

  // The simulator's truth has no covariances: a named failure, exit 1.
  const RunResult truth = RunCommand(Twintag() + " validate --map " + map + " --tagdb " + data +
                                     "/truth/tags.yaml --json " + (dir / "t.json"));
  EXPECT_EQ(truth.exit_code, 1) << truth.output;
  EXPECT_NE(truth.output.find("FAIL    covariances"), std::string::npos) << truth.output;
  EXPECT_NE(ReadText(dir / "t.json").find("\"passed\": false"), std::string::npos);

  // A duplicated tag entry: the database does not read, the schema check fails.
  std::string text = ReadText(dir / "tags.yaml");
  const size_t first = text.find("  - id:");
  const size_t second = text.find("  - id:", first + 1);
  ASSERT_NE(second, std::string::npos);
  text.insert(second, text.substr(first, second - first));
  WriteText(dir / "dup.yaml", text);
  const RunResult dup = RunCommand(Twintag() + " validate --map " + map + " --tagdb " + (dir / "dup.yaml"));
  EXPECT_EQ(dup.exit_code, 1) << dup.output;
  EXPECT_NE(dup.output.find("FAIL    schema"), std::string::npos) << dup.output;
  EXPECT_NE(dup.output.find("dup.yaml"), std::string::npos) << dup.output;

  // Inputs that are not there: exit 2 with the path.
  const RunResult no_map =
      RunCommand(Twintag() + " validate --map " + (dir / "nomap.yaml") + " --tagdb " + (dir / "tags.yaml"));
  EXPECT_EQ(no_map.exit_code, 2);
  EXPECT_NE(no_map.output.find("nomap.yaml"), std::string::npos) << no_map.output;

  const RunResult coverage =
      RunCommand(Twintag() + " coverage --map " + map + " --tagdb " + (dir / "tags.yaml") + " --dataset " +
                 data + " --out " + (dir / "cov"));
  ASSERT_EQ(coverage.exit_code, 0) << coverage.output;
  EXPECT_TRUE(fs::file_size(dir / "cov/coverage.png") > 1000);
  EXPECT_NE(ReadText(dir / "cov/coverage.json").find("\"covered_share\""), std::string::npos);
  const RunResult bad_coverage =
      RunCommand(Twintag() + " coverage --map " + map + " --tagdb " + (dir / "tags.yaml") + " --dataset " +
                 data + " --out " + (dir / "cov2") + " --headings 0");
  EXPECT_EQ(bad_coverage.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "cov2"));
}

// Measured by scripts/run-demo.sh (docs/measurements.md): map ATE 4.3 mm, tag
// centres 3.0 / 5.1 mm RMS / max, first fix 3.9 mm, tracking ATE 3.7 mm. The
// first fix is scored against the truth moved into the map's frame by the
// trajectory's rigid fit: the map of the fast-turn front end put the same fix
// (within 0.05 mm) 3.9 mm off where the one before put it 1.1 mm off.
constexpr double kDemoMapAteMaxM = 0.0065;
constexpr double kDemoTagRmsMaxMm = 4.7;
constexpr double kDemoTagMaxMm = 7.8;
constexpr double kDemoFirstFixMaxM = 0.0055;
constexpr double kDemoTrackingAteMaxM = 0.0125;
// Map walls against the true map: 1.000 / 1.000 measured (tolerance 0.1 m).
constexpr double kDemoMapPrecisionMin = 0.995;
constexpr double kDemoMapRecallMin = 0.995;

// The README's main job, the whole pipeline on the full factory world.
TEST(Cli, ReadmeDemoRunsTheWholePipeline) {
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  TempDir dir;
  const RunResult r =
      RunCommand("'" + SourceDir() + "/scripts/run-demo.sh' " + Twintag() + " " + (dir / "factory"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("first-fix error"), std::string::npos) << r.output;
  const Dataset dataset = Dataset::Load(dir / "factory/dataset");
  EXPECT_EQ(dataset.info.name, "factory");
  EXPECT_GT(dataset.scans.size(), 1000u);
  EXPECT_GT(dataset.images.size(), 300u);
  EXPECT_EQ(tagdb::ReadTagDatabase(dir / "factory/dataset/truth/tags.yaml").pairs.size(), 5u);
  EXPECT_GT(mapping::ReadMap(dir / "factory/map/map.yaml").width(), 300);
  EXPECT_GE(tagdb::ReadTagDatabase(dir / "factory/tagdb.yaml").pairs.size(), 4u);
  const std::string summary = ReadText(dir / "factory/run/summary.json");
  EXPECT_NE(summary.find("\"first_fix_error_m\""), std::string::npos);
  EXPECT_GT(ReadTum(dir / "factory/run/poses.tum").size(), 1000u);
  // The run's report and video, and the figures table's map and tag rows.
  EXPECT_NE(ReadText(dir / "factory/report.html").find("data:image/png;base64,"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "factory/run.mp4"), 1000u);
  EXPECT_NE(r.output.find("map trajectory ATE"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("centre RMS"), std::string::npos) << r.output;
  // The demo's accuracy figures (README, docs/measurements.md), each bound
  // about 1.5x what it measures, so a regression fails here.
  const nlohmann::json map_ate = nlohmann::json::parse(ReadText(dir / "factory/map_ate.json"));
  EXPECT_LT(map_ate["rmse_m"].get<double>(), kDemoMapAteMaxM);
  // The map against the true map: every wall, no free cell where no robot can be.
  const nlohmann::json map_eval = nlohmann::json::parse(ReadText(dir / "factory/map_eval.json"));
  EXPECT_GE(map_eval["precision"].get<double>(), kDemoMapPrecisionMin);
  EXPECT_GE(map_eval["recall"].get<double>(), kDemoMapRecallMin);
  EXPECT_EQ(map_eval["free_inside_obstacles"].get<long>(), 0);
  EXPECT_EQ(map_eval["free_beyond_walls"].get<long>(), 0);
  EXPECT_GT(fs::file_size(dir / "factory/map_errors.png"), 1000u);
  const nlohmann::json run = nlohmann::json::parse(summary);
  EXPECT_LT(run["truth"]["first_fix_error_m"].get<double>(), kDemoFirstFixMaxM);
  EXPECT_LT(run["truth"]["ate_rmse_m"].get<double>(), kDemoTrackingAteMaxM);
  EXPECT_EQ(run["lost_events"].get<int>(), 0);
  EXPECT_EQ(run["truth"]["confidently_wrong_s"].get<double>(), 0.0);
  double centre_rms_mm = 0.0, centre_max_mm = 0.0;
  const std::string accuracy = ReadText(dir / "factory/survey_accuracy.txt");
  const size_t at = accuracy.find("centre RMS ");
  ASSERT_NE(at, std::string::npos) << accuracy;
  ASSERT_EQ(
      std::sscanf(accuracy.c_str() + at, "centre RMS %lf mm, max %lf mm", &centre_rms_mm, &centre_max_mm), 2)
      << accuracy;
  EXPECT_LT(centre_rms_mm, kDemoTagRmsMaxMm);
  EXPECT_LT(centre_max_mm, kDemoTagMaxMm);
  EXPECT_NE(r.output.find(" 0 of 7 checks failed"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace twintag
