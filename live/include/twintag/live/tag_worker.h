#pragma once
// Tag detection in its own thread, so that no scan ever waits for an image.
// The scan thread hands over the newest image (one still waiting is replaced
// and counted as dropped: a late fix of an old image is worth less than a
// fresh one) and takes the finished observations, each with its image's
// time stamp, before its next scan.

#include <Eigen/Geometry>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::live {

struct CameraFrame {
  double t = 0.0;  // Exposure stamp.
  int width = 0;
  int height = 0;
  std::vector<uint8_t> gray;                                           // Row-major, width bytes per row.
  CameraModel camera;                                                  // Its camera_info.
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();  // Optical frame.
  double yaw_rate_radps = 0.0;  // The robot's turn rate at t (motion blur); 0 when unknown.
};

struct TagBatch {
  double t = 0.0;
  int detections = 0;
  std::vector<localization::TagObservation> observations;
  double detect_ms = 0.0;
};

struct TagWorkerCounters {
  long submitted = 0;
  long dropped = 0;  // Replaced before detection started.
  long processed = 0;
  long refused = 0;  // Size does not match the camera, or an empty image.
};

class TagWorker {
 public:
  // database must outlive the worker. Throws std::invalid_argument for bad
  // detector options.
  TagWorker(const tagdb::DetectorOptions& detector, const tagdb::TagDatabase* database, double default_size_m,
            const localization::TagMeasurementModel& model);
  ~TagWorker();  // Finishes the image in hand, then joins.
  TagWorker(const TagWorker&) = delete;
  TagWorker& operator=(const TagWorker&) = delete;

  // Never waits for a detection.
  void Submit(CameraFrame frame);
  // Finished batches, oldest image first.
  std::vector<TagBatch> Take();
  // Until nothing is waiting or in hand, at most timeout_s. For tests and an
  // orderly shutdown.
  bool WaitIdle(double timeout_s);
  TagWorkerCounters counters() const;

 private:
  void Run();

  tagdb::DetectorOptions detector_options_;
  const tagdb::TagDatabase* database_;
  double default_size_m_;
  localization::TagMeasurementModel model_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::optional<CameraFrame> waiting_;
  bool busy_ = false;
  bool stop_ = false;
  std::deque<TagBatch> done_;
  TagWorkerCounters counters_;
  std::thread thread_;  // Last: started when everything above exists.
};

}  // namespace twintag::live
