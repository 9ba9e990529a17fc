#include "twintag/live/tag_worker.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace twintag::live {

namespace {

bool SameCamera(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.distortion == b.distortion;
}

}  // namespace

TagWorker::TagWorker(const tagdb::DetectorOptions& detector, const tagdb::TagDatabase* database,
                     double default_size_m, const localization::TagMeasurementModel& model)
    : detector_options_(detector), database_(database), default_size_m_(default_size_m), model_(model) {
  if (const std::string why = detector.Check(); !why.empty()) throw std::invalid_argument("detector: " + why);
  if (database == nullptr) throw std::invalid_argument("a tag worker needs a tag database");
  thread_ = std::thread([this] { Run(); });
}

TagWorker::~TagWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    waiting_.reset();
  }
  wake_.notify_all();
  thread_.join();
}

void TagWorker::Submit(CameraFrame frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.submitted;
    if (waiting_) ++counters_.dropped;
    waiting_ = std::move(frame);
  }
  wake_.notify_one();
}

std::vector<TagBatch> TagWorker::Take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TagBatch> out(std::make_move_iterator(done_.begin()), std::make_move_iterator(done_.end()));
  done_.clear();
  return out;
}

bool TagWorker::WaitIdle(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [this] { return !waiting_ && !busy_; });
}

TagWorkerCounters TagWorker::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

void TagWorker::Run() {
  std::unique_ptr<tagdb::TagDetector> detector;
  CameraModel detector_camera;
  for (;;) {
    CameraFrame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      busy_ = false;
      idle_.notify_all();
      wake_.wait(lock, [this] { return stop_ || waiting_.has_value(); });
      if (stop_) return;
      frame = std::move(*waiting_);
      waiting_.reset();
      busy_ = true;
    }
    const bool usable = frame.width > 0 && frame.height > 0 &&
                        frame.gray.size() == static_cast<size_t>(frame.width) * frame.height &&
                        frame.camera.width == frame.width && frame.camera.height == frame.height;
    if (!usable) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.refused;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    // The corner refinement fits edges in undistorted pixels: one detector
    // per camera_info.
    if (!detector || !SameCamera(detector_camera, frame.camera)) {
      detector = std::make_unique<tagdb::TagDetector>(detector_options_, frame.camera);
      detector_camera = frame.camera;
    }
    const std::vector<tagdb::TagDetection> found =
        detector->Detect(frame.gray.data(), frame.width, frame.height, frame.width);
    TagBatch batch;
    batch.t = frame.t;
    batch.detections = static_cast<int>(found.size());
    batch.observations = localization::MeasureTags(found, frame.camera, frame.base_from_camera, *database_,
                                                   default_size_m_, model_, frame.yaw_rate_radps);
    batch.detect_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.processed;
    // Images are handed over in stamp order; keep the batches so too.
    const auto at = std::upper_bound(done_.begin(), done_.end(), batch.t,
                                     [](double t, const TagBatch& b) { return t < b.t; });
    done_.insert(at, std::move(batch));
  }
}

}  // namespace twintag::live
