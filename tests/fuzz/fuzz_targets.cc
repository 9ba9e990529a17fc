#include "fuzz_targets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/mounting_file.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/image_times.h"
#include "twintag/common/trajectory.h"
#include "twintag/evaluation/relations.h"
#include "twintag/live/param_readers.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/mapping/carmen_import.h"
#include "twintag/mapping/map_io.h"
#include "twintag/qa/validation.h"
#include "twintag/replay/run_folder.h"
#include "twintag/rosbag_io/bag_import.h"
#include "twintag/rosmsg/cdr_messages.h"
#include "twintag/sim/world.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::fuzz {

namespace fs = std::filesystem;

namespace {

// A private scratch folder per process, reused across inputs.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("twintag-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const fs::path path = Scratch() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

template <typename F>
void ExpectOnlyInputErrors(F&& parse) {
  try {
    parse();
  } catch (const InputError&) {
    // Rejected with a message: the expected outcome for bad input.
  }
}

void World(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("world.yaml", d, n);
  ExpectOnlyInputErrors([&] { sim::ReadWorld(path); });
  ExpectOnlyInputErrors([&] { sim::ReadWorld(path, "fast"); });
}

void DatasetYaml(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("dataset.yaml", d, n);
  ExpectOnlyInputErrors([&] { ReadDatasetInfo(path); });
}

void OdomCsv(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("odom.csv", d, n);
  ExpectOnlyInputErrors([&] { ReadOdometry(path); });
}

void ScansCsv(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("scans.csv", d, n);
  ExpectOnlyInputErrors([&] { ReadScans(path, 3); });
}

void ImagesCsv(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("images.csv", d, n);
  ExpectOnlyInputErrors([&] { ReadImageIndex(path, Scratch().string(), /*check_files=*/true); });
}

void CameraYaml(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("camera.yaml", d, n);
  ExpectOnlyInputErrors([&] { ReadCameraYaml(path); });
}

void TagDb(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("tags.yaml", d, n);
  ExpectOnlyInputErrors([&] { tagdb::ReadTagDatabase(path); });
}

// First byte picks which file is fuzzed; the other is a small valid one.
void Map(const uint8_t* d, size_t n) {
  if (n == 0) return;
  static const std::string kYaml = "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  static const std::string kPgm = std::string("P5\n2 2\n255\n") + std::string(4, '\xfe');
  const bool fuzz_pgm = d[0] & 1;
  const std::string yaml =
      fuzz_pgm ? WriteInput("map.yaml", reinterpret_cast<const uint8_t*>(kYaml.data()), kYaml.size())
               : WriteInput("map.yaml", d + 1, n - 1);
  if (fuzz_pgm) {
    WriteInput("map.pgm", d + 1, n - 1);
  } else {
    WriteInput("map.pgm", reinterpret_cast<const uint8_t*>(kPgm.data()), kPgm.size());
  }
  ExpectOnlyInputErrors([&] { mapping::ReadMap(yaml); });
}

void Carmen(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("log.clf", d, n);
  mapping::CarmenImportOptions options;
  options.overwrite = true;
  ExpectOnlyInputErrors([&] { mapping::ImportCarmen(path, (Scratch() / "carmen-out").string(), options); });
  options.skip_bad_lines = true;
  ExpectOnlyInputErrors([&] { mapping::ImportCarmen(path, (Scratch() / "carmen-out").string(), options); });
}

void Tum(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("poses.tum", d, n);
  ExpectOnlyInputErrors([&] { ReadTum(path); });
}

void ImageTimes(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("image_times.csv", d, n);
  ExpectOnlyInputErrors([&] {
    const auto times = ReadImageTimes(path);
    ImageTime(times, path, "images/000000.png");
  });
}

void AprilGridFile(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("aprilgrid.yaml", d, n);
  ExpectOnlyInputErrors([&] {
    const calib::AprilGrid grid = calib::ReadAprilGrid(path);
    for (int id = 0; id < grid.num_tags(); ++id) grid.CornerInGrid(id, 2);
  });
}

void MountingFile(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("extrinsics.yaml", d, n);
  ExpectOnlyInputErrors([&] { calib::ReadBaseFromCamera(path); });
}

void Relations(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("r.relations", d, n);
  ExpectOnlyInputErrors([&] {
    const auto relations = evaluation::ReadRelations(path);
    evaluation::RelationsOptions options;
    options.skip_missing = true;
    const std::vector<TimedPose2> poses{{relations.front().t1, {}}, {relations.front().t2, {1, 0, 0}}};
    evaluation::EvaluateRelations(poses, relations, options);
  });
}

void PairsFile(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("pairs.yaml", d, n);
  tagdb::TagDatabase db;
  for (int id = 0; id < 10; ++id) {
    tagdb::TagRecord t;
    t.id = id;
    db.tags.push_back(t);
  }
  ExpectOnlyInputErrors([&] { tagdb::ReadPairsFile(path, db); });
}

void ValidateOptionsFile(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("validate.yaml", d, n);
  ExpectOnlyInputErrors([&] { qa::ReadValidationOptions(path); });
}

void AmclParamsFile(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("amcl.yaml", d, n);
  ExpectOnlyInputErrors([&] { live::ReadAmclParamsFile(path); });
}

// A localize run folder read back by the report: the first byte picks the
// file that gets the fuzzed bytes, the others stay valid.
void RunFolderFiles(const uint8_t* d, size_t n) {
  if (n == 0) return;
  const fs::path dir = Scratch() / "run";
  fs::create_directories(dir / "snapshots");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
  };
  write("summary.json",
        "{\"format\": \"twintag-run\", \"version\": 1, \"tag_fixes\": {\"ok\": 1}, \"update_ms\": "
        "{\"median\": 1}}");
  write("poses.tum", "0.5 1 2 0 0 0 0 1\n");
  write("diagnostics.csv",
        "t,particles,var_x,var_y,var_yaw,state,init_source,sigma_major,sigma_minor,degraded\n"
        "0.5,10,0.1,0.1,0.01,tracking,tags,0.2,0.01,1\n");
  write("tag_fixes.csv",
        "t,method,status,decision,x,y,yaw,tags,fit,reason\n0.5,dual,ok,initialized,1,2,0,1 2,0.9,\n");
  write("snapshots/update_000001.csv", "# t=0.5\nx,y,yaw,weight\n1,2,0,0.1\n");
  static const char* kFiles[] = {"summary.json", "diagnostics.csv", "tag_fixes.csv", "poses.tum",
                                 "snapshots/update_000001.csv"};
  write(kFiles[d[0] % 5], std::string(reinterpret_cast<const char*>(d + 1), n - 1));
  ExpectOnlyInputErrors([&] {
    const replay::RunFolder run = replay::ReadRunFolder(dir.string());
    for (const replay::SnapshotFile& f : run.snapshots) replay::ReadSnapshot(f.path);
  });
}

// The bytes as a ROS 2 recording through the whole import: MCAP records,
// chunks (none, zstd, lz4), CRCs, then every CDR message decoded.
void RosbagImport(const std::string& file, const uint8_t* d, size_t n) {
  const std::string path = WriteInput(file, d, n);
  rosbag_io::RosbagImportOptions options;
  options.progress = false;
  options.overwrite = true;
  options.threads = 1;
  ExpectOnlyInputErrors([&] { rosbag_io::ImportRosbag(path, (Scratch() / "bag2-out").string(), options); });
}
void Mcap(const uint8_t* d, size_t n) { RosbagImport("in.mcap", d, n); }
// A .db3 through sqlite3 and the import: a damaged database, a missing
// table, a topic id without its topic, a lying CDR length.
void Sqlite(const uint8_t* d, size_t n) { RosbagImport("in.db3", d, n); }

// The bytes as each message type's CDR: a CdrError or a message, never a
// crash, a read past the buffer or a huge allocation. The first byte picks
// the type.
void Cdr(const uint8_t* d, size_t n) {
  if (n < 1) return;
  const uint8_t* m = d + 1;
  const size_t size = n - 1;
  try {
    switch (d[0] % 10) {
      case 0:
        rosmsg::DecodeCdr<rosmsg::LaserScan>(m, size);
        break;
      case 1:
        rosmsg::DecodeCdr<rosmsg::Image>(m, size);
        break;
      case 2:
        rosmsg::DecodeCdr<rosmsg::CompressedImage>(m, size);
        break;
      case 3:
        rosmsg::DecodeCdr<rosmsg::CameraInfo>(m, size);
        break;
      case 4:
        rosmsg::DecodeCdr<rosmsg::Odometry>(m, size);
        break;
      case 5:
        rosmsg::DecodeCdr<rosmsg::OccupancyGrid>(m, size);
        break;
      case 6:
        rosmsg::DecodeCdr<rosmsg::TFMessage>(m, size);
        break;
      case 7:
        rosmsg::DecodeCdr<rosmsg::TransformStamped>(m, size);
        break;
      case 8:
        rosmsg::DecodeCdr<rosmsg::PoseStamped>(m, size);
        break;
      default:
        rosmsg::DecodeCdr<rosmsg::PoseWithCovarianceStamped>(m, size);
        break;
    }
  } catch (const rosmsg::CdrError&) {
  }
}

#ifdef TWINTAG_WITH_ROS
// The bytes as a bag file through the whole import (Debian's librosbag
// parses the records; twintag handles every message it hands back).
void Rosbag(const uint8_t* d, size_t n) {
  const std::string path = WriteInput("in.bag", d, n);
  rosbag_io::RosbagImportOptions options;
  options.progress = false;
  options.overwrite = true;
  options.threads = 1;
  ExpectOnlyInputErrors([&] { rosbag_io::ImportRosbag(path, (Scratch() / "bag-out").string(), options); });
}
#endif

}  // namespace

const std::vector<NamedTarget>& AllTargets() {
  static const std::vector<NamedTarget> targets = {
      {"world", &World},
      {"dataset_yaml", &DatasetYaml},
      {"odom_csv", &OdomCsv},
      {"scans_csv", &ScansCsv},
      {"images_csv", &ImagesCsv},
      {"camera_yaml", &CameraYaml},
      {"tagdb", &TagDb},
      {"map", &Map},
      {"carmen", &Carmen},
      {"tum", &Tum},
      {"relations", &Relations},
      {"image_times", &ImageTimes},
      {"aprilgrid", &AprilGridFile},
      {"mounting", &MountingFile},
      {"amcl_params", &AmclParamsFile},
      {"pairs", &PairsFile},
      {"validate_options", &ValidateOptionsFile},
      {"run_folder", &RunFolderFiles},
      {"mcap", &Mcap},
      {"sqlite", &Sqlite},
      {"cdr", &Cdr},
#ifdef TWINTAG_WITH_ROS
      {"rosbag", &Rosbag},
#endif
  };
  return targets;
}

FuzzTarget FindTarget(const std::string& name) {
  for (const NamedTarget& t : AllTargets()) {
    if (name == t.name) return t.run;
  }
  return nullptr;
}

}  // namespace twintag::fuzz
