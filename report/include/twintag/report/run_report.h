#pragma once
// `twintag report`: one self-contained HTML page for a localize run (map with
// paths, tags and pairs, particle clouds, error / particle / spread plots,
// the state timeline, timings), and a video of the particle cloud.

#include <string>
#include <vector>

namespace twintag::report {

struct ReportOptions {
  std::string run_dir;
  std::string dataset_dir;          // Empty: the dataset named in the run's summary.json.
  std::string map_yaml;             // Empty: the run's map.
  std::string tagdb_path;           // Empty: the run's tag database (none if it had none).
  std::string html_path;            // Empty: no HTML page.
  std::string video_path;           // Empty: no video. .mp4 / .avi (OpenCV) or .gif.
  std::vector<double> cloud_times;  // Particle clouds to show; empty = spread over the run.
  int max_clouds = 6;
  int video_fps = 8;
  int max_video_frames = 400;

  std::string Check() const;  // Empty if valid.
};

struct ReportSummary {
  int plots = 0;
  int pictures = 0;
  int clouds = 0;
  int video_frames = 0;
  std::vector<std::string> warnings;
};

// Throws InputError for bad inputs (naming the file), JobError when an output
// cannot be made (gnuplot missing, no video encoder). Outputs appear whole.
ReportSummary WriteRunReport(const ReportOptions& options);

}  // namespace twintag::report
