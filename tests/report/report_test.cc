// The run report: charts through gnuplot, run folders read back strictly, and
// the HTML page and videos checked in headless Chromium on a real run.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "report/chromium.h"
#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/replay/localize_job.h"
#include "twintag/replay/run_folder.h"
#include "twintag/report/gnuplot.h"
#include "twintag/report/run_report.h"
#include "twintag/sim/simulator.h"

namespace fs = std::filesystem;
using twintag::InputError;
using twintag::testing::TempDir;
namespace report = twintag::report;
namespace replay = twintag::replay;
namespace localization = twintag::localization;

namespace {

bool HasGnuplot() { return !report::GnuplotVersion().empty(); }

TEST(Gnuplot, RendersPngAndSvg) {
  if (!HasGnuplot())
    GTEST_SKIP() << "gnuplot is not installed (scripts/install-deps.sh installs gnuplot-nox)";
  TempDir dir;
  report::PlotSpec spec;
  spec.title = "a 'quoted' title";
  spec.series.push_back({"line", {0, 1, 2}, {1, 4, 9}, {}, report::PlotStyle::kLines, "#ff0000"});
  spec.bands.push_back({0.5, 1.0, "#808080"});
  report::RenderPlot(spec, dir / "p.png", dir / "p.svg");
  const std::string png = twintag::testing::ReadText(dir / "p.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(twintag::testing::ReadText(dir / "p.svg").find("<svg"), std::string::npos);
  // Nothing else is left behind in the output folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

TEST(Gnuplot, RejectsMismatchedSeries) {
  report::PlotSpec spec;
  EXPECT_NE(spec.Check(), "");
  spec.series.push_back({"bad", {0, 1}, {1}, {}, report::PlotStyle::kLines, ""});
  EXPECT_NE(spec.Check().find("differ in length"), std::string::npos);
  TempDir dir;
  EXPECT_THROW(report::RenderPlot(spec, dir / "p.png", ""), twintag::JobError);
  EXPECT_FALSE(fs::exists(dir / "p.png"));
}

// One real run shared by the tests below: the trap world's fast variant,
// localized from the tags with particle snapshots.
class RunReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    twintag::sim::SimulateOptions sim;
    sim.world_file = twintag::testing::SourceDir() + "/data/worlds/trap.yaml";
    sim.variant = "fast";
    sim.out_dir = *dir_ / "dataset";
    sim.progress = false;
    twintag::sim::RunSimulation(sim);
    twintag::replay::LocalizeOptions loc;
    loc.dataset_dir = *dir_ / "dataset";
    loc.map_yaml = *dir_ / "dataset/truth/map.yaml";
    loc.tagdb_path = *dir_ / "dataset/truth/tags.yaml";
    loc.out_dir = *dir_ / "run";
    loc.snapshot_every = 5;
    loc.snapshot_times = {3.0};
    loc.progress = false;
    loc.init = *twintag::localization::ParseInitMode("tags");
    twintag::replay::RunLocalization(loc);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Path(const std::string& name) { return *dir_ / name; }
  report::ReportOptions Options() const {
    report::ReportOptions o;
    o.run_dir = Path("run");
    return o;
  }
  static TempDir* dir_;
};
TempDir* RunReport::dir_ = nullptr;

TEST_F(RunReport, ReadsTheRunFolderBack) {
  const replay::RunFolder run = replay::ReadRunFolder(Path("run"));
  EXPECT_EQ(run.summary.init, localization::InitMode::Kind::kTags);
  EXPECT_FALSE(run.poses.empty());
  EXPECT_EQ(static_cast<int>(run.diagnostics.size()), run.summary.counts.scans);
  EXPECT_GT(run.summary.counts.fixes_ok, 0);
  ASSERT_GE(run.snapshots.size(), 2u);
  // The time snapshot is there, and snapshots come in time order.
  bool has_time_snapshot = false;
  for (size_t i = 0; i < run.snapshots.size(); ++i) {
    if (run.snapshots[i].update == -1) has_time_snapshot = true;
    if (i > 0) {
      EXPECT_LE(run.snapshots[i - 1].t, run.snapshots[i].t);
    }
  }
  EXPECT_TRUE(has_time_snapshot);
  EXPECT_FALSE(replay::ReadSnapshot(run.snapshots.front().path).empty());
}

TEST_F(RunReport, MalformedDiagnosticsNameFileAndLine) {
  TempDir copy;
  fs::copy(Path("run"), copy / "run", fs::copy_options::recursive);
  std::string text = twintag::testing::ReadText(copy / "run/diagnostics.csv");
  text.replace(text.find('\n', text.find('\n') + 1) + 1, 4, "nope");  // Line 3.
  twintag::testing::WriteText(copy / "run/diagnostics.csv", text);
  try {
    replay::ReadRunFolder(copy / "run");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("diagnostics.csv:3"), std::string::npos) << e.what();
  }
}

TEST_F(RunReport, BadOptionsAndMissingInputs) {
  report::ReportOptions o = Options();
  EXPECT_NE(o.Check(), "");  // Nothing to write.
  o.video_path = "run.mkv";
  EXPECT_NE(o.Check().find(".gif"), std::string::npos);
  TempDir out;
  o = Options();
  o.run_dir = out / "missing";
  o.html_path = out / "r.html";
  EXPECT_THROW(report::WriteRunReport(o), InputError);
  o = Options();
  o.html_path = out / "r.html";
  o.map_yaml = out / "no-map.yaml";
  EXPECT_THROW(report::WriteRunReport(o), InputError);
  EXPECT_FALSE(fs::exists(out / "r.html"));
}

TEST_F(RunReport, HtmlRendersInChromiumWithEveryPicture) {
  if (!HasGnuplot())
    GTEST_SKIP() << "gnuplot is not installed (scripts/install-deps.sh installs gnuplot-nox)";
  TempDir out;
  report::ReportOptions o = Options();
  o.html_path = out / "report.html";
  const report::ReportSummary s = report::WriteRunReport(o);
  EXPECT_EQ(s.plots, 6);  // Position and yaw error, particles, spread, timeline, tag fixes.
  EXPECT_GE(s.clouds, 2);
  const std::string html = twintag::testing::ReadText(o.html_path);
  for (const char* section : {"Key figures", "Map", "Particle clouds", "Over time", "Timings"})
    EXPECT_NE(html.find(std::string(">") + section + "<"), std::string::npos) << section;
  // Self-contained: every picture is inline.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("src=\"file"), std::string::npos);

  if (twintag::testing::ChromiumPath().empty())
    GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  const std::string dom = twintag::testing::DumpDom(o.html_path, out / "profile");
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(dom, m,
                        std::regex("id=\"render-check\" data-images=\"(\\d+)\" data-loaded=\"(\\d+)\" "
                                   "data-errors=\"(\\d+)\"")))
      << dom.substr(0, 400);
  EXPECT_EQ(m[1], m[2]) << "pictures that did not decode";
  EXPECT_EQ(std::stoi(m[1]), s.pictures);
  EXPECT_EQ(m[3], "0");
}

TEST_F(RunReport, GifDecodesInChromium) {
  TempDir out;
  report::ReportOptions o = Options();
  o.video_path = out / "run.gif";
  const report::ReportSummary s = report::WriteRunReport(o);
  EXPECT_GE(s.video_frames, 2);
  const std::string gif = twintag::testing::ReadText(o.video_path);
  ASSERT_GT(gif.size(), 1000u);
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  EXPECT_EQ(gif.back(), ';');
  if (twintag::testing::ChromiumPath().empty())
    GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  // The browser's own decoder is the judge of the encoder.
  twintag::testing::WriteText(
      out / "gif.html",
      "<html><body><img id=\"g\" src=\"run.gif\"><p id=\"r\"></p><script>"
      "window.addEventListener('load',function(){var g=document.getElementById('g');"
      "document.getElementById('r').dataset.size=g.naturalWidth+'x'+g.naturalHeight;});"
      "</script></body></html>");
  const std::string dom = twintag::testing::DumpDom(out / "gif.html", out / "profile");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-size=\"(\\d+)x(\\d+)\""))) << dom.substr(0, 400);
  EXPECT_GT(std::stoi(m[1]), 100);
  EXPECT_GT(std::stoi(m[2]), 100);
}

TEST_F(RunReport, Mp4IsWrittenWholeOrNotAtAll) {
  TempDir out;
  report::ReportOptions o = Options();
  o.video_path = out / "run.mp4";
  try {
    const report::ReportSummary s = report::WriteRunReport(o);
    EXPECT_GE(s.video_frames, 2);
    const std::string mp4 = twintag::testing::ReadText(o.video_path);
    ASSERT_GT(mp4.size(), 1000u);
    EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  } catch (const twintag::JobError& e) {
    // An OpenCV without an encoder: a clear error and no file.
    EXPECT_NE(std::string(e.what()).find(".gif"), std::string::npos);
    EXPECT_FALSE(fs::exists(o.video_path));
  }
  for (const auto& entry : fs::directory_iterator(out.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(RunReport, VideoNeedsSnapshots) {
  TempDir copy;
  fs::copy(Path("run"), copy / "run", fs::copy_options::recursive);
  fs::remove_all(copy / "run/snapshots");
  report::ReportOptions o = Options();
  o.run_dir = copy / "run";
  o.video_path = copy / "run.gif";
  EXPECT_THROW(report::WriteRunReport(o), InputError);
  EXPECT_FALSE(fs::exists(copy / "run.gif"));
}

}  // namespace
