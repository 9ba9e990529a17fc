#include "twintag/calib/board_views.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/tagdb/gray_image.h"

namespace twintag::calib {

std::string BoardDetectionOptions::Check() const {
  if (threads < 0) return "threads must be >= 0";
  return board.Check();
}

BoardView ToBoardView(const BoardDetection& found, const AprilGrid& grid) {
  BoardView view;
  view.foreign_tags = found.foreign_tags;
  for (const BoardTag& tag : found.tags) {
    const tagdb::TagDetection& detection = tag.detection;
    ++view.tags_found;
    view.from_grid += tag.source == BoardTagSource::kGrid;
    for (int k = 0; k < 4; ++k) {
      if (!tag.corner_valid[k]) continue;
      view.corners.push_back({detection.id, k, detection.corners_px[k], grid.CornerInGrid(detection.id, k)});
    }
  }
  std::sort(view.corners.begin(), view.corners.end(), [](const BoardCorner& a, const BoardCorner& b) {
    return AprilGrid::CornerId(a.tag_id, a.corner) < AprilGrid::CornerId(b.tag_id, b.corner);
  });
  return view;
}

std::vector<BoardView> DetectBoardViews(const std::vector<std::string>& files, const AprilGrid& grid,
                                        const BoardDetectionOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  std::vector<BoardView> views(files.size());
  if (files.empty()) return views;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers =
      std::clamp(options.threads > 0 ? options.threads : hardware, 1, static_cast<int>(files.size()));
  std::atomic<size_t> next{0};
  std::atomic<long> done{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  Progress bar("detecting the grid", static_cast<long>(files.size()), options.progress);
  auto work = [&]() {
    try {
      const BoardDetector detector(grid, options.board);
      for (size_t i = next++; i < files.size(); i = next++) {
        const tagdb::GrayImage image = tagdb::LoadGrayImage(files[i]);
        views[i] = ToBoardView(detector.Detect(image), grid);
        views[i].file = files[i];
        views[i].width = image.width;
        views[i].height = image.height;
        ++done;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = files.size();
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  bar.Update(done);
  bar.Finish();
  if (error) std::rethrow_exception(error);
  for (const BoardView& view : views) {
    if (view.width != views.front().width || view.height != views.front().height) {
      throw InputError({view.file, 0, ""}, "image is " + std::to_string(view.width) + " x " +
                                               std::to_string(view.height) + ", the first one " +
                                               std::to_string(views.front().width) + " x " +
                                               std::to_string(views.front().height));
    }
  }
  return views;
}

}  // namespace twintag::calib
