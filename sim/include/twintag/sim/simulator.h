#pragma once
// `twintag simulate`: a world file in, a dataset folder with its truth out.

#include <optional>
#include <string>
#include <vector>

namespace twintag::sim {

struct SimulateOptions {
  std::string world_file;
  std::string variant;  // Empty = the world as written.
  std::string out_dir;
  std::optional<int> seed;  // Default: the world's `seed`.
  bool overwrite = false;
  bool render_images = true;  // false: LiDAR and odometry only (no camera block).
  bool progress = true;
  int threads = 0;  // Rendering threads; 0 = all cores.
  double map_resolution_m = 0.05;

  std::string Check() const;  // Empty if valid, else the reason.
};

struct SimulationSummary {
  std::string out_dir;
  std::string world_name;
  int seed = 0;
  double duration_s = 0.0;
  double path_length_m = 0.0;
  int odometry_samples = 0;
  int scans = 0;
  int images = 0;
  int tags = 0;
  int pairs = 0;
  int kidnaps = 0;
  int tag_sightings = 0;                // Fully visible tags summed over images.
  double final_odometry_error_m = 0.0;  // |truth - odometry| at the end, frames aligned at the start.
  std::vector<std::string> files;       // Relative to out_dir.
  double wall_time_s = 0.0;
};

// Throws InputError on a bad world, JobError if the job cannot finish. The
// output folder appears only when everything was written.
SimulationSummary RunSimulation(const SimulateOptions& options);

}  // namespace twintag::sim
