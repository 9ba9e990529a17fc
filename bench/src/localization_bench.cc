// Google Benchmark for the localizer's hot paths (issue 5 targets):
// one AMCL update (motion + likelihood field + resampling) at 1k..100k
// particles and 60 beams, the scan refinement of one 180-beam scan from 3 cm
// / 1 deg off, the likelihood-field build on a 4000 x 4000 map
// and on the real Willow Garage map, and tag detection + dual-tag fix on a
// rendered 1280 x 720 image. Run through bench/localization.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "twintag/common/angles.h"
#include "twintag/common/dataset.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/particle_filter.h"
#include "twintag/localization/scan_refiner.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/mapping/map_io.h"
#include "twintag/sim/simulator.h"
#include "twintag/tagdb/bundle_adjustment.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::localization {
namespace {

namespace fs = std::filesystem;

// A warehouse-like map: outer walls and random rectangular racks.
mapping::OccupancyGrid SyntheticMap(int width, int height, uint64_t seed) {
  mapping::OccupancyGrid grid(width, height, 0.05, Pose2(0.0, 0.0, 0.0));
  std::fill(grid.mutable_cells().begin(), grid.mutable_cells().end(), mapping::kFree);
  for (int c = 0; c < width; ++c)
    grid.set(c, 0, mapping::kOccupied), grid.set(c, height - 1, mapping::kOccupied);
  for (int r = 0; r < height; ++r)
    grid.set(0, r, mapping::kOccupied), grid.set(width - 1, r, mapping::kOccupied);
  std::mt19937_64 rng(seed);
  const int racks = width * height / 4000;
  std::uniform_int_distribution<int> col(1, width - 40), row(1, height - 40), size(4, 38);
  for (int k = 0; k < racks; ++k) {
    const int c0 = col(rng), r0 = row(rng), w = size(rng), h = size(rng);
    for (int c = c0; c < c0 + w; ++c)
      grid.set(c, r0, mapping::kOccupied), grid.set(c, r0 + h, mapping::kOccupied);
    for (int r = r0; r < r0 + h; ++r)
      grid.set(c0, r, mapping::kOccupied), grid.set(c0 + w, r, mapping::kOccupied);
  }
  return grid;
}

LaserSpec Laser() {
  LaserSpec laser;
  laser.angle_min_rad = -2.35619449;
  laser.angle_increment_rad = 0.00872664626;
  laser.beams = 541;
  laser.range_min_m = 0.05;
  laser.range_max_m = 30.0;
  return laser;
}

// A scan from a pose by ray casting the grid (the beam model's caster).
Scan CastScan(const mapping::OccupancyGrid& grid, const Pose2& map_from_base) {
  const BeamModel caster(&grid, {});
  const LaserSpec laser = Laser();
  Scan scan;
  for (int i = 0; i < laser.beams; ++i) {
    const double r =
        caster.CastRay(map_from_base.translation(), map_from_base.yaw + laser.BearingOf(i), 30.0);
    scan.ranges_m.push_back(r >= 30.0 ? std::numeric_limits<float>::infinity() : static_cast<float>(r));
  }
  return scan;
}

void BM_AmclUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const mapping::OccupancyGrid grid = SyntheticMap(800, 600, 1);
  const DistanceField field = DistanceField::Build(grid, 2.0);
  AmclParams params;
  params.filter.min_particles = params.filter.max_particles = n;  // Fixed size: time per particle.
  params.filter.resample_ess_fraction = 1.0;                      // Resample every update.
  params.sensor.max_beams = 60;
  ParticleFilter filter(params, &grid, &field, 30.0);  // params' default drive: differential.
  std::mt19937_64 rng(2);
  const Pose2 truth(20.0, 15.0, 0.3);
  filter.InitGaussian(truth, Eigen::Vector3d(0.1, 0.1, 0.02).asDiagonal(), n, &rng);
  const Scan scan = CastScan(grid, truth);
  const ScanBeams beams = SelectBeams(scan, Laser(), {60, 0.05, 30.0});
  Pose2 odom;
  for (auto _ : state) {
    const Pose2 next = odom * Pose2(0.05, 0.0, 0.01);
    filter.Predict(odom, next, &rng);
    odom = next;
    const CorrectionSummary s = filter.Correct(beams, &rng);
    benchmark::DoNotOptimize(s);
  }
  state.counters["particles"] = n;
  state.counters["beams"] = static_cast<double>(beams.end_in_base.size());
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_AmclUpdate)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// The localizer's per-scan refinement (Newton on the bicubic closeness
// surface and the pose's information), 180 beams, from 3 cm / 1 deg off.
void BM_ScanRefine(benchmark::State& state) {
  const mapping::OccupancyGrid grid = SyntheticMap(800, 600, 1);
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ScanRefiner refiner(&field, ScanRefinerOptions());
  const Pose2 truth(20.0, 15.0, 0.3);
  const ScanBeams beams = SelectBeams(CastScan(grid, truth), Laser(), {180, 0.05, 30.0});
  const Pose2 start = truth * Pose2(0.03, -0.02, 0.017);
  int evaluations = 0;
  for (auto _ : state) {
    const RefineSummary r = refiner.Refine(beams, start);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["beams"] = static_cast<double>(beams.end_in_base.size());
  state.counters["passes"] = evaluations;
}
BENCHMARK(BM_ScanRefine)->Unit(benchmark::kMillisecond);

void BM_LikelihoodFieldBuild4000(benchmark::State& state) {
  const mapping::OccupancyGrid grid = SyntheticMap(4000, 4000, 3);
  size_t bytes = 0;
  for (auto _ : state) {
    const DistanceField field = DistanceField::Build(grid, 2.0);
    bytes = field.MemoryBytes();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes_per_cell"] = static_cast<double>(bytes) / (4000.0 * 4000.0);
}
BENCHMARK(BM_LikelihoodFieldBuild4000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_LikelihoodFieldBuildWillow(benchmark::State& state) {
  const char* data = std::getenv("TWINTAG_SHARED_DATA");
  const std::string path =
      std::string(data ? data : "../shared/data") + "/maps/willow-garage/willow-full-0.05.yaml";
  if (!fs::exists(path)) {
    state.SkipWithError(("no " + path).c_str());
    return;
  }
  const mapping::OccupancyGrid grid = mapping::ReadMap(path);
  size_t bytes = 0;
  for (auto _ : state) {
    const DistanceField field = DistanceField::Build(grid, 2.0);
    bytes = field.MemoryBytes();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["cells"] = static_cast<double>(grid.width()) * grid.height();
  state.counters["bytes_per_cell"] =
      static_cast<double>(bytes) / (static_cast<double>(grid.width()) * grid.height());
}
BENCHMARK(BM_LikelihoodFieldBuildWillow)->Unit(benchmark::kMillisecond);

// A rendered 1280 x 720 frame with the distance world's tag pair 2 m ahead.
struct TagFrame {
  cv::Mat gray;
  Dataset dataset;
  tagdb::TagDatabase database;
};

// Images of the distance world with the pair at 2 m and at 5 m (tags about
// 70 and 29 px across: the edge refinement and the pattern fit).
const std::map<int, TagFrame>& Frames() {
  static const std::map<int, TagFrame> frames = [] {
    std::map<int, TagFrame> out;
    const fs::path dir = fs::temp_directory_path() / ("twintag_bench_" + std::to_string(::getpid()));
    sim::SimulateOptions options;
    options.world_file = std::string(TWINTAG_SOURCE_DIR) + "/data/worlds/distance.yaml";
    options.variant = "fast";
    options.out_dir = (dir / "distance").string();
    options.progress = false;
    options.overwrite = true;
    sim::RunSimulation(options);
    const Dataset dataset = Dataset::Load(options.out_dir);
    const tagdb::TagDatabase database = tagdb::ReadTagDatabase(options.out_dir + "/truth/tags.yaml");
    tagdb::TagDetector detector({});
    for (const ImageRecord& image : dataset.images) {
      cv::Mat gray = cv::imread(dataset.PathOf(image.file), cv::IMREAD_GRAYSCALE);
      const auto detections = detector.Detect(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step));
      if (detections.size() != 2) continue;
      const auto o = MeasureTags(detections, *dataset.camera, dataset.info.camera->base_from_camera, database,
                                 0.16, {}, YawRateAt(dataset.odometry, image.t));
      if (o.size() != 2) continue;
      for (const int distance : {2, 5}) {
        if (!out.count(distance) && std::abs(o[0].distance_m - distance) < 0.2) {
          out[distance] = TagFrame{gray, dataset, database};
        }
      }
    }
    fs::remove_all(dir);
    return out;
  }();
  return frames;
}

const TagFrame& Frame(int distance_m = 2) {
  static const TagFrame none;
  const auto it = Frames().find(distance_m);
  return it == Frames().end() ? none : it->second;
}

void BM_TagDetectAndDualFix(benchmark::State& state) {
  const TagFrame& f = Frame();
  if (f.gray.empty()) {
    state.SkipWithError("no frame with the pair at 2 m");
    return;
  }
  tagdb::DetectorOptions options;
  options.decimate = static_cast<double>(state.range(0));
  const tagdb::TagDetector detector(options);
  for (auto _ : state) {
    const auto detections =
        detector.Detect(f.gray.data, f.gray.cols, f.gray.rows, static_cast<int>(f.gray.step));
    const auto observations = MeasureTags(detections, *f.dataset.camera,
                                          f.dataset.info.camera->base_from_camera, f.database, 0.16, {}, 0.0);
    const TagFix fix = BestTagFix(observations, f.database, {});
    benchmark::DoNotOptimize(fix);
    if (!fix.ok()) state.SkipWithError("no dual-tag fix");
  }
  state.counters["width"] = f.gray.cols;
  state.counters["height"] = f.gray.rows;
}
BENCHMARK(BM_TagDetectAndDualFix)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// Detection alone at full resolution, with the library's corners (0), our
// sub-pixel corners (1), and those plus the 2x enlarged search (2), with the
// pair at 2 m (edge refinement) and 5 m (pattern fit): what the survey pays
// per image.
void BM_TagDetectCorners(benchmark::State& state) {
  const TagFrame& f = Frame(static_cast<int>(state.range(0)));
  if (f.gray.empty()) {
    state.SkipWithError("no frame with the pair at that distance");
    return;
  }
  tagdb::DetectorOptions options;
  options.refine_corners = state.range(1) != 0;
  options.upsample = state.range(1) == 2 ? 2 : 1;
  const tagdb::TagDetector detector(options, *f.dataset.camera);
  int found = 0;
  for (auto _ : state) {
    const auto detections =
        detector.Detect(f.gray.data, f.gray.cols, f.gray.rows, static_cast<int>(f.gray.step));
    found = static_cast<int>(detections.size());
    benchmark::DoNotOptimize(detections);
  }
  state.counters["tags"] = found;
}
BENCHMARK(BM_TagDetectCorners)
    ->ArgNames({"m", "corners"})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Args({5, 0})
    ->Args({5, 1})
    ->Args({5, 2})
    ->Unit(benchmark::kMillisecond);

// The survey's bundle adjustment: 100 tags on the walls of a 20 x 20 m hall,
// 2000 detections from cameras along a loop, 0.3 px corner noise, every
// tag started 5 cm / 3 deg off.
void BM_BundleAdjust100Tags(benchmark::State& state) {
  CameraModel camera = CameraFromDiagonalFov(1280, 720, RadFromDeg(78.0));
  camera.distortion = {0.09, -0.2, 0.0008, -0.0005, 0.08};
  std::mt19937_64 rng(5);
  std::map<int, Eigen::Isometry3d> truth, initial;
  std::map<int, double> sizes;
  for (int id = 0; id < 100; ++id) {
    const double along = -9.0 + 18.0 * (id % 25) / 24.0;
    const int wall = id / 25;
    const double yaw = wall * kPi / 2;  // Walls facing the centre.
    Eigen::Matrix3d face;               // Tag z toward the centre, y up.
    face << 0, 0, -1, -1, 0, 0, 0, 1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix() * face;
    t.translation() =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix() * Eigen::Vector3d(10.0, along, 0.6);
    truth[id] = t;
    Eigen::Isometry3d p = t;
    p.translation() += Eigen::Vector3d(0.03, -0.03, 0.03);
    p.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 1, 1).normalized()).matrix() * p.linear();
    initial[id] = p;
    sizes[id] = 0.16;
  }
  std::vector<tagdb::CornerObservation> observations;
  std::normal_distribution<double> noise(0.0, 0.3);
  const auto corners = tagdb::TagCornersInTag(0.16);
  for (int v = 0; observations.size() < 2000 && v < 100000; ++v) {
    const int id = v % 100;
    const Eigen::Isometry3d& tag = truth[id];
    // A camera 2-4 m in front of the tag, looking at it from up to 30 deg aside.
    const double distance = 2.0 + 2.0 * ((v * 7) % 10) / 10.0;
    const double aside = (((v * 13) % 11) - 5) * 0.1;
    const Eigen::Vector3d normal = tag.linear().col(2);
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(normal).normalized();
    Eigen::Vector3d position =
        tag.translation() + distance * (std::cos(aside) * normal + std::sin(aside) * side);
    position.z() = 0.45;
    const Eigen::Vector3d forward = (tag.translation() - position).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d map_from_camera = Eigen::Isometry3d::Identity();
    map_from_camera.linear().col(0) = right;
    map_from_camera.linear().col(1) = forward.cross(right);
    map_from_camera.linear().col(2) = forward;
    map_from_camera.translation() = position;
    tagdb::CornerObservation o;
    o.tag_id = id;
    o.map_from_camera = map_from_camera;
    bool visible = true;
    for (int k = 0; k < 4; ++k) {
      const auto px = camera.Project(map_from_camera.inverse() * tag * corners[k]);
      if (!px || !camera.Contains(*px)) visible = false;
      if (px) o.corners_px[k] = *px + Eigen::Vector2d(noise(rng), noise(rng));
    }
    if (visible) observations.push_back(o);
  }
  for (auto _ : state) {
    const tagdb::BundleAdjustmentSummary s = tagdb::AdjustTags(observations, initial, sizes, camera, {});
    benchmark::DoNotOptimize(s);
    if (s.status != tagdb::BundleStatus::kOk || s.tags.size() != 100)
      state.SkipWithError("bundle adjustment failed");
  }
  state.counters["detections"] = static_cast<double>(observations.size());
}
BENCHMARK(BM_BundleAdjust100Tags)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twintag::localization

BENCHMARK_MAIN();
