// Each experiment's fast variant must show the paper's qualitative result.
// The bounds are set from measured runs (seed 1, `twintag experiment NAME
// --fast --seeds 1`) with margin; see the experiment tables in docs/measurements.md.

#include "twintag/experiments/experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/report/gnuplot.h"

namespace fs = std::filesystem;
namespace ex = twintag::experiments;
using twintag::testing::TempDir;

namespace {

// Measured on the fast variants: proposed P1 error 6 mm (factory), classic
// P1 variance 27 m^2 (factory) and 7.8 m^2 (trap).
constexpr double kProposedErrorM = 0.05;
constexpr double kClassicUnsureVarM2 = 1.0;

ex::ExperimentSummary RunFast(const std::string& name, const TempDir& dir,
                              const std::string& inputs = "truth") {
  ex::ExperimentOptions o;
  o.inputs = inputs;
  o.name = name;
  o.out_dir = dir / "out";
  o.seeds = 1;
  o.fast = true;
  o.progress = false;
  o.world_file = twintag::testing::SourceDir() + "/data/worlds/" + name + ".yaml";
  return ex::RunExperiment(o);
}

const ex::StartupMethodResult& Method(const ex::ExperimentSummary& s, const std::string& name) {
  for (const auto& m : s.startup)
    if (m.method == name) return m;
  throw std::runtime_error("no method " + name);
}

void ExpectFiles(const TempDir& dir, const ex::ExperimentSummary& s) {
  for (const std::string& f : s.files) EXPECT_TRUE(fs::exists(dir / ("out/" + f))) << f;
  EXPECT_TRUE(fs::exists(dir / "out/results.md"));
}

class Experiment : public ::testing::Test {
 protected:
  void SetUp() override {
    if (twintag::report::GnuplotVersion().empty())
      GTEST_SKIP() << "gnuplot is not installed (scripts/install-deps.sh installs gnuplot-nox)";
  }
  TempDir dir_;
};

TEST_F(Experiment, FactoryProposedConvergesAtFirstSightingWithFewerParticles) {
  const ex::ExperimentSummary s = RunFast("factory", dir_);
  EXPECT_EQ(s.status, ex::ExperimentStatus::kReproduced);
  const auto& classic = Method(s, "classic");
  const auto& proposed = Method(s, "proposed");
  ASSERT_EQ(proposed.converged, 1);
  ASSERT_EQ(proposed.first_sighting_s.size(), 1u);
  EXPECT_NEAR(proposed.convergence_s[0], proposed.first_sighting_s[0], 1.0);
  ASSERT_EQ(proposed.path_points.size(), 3u);  // P1-P3 in the fast variant.
  for (const auto& p : proposed.path_points) {
    EXPECT_LT(p.error_m, kProposedErrorM);
    EXPECT_EQ(p.correct_share, 1.0);
    EXPECT_LT(p.particles, classic.path_points.front().particles);
  }
  // Classic (LiDAR only, uniform start) is still spread out at P1.
  EXPECT_GT(classic.path_points.front().var_x, kClassicUnsureVarM2);
  EXPECT_EQ(classic.path_points.front().correct_share, 0.0);
  EXPECT_GE(classic.path_points.front().particles, 500);
  ExpectFiles(dir_, s);
}

TEST_F(Experiment, TrapProposedIsRightWhereClassicIsNotSure) {
  const ex::ExperimentSummary s = RunFast("trap", dir_);
  EXPECT_EQ(s.status, ex::ExperimentStatus::kReproduced);
  const auto& classic = Method(s, "classic");
  const auto& proposed = Method(s, "proposed");
  ASSERT_FALSE(proposed.path_points.empty());
  for (size_t i = 0; i < proposed.path_points.size(); ++i) {
    EXPECT_EQ(proposed.path_points[i].correct_share, 1.0) << "P" << i + 1;
    EXPECT_LT(proposed.path_points[i].error_m, kProposedErrorM) << "P" << i + 1;
  }
  const auto& c1 = classic.path_points.front();
  EXPECT_EQ(c1.correct_share, 0.0);
  EXPECT_GT(c1.var_x + c1.var_y, kClassicUnsureVarM2);
  ExpectFiles(dir_, s);
}

TEST_F(Experiment, DistanceDualGrowsLessThanSingle) {
  const ex::ExperimentSummary s = RunFast("distance", dir_);
  EXPECT_EQ(s.status, ex::ExperimentStatus::kReproduced);
  double single_5 = 0, dual_5 = 0, single_yaw_5 = 0, dual_yaw_5 = 0;
  int distances = 0;
  for (const auto& r : s.distance) {
    if (r.method == "dual") ++distances;
    if (r.distance_m != 5) continue;
    (r.method == "single" ? single_5 : dual_5) = std::hypot(r.rms_x_m, r.rms_y_m);
    (r.method == "single" ? single_yaw_5 : dual_yaw_5) = r.rms_yaw_deg;
  }
  EXPECT_EQ(distances, 5);  // 1-5 m.
  // Measured at 5 m: dual 63 mm / 0.69 deg, single 297 mm / 3.3 deg.
  EXPECT_LT(dual_5, 0.5 * single_5);
  EXPECT_LT(dual_yaw_5, 0.5 * single_yaw_5);
  ExpectFiles(dir_, s);
}

TEST_F(Experiment, MultitagLeastSquaresBeatsEveryPair) {
  const ex::ExperimentSummary s = RunFast("multitag", dir_);
  EXPECT_EQ(s.status, ex::ExperimentStatus::kReproduced);
  double lsq = 0, best_pair = 1e9;
  int pairs = 0;
  for (const auto& r : s.multitag) {
    if (r.method.rfind("pair", 0) == 0) {
      ++pairs;
      best_pair = std::min(best_pair, r.rms_position_m);
    } else {
      lsq = r.rms_position_m;
      EXPECT_GT(r.fixes, 10);
    }
  }
  EXPECT_EQ(pairs, 6);  // Every pair of the four tags.
  EXPECT_LT(lsq, best_pair);
  ExpectFiles(dir_, s);
}

// End to end: the recording mapped by the map builder and its tags surveyed,
// then the same multitag runs on those. Measured (seed 1): least squares
// 7.6 mm RMS, best pair 14.4 mm (on the truth: 3.0 / 12.4 mm).
constexpr double kEndToEndLeastSquaresM = 0.012;

TEST_F(Experiment, EndToEndMultitagOnTheSlamMapAndSurveyedTags) {
  const ex::ExperimentSummary s = RunFast("multitag", dir_, "pipeline");
  EXPECT_EQ(s.status, ex::ExperimentStatus::kReproduced);
  double lsq = 1e9, best_pair = 1e9;
  for (const auto& r : s.multitag) {
    if (r.method.rfind("pair", 0) == 0) {
      best_pair = std::min(best_pair, r.rms_position_m);
    } else {
      lsq = r.rms_position_m;
    }
  }
  std::printf("end to end: least squares %.1f mm, best pair %.1f mm\n", lsq * 1e3, best_pair * 1e3);
  EXPECT_LT(lsq, best_pair);
  EXPECT_LT(lsq, kEndToEndLeastSquaresM);
  EXPECT_TRUE(fs::exists(dir_ / "out/seed_1/commissioned/map/map.yaml"));
  EXPECT_TRUE(fs::exists(dir_ / "out/seed_1/commissioned/tags.yaml"));
  std::ifstream results(dir_ / "out/results.md");
  const std::string text((std::istreambuf_iterator<char>(results)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Inputs: end to end"), std::string::npos);
  EXPECT_NE(text.find("--inputs pipeline"), std::string::npos);
}

TEST(ExperimentOptions, RejectsUnknownNamesAndSeeds) {
  ex::ExperimentOptions o;
  o.name = "kitchen";
  o.out_dir = "x";
  EXPECT_NE(o.Check().find("unknown experiment"), std::string::npos);
  o.name = "trap";
  o.seeds = 0;
  EXPECT_NE(o.Check(), "");
  EXPECT_THROW(ex::RunExperiment(o), twintag::InputError);
  o.seeds = 1;
  o.inputs = "surveyed";
  EXPECT_NE(o.Check().find("--inputs must be truth or pipeline"), std::string::npos);
}

}  // namespace
