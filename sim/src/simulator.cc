#include "twintag/sim/simulator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "twintag/common/atomic_output.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/common/truth_kidnaps.h"
#include "twintag/mapping/map_io.h"
#include "twintag/sim/camera_renderer.h"
#include "twintag/sim/lidar_simulator.h"
#include "twintag/sim/odometry_model.h"
#include "twintag/sim/scene.h"
#include "twintag/sim/trajectory_generator.h"
#include "twintag/sim/truth_map.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::sim {

namespace fs = std::filesystem;

namespace {

// Independent, reproducible random streams per sensor and per image.
uint64_t StreamSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + stream * 0xbf58476d1ce4e5b9ULL + 0x94d049bb133111ebULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

enum Stream : uint64_t { kOdometryStream = 1, kLaserStream = 2, kImageStreamBase = 1000 };

std::vector<Eigen::Vector2d> FreeSeeds(const World& world) {
  std::vector<Eigen::Vector2d> seeds{world.robot.start.translation()};
  for (const Waypoint& w : world.robot.path) seeds.push_back(w.position);
  return seeds;
}

void CheckClearance(const World& world, const TruthTrajectory& truth) {
  if (world.robot.radius_m <= 0.0) return;
  const std::vector<Segment2> segments = ObstacleSegments(world, 0.0);
  const auto footprints = ObstacleFootprints(world, 0.0);
  for (size_t i = 0; i < truth.samples.size(); i += 20) {
    const Eigen::Vector2d p = truth.samples[i].map_from_base.translation();
    for (const Segment2& s : segments) {
      const Eigen::Vector2d d = s.b - s.a;
      const double u = std::clamp((p - s.a).dot(d) / std::max(1e-12, d.squaredNorm()), 0.0, 1.0);
      const double distance = (s.a + u * d - p).norm();
      if (distance < world.robot.radius_m) {
        char buffer[200];
        std::snprintf(buffer, sizeof(buffer),
                      "the robot (radius %.2f m) hits an obstacle at (%.2f, %.2f) at t = %.1f s; "
                      "move the waypoints or reduce robot.radius",
                      world.robot.radius_m, p.x(), p.y(), truth.samples[i].t);
        throw InputError({world.source_file, 0, "robot.path"}, buffer);
      }
    }
  }
}

tagdb::TagDatabase TruthTags(const World& world, const Scene& scene) {
  tagdb::TagDatabase db;
  db.family = world.tags.family;
  for (const SceneTag& tag : scene.tags) {
    tagdb::TagRecord record;
    record.id = tag.id;
    record.size_m = tag.size_m;
    record.map_from_tag = tag.map_from_tag;
    db.tags.push_back(record);
  }
  for (const TruthPair& pair : scene.pairs) db.pairs.emplace_back(pair.a, pair.b);
  return db;
}

DatasetInfo MakeInfo(const World& world) {
  DatasetInfo info;
  info.name = world.name;
  info.drive = world.robot.drive;
  info.laser = world.laser.spec;
  if (world.camera.enabled) {
    CameraMount mount;
    mount.intrinsics_file = "camera.yaml";
    mount.base_from_camera = world.camera.base_from_camera;
    info.camera = mount;
  }
  info.tags = world.tags;
  return info;
}

struct RenderedFrame {
  std::vector<TagProjection> projections;
};

// Odometry from the truth with the world's noise, and the ground truth at
// the odometry's times.
void WriteOdometryAndTruth(const World& world, const TruthTrajectory& truth, int seed,
                           const fs::path& staging, SimulationSummary* summary) {
  std::mt19937_64 odometry_rng(StreamSeed(seed, kOdometryStream));
  const std::vector<OdomSample> odometry =
      SimulateOdometry(truth, world.odometry, world.robot.drive, odometry_rng);
  WriteOdometry((staging / "odom.csv").string(), odometry);
  summary->files.push_back("odom.csv");
  std::vector<TimedPose2> groundtruth;
  groundtruth.reserve(odometry.size());
  for (const OdomSample& s : odometry) groundtruth.push_back({s.t, truth.PoseAt(s.t)});
  WriteTum((staging / "groundtruth.tum").string(), groundtruth);
  summary->files.push_back("groundtruth.tum");
  summary->odometry_samples = static_cast<int>(odometry.size());
  // Odometry starts at identity; compare in the start frame.
  const Pose2 start = truth.samples.front().map_from_base;
  const Pose2 truth_in_start = start.inverse() * truth.samples.back().map_from_base;
  const Pose2 odom_end = odometry.back().odom_from_base;
  summary->final_odometry_error_m = (truth_in_start.translation() - odom_end.translation()).norm();
}

void WriteLidar(const World& world, const TruthTrajectory& truth, int seed, const fs::path& staging,
                SimulationSummary* summary) {
  const LidarSimulator lidar(world, world.laser);
  std::mt19937_64 laser_rng(StreamSeed(seed, kLaserStream));
  std::vector<Scan> scans;
  for (long k = 0;; ++k) {
    const double t = k / world.laser.rate_hz;
    if (t > truth.duration() + 1e-9) break;
    scans.push_back(lidar.Simulate(t, truth.PoseAt(t), laser_rng));
  }
  WriteScans((staging / "scans.csv").string(), scans, world.laser.spec.beams);
  summary->files.push_back("scans.csv");
  summary->scans = static_cast<int>(scans.size());
}

std::vector<ImageRecord> ImageSchedule(const World& world, const TruthTrajectory& truth) {
  std::vector<ImageRecord> images;
  for (long k = 0;; ++k) {
    const double t = world.camera.time_offset_s + k / world.camera.rate_hz;
    if (t > truth.duration() + 1e-9) break;
    char name[64];
    std::snprintf(name, sizeof(name), "images/%06ld.%s", k, world.camera.image_format.c_str());
    images.push_back({t, name});
  }
  return images;
}

// Renders and writes every image on `threads` threads; each image draws
// from its own seeded stream, so the output does not depend on the thread
// count. The first failure stops the others and is rethrown.
std::vector<RenderedFrame> RenderImages(const World& world, const Scene& scene, const TruthTrajectory& truth,
                                        const std::vector<ImageRecord>& images, int seed, unsigned threads,
                                        bool show_progress, const fs::path& staging) {
  const CameraRenderer renderer(scene, world.camera);
  std::vector<RenderedFrame> frames(images.size());
  std::atomic<size_t> next{0};
  std::atomic<long> done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> failed{false};
  const std::vector<int> params = world.camera.image_format == "png"
                                      ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 3}
                                      : std::vector<int>{cv::IMWRITE_JPEG_QUALITY, world.camera.jpeg_quality};
  Progress progress("rendering", static_cast<long>(images.size()), show_progress);
  auto worker = [&]() {
    try {
      for (size_t k = next++; k < images.size(); k = next++) {
        const double t = images[k].t;
        const TruthSample& sample = truth.SampleAt(t);
        const Eigen::Isometry3d map_from_camera =
            truth.PoseAt(t).ToIsometry3() * world.camera.base_from_camera;
        std::mt19937_64 rng(StreamSeed(seed, kImageStreamBase + k));
        const ImageEffects effects = renderer.DrawEffects(sample.yaw_rate_radps, rng);
        const GrayImage image = renderer.Render(map_from_camera, effects, rng, &frames[k].projections);
        const cv::Mat mat(image.height, image.width, CV_8U, const_cast<uint8_t*>(image.pixels.data()));
        const std::string path = (staging / images[k].file).string();
        if (!cv::imwrite(path, mat, params)) throw JobError("cannot write " + path);
        ++done;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
      next = images.size();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < threads; ++i) pool.emplace_back(worker);
  while (done < static_cast<long>(images.size()) && !failed) {
    progress.Update(done);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  progress.Finish();
  return frames;
}

// truth/tag_corners.csv: every visible tag's true corners in every image.
int WriteTagCorners(const std::string& path, const std::vector<ImageRecord>& images,
                    const std::vector<RenderedFrame>& frames) {
  int sightings = 0;
  WriteFileAtomically(path, [&](std::ostream& stream) {
    stream << "t,file,id,distance,u0,v0,u1,v1,u2,v2,u3,v3\n";
    char buffer[256];
    for (size_t k = 0; k < images.size(); ++k) {
      for (const TagProjection& p : frames[k].projections) {
        if (!p.visible) continue;
        ++sightings;
        std::snprintf(buffer, sizeof(buffer), "%.6f,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                      images[k].t, images[k].file.c_str(), p.id, p.distance_m, p.corners_px[0].x(),
                      p.corners_px[0].y(), p.corners_px[1].x(), p.corners_px[1].y(), p.corners_px[2].x(),
                      p.corners_px[2].y(), p.corners_px[3].x(), p.corners_px[3].y());
        stream << buffer;
      }
    }
  });
  return sightings;
}

void WriteCamera(const World& world, const Scene& scene, const TruthTrajectory& truth, int seed,
                 const SimulateOptions& options, const fs::path& staging, SimulationSummary* summary) {
  WriteCameraYaml((staging / "camera.yaml").string(), world.camera.model);
  summary->files.push_back("camera.yaml");
  fs::create_directories(staging / "images");
  const std::vector<ImageRecord> images = ImageSchedule(world, truth);
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                               : std::max(1u, std::thread::hardware_concurrency());
  const std::vector<RenderedFrame> frames =
      RenderImages(world, scene, truth, images, seed, threads, options.progress, staging);
  WriteImageIndex((staging / "images.csv").string(), images);
  summary->files.push_back("images.csv");
  summary->files.push_back("images/ (" + std::to_string(images.size()) + " " + world.camera.image_format +
                           ")");
  summary->tag_sightings = WriteTagCorners((staging / "truth" / "tag_corners.csv").string(), images, frames);
  summary->files.push_back("truth/tag_corners.csv");
  summary->images = static_cast<int>(images.size());
}

// The truth folder: tags, map, kidnaps, stops, and how it was simulated.
void WriteTruth(const World& world, const Scene& scene, const TruthTrajectory& truth,
                const mapping::OccupancyGrid& truth_map, int seed, const SimulateOptions& options,
                const fs::path& staging, SimulationSummary* summary) {
  const auto record = [&](const std::string& relative) { summary->files.push_back(relative); };
  const tagdb::TagDatabase truth_tags = TruthTags(world, scene);
  tagdb::WriteTagDatabase((staging / "truth" / "tags.yaml").string(), truth_tags);
  record("truth/tags.yaml");
  summary->tags = static_cast<int>(truth_tags.tags.size());
  summary->pairs = static_cast<int>(truth_tags.pairs.size());
  mapping::WriteMap((staging / "truth" / "map.yaml").string(), truth_map);
  record("truth/map.yaml");
  record("truth/map.pgm");
  std::vector<KidnapInterval> kidnaps;
  for (const Kidnap& k : truth.kidnaps) kidnaps.push_back({k.t_start, k.t_end});
  WriteKidnaps((staging / "truth" / "kidnaps.csv").string(), kidnaps);
  record("truth/kidnaps.csv");
  WriteFileAtomically((staging / "truth" / "stops.csv").string(), [&](std::ostream& stream) {
    stream << "waypoint,t_arrive,t_leave,x,y,yaw\n";
    char buffer[160];
    for (const PathStop& p : truth.stops) {
      std::snprintf(buffer, sizeof(buffer), "%d,%.6f,%.6f,%.4f,%.4f,%.5f\n", p.waypoint, p.t_arrive,
                    p.t_leave, p.map_from_base.x, p.map_from_base.y, p.map_from_base.yaw);
      stream << buffer;
    }
  });
  record("truth/stops.csv");
  summary->kidnaps = static_cast<int>(truth.kidnaps.size());
  std::ostringstream note;
  note << "world: " << fs::absolute(world.source_file).string() << "\n"
       << "variant: " << (options.variant.empty() ? "none" : options.variant) << "\n"
       << "seed: " << seed << "\n";
  WriteStringAtomically((staging / "truth" / "simulation.yaml").string(), note.str());
  fs::copy_file(world.source_file, staging / "truth" / "world.yaml");
  record("truth/simulation.yaml");
  record("truth/world.yaml");
}

}  // namespace

std::string SimulateOptions::Check() const {
  if (world_file.empty()) return "a world file is required";
  if (out_dir.empty()) return "--out is required";
  if (threads < 0) return "--threads must be >= 0";
  if (!(map_resolution_m > 0.0)) return "the map resolution must be positive";
  return "";
}

SimulationSummary RunSimulation(const SimulateOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  World world = ReadWorld(options.world_file, options.variant);
  if (!options.render_images) world.camera.enabled = false;
  const int seed = options.seed.value_or(world.default_seed);

  SimulationSummary summary;
  summary.world_name = world.name;
  summary.seed = seed;
  summary.out_dir = options.out_dir;

  const TruthTrajectory truth = GenerateTrajectory(world.robot, world.source_file);
  CheckClearance(world, truth);
  const Scene scene = Scene::Build(world);
  // Before the long sensor work, so a world too large to rasterise fails fast.
  const mapping::OccupancyGrid truth_map =
      RasterizeTruthMap(world, options.map_resolution_m, FreeSeeds(world));
  summary.duration_s = truth.duration();
  for (size_t i = 1; i < truth.samples.size(); ++i) {
    if (!truth.samples[i].teleported) {
      summary.path_length_m +=
          (truth.samples[i].map_from_base.translation() - truth.samples[i - 1].map_from_base.translation())
              .norm();
    }
  }

  AtomicDirectory out(options.out_dir, options.overwrite);
  const fs::path staging(out.staging_path());
  fs::create_directories(staging / "truth");
  WriteOdometryAndTruth(world, truth, seed, staging, &summary);
  WriteLidar(world, truth, seed, staging, &summary);
  if (world.camera.enabled) WriteCamera(world, scene, truth, seed, options, staging, &summary);
  WriteDatasetInfo((staging / "dataset.yaml").string(), MakeInfo(world));
  summary.files.push_back("dataset.yaml");
  WriteTruth(world, scene, truth, truth_map, seed, options, staging, &summary);
  out.Commit();
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

}  // namespace twintag::sim
