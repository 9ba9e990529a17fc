#include "twintag/calib/board_detector.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "twintag/tagdb/corner_refinement.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::calib {

std::string GridCompletionOptions::Check() const {
  if (neighbour_tags < 2) return "neighbour_tags must be >= 2";
  if (rounds < 0) return "rounds must be >= 0";
  if (!(max_start_error_px > 0.0)) return "max_start_error_px must be > 0";
  if (max_wrong_cells < 0) return "max_wrong_cells must be >= 0";
  if (!(min_contrast_dn > 0.0)) return "min_contrast_dn must be > 0";
  if (!(max_library_offset_px > 0.0)) return "max_library_offset_px must be > 0";
  return "";
}

std::string BoardDetectorOptions::Check() const {
  if (const std::string why = detector.Check(); !why.empty()) return why;
  if (const std::string why = completion.Check(); !why.empty()) return "completion: " + why;
  if (!(x_junction_radius_cells > 0.0)) return "x_junction_radius_cells must be > 0";
  if (const std::string why = x_junction.Check(); !why.empty()) return "x_junction: " + why;
  return "";
}

namespace {

using Corners = std::array<Eigen::Vector2d, 4>;

Eigen::Vector2d Apply(const cv::Mat& h, const Eigen::Vector2d& p) {
  const double x = h.at<double>(0, 0) * p.x() + h.at<double>(0, 1) * p.y() + h.at<double>(0, 2);
  const double y = h.at<double>(1, 0) * p.x() + h.at<double>(1, 1) * p.y() + h.at<double>(1, 2);
  const double w = h.at<double>(2, 0) * p.x() + h.at<double>(2, 1) * p.y() + h.at<double>(2, 2);
  return {x / w, y / w};
}

double Bilinear(const tagdb::GrayImage& image, const Eigen::Vector2d& p, bool* inside) {
  if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() < image.width - 1 && p.y() < image.height - 1)) {
    *inside = false;
    return 0.0;
  }
  const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
  const double fx = p.x() - x, fy = p.y() - y;
  const uint8_t* row = image.data() + static_cast<long>(y) * image.width + x;
  const double top = row[0] + fx * (row[1] - row[0]);
  const double bottom = row[image.width] + fx * (row[image.width + 1] - row[image.width]);
  return top + fy * (bottom - top);
}

double ShortestEdge(const Corners& c) {
  double shortest = 1e300;
  for (int k = 0; k < 4; ++k) shortest = std::min(shortest, (c[(k + 1) % 4] - c[k]).norm());
  return shortest;
}

}  // namespace

struct BoardDetector::Impl {
  AprilGrid grid;
  BoardDetectorOptions options;
  CameraModel camera;
  std::unique_ptr<tagdb::TagDetector> detector;
  std::unique_ptr<tagdb::TagDetector> seed_detector;  // On the dilated image, corners unrefined.
  std::unique_ptr<tagdb::TagFamily> family;
  tagdb::CornerRefinementOptions refinement;

  // The tag's corners from the homography of its nearest known tags;
  // nullopt with fewer than two of them.
  std::optional<Corners> Predict(int id, const std::map<int, Corners>& known,
                                 const std::vector<std::pair<int, Eigen::Vector2d>>& own = {}) const {
    const IdealPixels ideal(camera);
    const int row = id / grid.cols, col = id % grid.cols;
    std::vector<std::pair<int, int>> by_distance;  // (squared grid distance, id)
    for (const auto& [other, corners] : known) {
      if (other == id) continue;
      const int dr = other / grid.cols - row, dc = other % grid.cols - col;
      by_distance.emplace_back(dr * dr + dc * dc, other);
    }
    if (by_distance.size() < 2) return std::nullopt;
    std::sort(by_distance.begin(), by_distance.end());
    by_distance.resize(std::min<size_t>(by_distance.size(), options.completion.neighbour_tags));
    std::vector<cv::Point2d> from, to;
    for (const auto& [distance, other] : by_distance) {
      for (int k = 0; k < 4; ++k) {
        const auto p = ideal.FromImage(known.at(other)[k]);
        if (!p) continue;
        const Eigen::Vector3d g = grid.CornerInGrid(other, k);
        from.emplace_back(g.x(), g.y());
        to.emplace_back(p->x(), p->y());
      }
    }
    // The tag's own corners already placed weigh as much as a neighbour.
    for (const auto& [k, pixel] : own) {
      const auto p = ideal.FromImage(pixel);
      if (!p) continue;
      const Eigen::Vector3d g = grid.CornerInGrid(id, k);
      for (int copy = 0; copy < 4; ++copy) {
        from.emplace_back(g.x(), g.y());
        to.emplace_back(p->x(), p->y());
      }
    }
    if (from.size() < 8) return std::nullopt;
    const cv::Mat h = cv::findHomography(from, to, 0);
    if (h.empty()) return std::nullopt;
    Corners out;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d g = grid.CornerInGrid(id, k);
      out[k] = ideal.ToImage(Apply(h, g.head<2>()));
    }
    return out;
  }

  // Each corner on its X-junction; the number that got there. A corner
  // that runs off is tried once more with a cell of room (extrapolated
  // predictions at the board's edge are that far off; the next junction is
  // three cells away).
  int PlaceOnXJunctions(const tagdb::GrayImage& image, Corners* corners, double max_shift_cells = 0.5,
                        std::array<bool, 4>* placed_flags = nullptr) const {
    const double cell = ShortestEdge(*corners) / family->width_at_border();
    XJunctionOptions x = options.x_junction;
    x.radius_px = std::clamp(options.x_junction_radius_cells * cell, 1.5, options.x_junction.radius_px);
    int placed = 0;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector2d& corner = (*corners)[k];
      x.max_shift_px = std::min(options.x_junction.max_shift_px, max_shift_cells * cell);
      x.method = options.x_junction.method;
      XJunctionStatus status = RefineXJunction(image, x, &corner).status;
      // The other estimator where the first one fails (the gradient one
      // tolerates a poorer start and a junction in glare).
      x.method = x.method == XJunctionMethod::kSaddle ? XJunctionMethod::kGradient : XJunctionMethod::kSaddle;
      if (status != XJunctionStatus::kRefined) status = RefineXJunction(image, x, &corner).status;
      if (status == XJunctionStatus::kMovedTooFar) {
        constexpr double kRetryCells = 1.0;
        x.max_shift_px = std::min(2.0 * options.x_junction.max_shift_px, kRetryCells * cell);
        x.method = XJunctionMethod::kGradient;
        status = RefineXJunction(image, x, &corner).status;
      }
      placed += status == XJunctionStatus::kRefined;
      if (placed_flags != nullptr) (*placed_flags)[k] = status == XJunctionStatus::kRefined;
    }
    return placed;
  }

  // Cells of the black square read against the code tag `id` must carry;
  // nullopt if the contrast is too low or the square leaves the image.
  std::optional<int> WrongCells(const tagdb::GrayImage& image, int id, const Corners& corners,
                                double* contrast) const {
    const IdealPixels ideal(camera);
    const int w = family->width_at_border(), total = family->total_width(), offset = (total - w) / 2;
    // Border-cell coordinates (x right, y down on the printed tag) of the
    // corners in detector order: left-bottom, right-bottom, right-top, left-top.
    const std::vector<cv::Point2d> cells = {
        {0.0, double(w)}, {double(w), double(w)}, {double(w), 0.0}, {0.0, 0.0}};
    std::vector<cv::Point2d> pixels;
    for (const Eigen::Vector2d& c : corners) {
      const auto p = ideal.FromImage(c);
      if (!p) return std::nullopt;
      pixels.emplace_back(p->x(), p->y());
    }
    const cv::Mat h = cv::findHomography(cells, pixels, 0);
    if (h.empty()) return std::nullopt;
    const std::vector<uint8_t> bitmap = family->Bitmap(id);
    std::vector<double> values(static_cast<size_t>(w) * w);
    std::vector<bool> white(values.size());
    double sum[2] = {0.0, 0.0};
    int count[2] = {0, 0};
    constexpr double kSubCell = 0.2;  // Samples inside each cell, away from its edges.
    for (int r = 0; r < w; ++r) {
      for (int c = 0; c < w; ++c) {
        double v = 0.0;
        bool inside = true;
        for (const auto& [dx, dy] :
             {std::pair{0.0, 0.0}, {-kSubCell, 0.0}, {kSubCell, 0.0}, {0.0, -kSubCell}, {0.0, kSubCell}}) {
          v += Bilinear(image, ideal.ToImage(Apply(h, {c + 0.5 + dx, r + 0.5 + dy})), &inside);
        }
        if (!inside) return std::nullopt;
        const size_t i = static_cast<size_t>(r) * w + c;
        values[i] = v / 5.0;
        white[i] = bitmap[static_cast<size_t>(r + offset) * total + c + offset] > 127;
        sum[white[i]] += values[i];
        ++count[white[i]];
      }
    }
    if (count[0] == 0 || count[1] == 0) return std::nullopt;
    const double black_mean = sum[0] / count[0], white_mean = sum[1] / count[1];
    *contrast = white_mean - black_mean;
    if (*contrast < options.completion.min_contrast_dn) return std::nullopt;
    const double threshold = 0.5 * (black_mean + white_mean);
    int wrong = 0;
    for (size_t i = 0; i < values.size(); ++i) wrong += (values[i] > threshold) != white[i];
    return wrong;
  }

  // The library's detections of the grid's tags (an id seen twice: neither).
  std::map<int, tagdb::TagDetection> LibraryTags(const tagdb::GrayImage& image, BoardDetection* out) const;
  // Library tags that disagree with the prediction from the others, dropped
  // when they are a minority (with few tags a prediction is poor).
  void DropDisagreeing(std::map<int, Corners>* known, BoardDetection* out) const;
  // A tag from a start within a pixel or two, kept if its cells read as the
  // code it must carry.
  std::optional<BoardTag> Locate(const tagdb::GrayImage& image, int id, const Corners& start,
                                 const std::map<int, Corners>& known, double max_shift_cells) const;
  // Tags the library merged with their corner squares, found again on the
  // image with its white grown by a pixel.
  void SeedFromGrownImage(const tagdb::GrayImage& image, std::map<int, Corners>* known,
                          BoardDetection* out) const;
  // Rounds of predicting every missing tag from the known ones.
  void CompleteFromGrid(const tagdb::GrayImage& image, std::map<int, Corners>* known,
                        BoardDetection* out) const;
};

BoardDetector::BoardDetector(const AprilGrid& grid, const BoardDetectorOptions& options,
                             const CameraModel& camera)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string why = grid.Check(); !why.empty()) throw std::invalid_argument(why);
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  impl_->grid = grid;
  impl_->options = options;
  impl_->options.detector.family = grid.family;
  impl_->camera = camera;
  impl_->detector = std::make_unique<tagdb::TagDetector>(impl_->options.detector, camera);
  impl_->family = tagdb::TagFamily::Create(grid.family);
  tagdb::DetectorOptions seed_options = impl_->options.detector;
  seed_options.refine_corners = false;
  // Seeds are checked against the code they must carry; let weak ones in.
  seed_options.min_decision_margin = 5.0;
  seed_options.max_hamming = 2;
  impl_->seed_detector = std::make_unique<tagdb::TagDetector>(seed_options);
  impl_->refinement = options.detector.corner_refinement;
  impl_->refinement.bits_across = impl_->family->width_at_border();
  impl_->refinement.border_cells = impl_->family->border_cells();
  impl_->refinement.max_shift_px = options.completion.max_start_error_px;
  impl_->refinement.iterations = std::max(impl_->refinement.iterations, 3);
}

BoardDetector::~BoardDetector() = default;

std::map<int, tagdb::TagDetection> BoardDetector::Impl::LibraryTags(const tagdb::GrayImage& image,
                                                                    BoardDetection* out) const {
  std::map<int, tagdb::TagDetection> library;
  for (const tagdb::TagDetection& d :
       detector->Detect(image.data(), image.width, image.height, image.width)) {
    if (!grid.HasTag(d.id)) {
      ++out->foreign_tags;
      continue;
    }
    auto it = library.find(d.id);
    if (it == library.end()) {
      library.emplace(d.id, d);
    } else {
      ++out->dropped_library_tags;
      it->second.decision_margin = -1.0;
    }
  }
  return library;
}

void BoardDetector::Impl::DropDisagreeing(std::map<int, Corners>* known, BoardDetection* out) const {
  std::vector<int> disagreeing;
  for (const auto& [id, corners] : *known) {
    const auto predicted = Predict(id, *known);
    if (!predicted) continue;
    double offset = 0.0;
    for (int k = 0; k < 4; ++k) offset = std::max(offset, ((*predicted)[k] - corners[k]).norm());
    if (offset > options.completion.max_library_offset_px) disagreeing.push_back(id);
  }
  if (2 * disagreeing.size() < known->size()) {
    for (int id : disagreeing) known->erase(id);
    out->dropped_library_tags += static_cast<int>(disagreeing.size());
  }
}

// The X-junctions first (a clipped white defeats the edge profiles), the
// edges otherwise.
std::optional<BoardTag> BoardDetector::Impl::Locate(const tagdb::GrayImage& image, int id,
                                                    const Corners& start, const std::map<int, Corners>& known,
                                                    double max_shift_cells) const {
  Corners corners = start;
  std::array<bool, 4> valid{true, true, true, true};
  int placed = options.x_junctions ? PlaceOnXJunctions(image, &corners, max_shift_cells, &valid) : 0;
  // Three junctions and the code read right: the tag is there; the fourth
  // corner (often the board's outermost, in glare) is left out.
  constexpr int kMinJunctions = 3;
  if (placed == kMinJunctions) {
    // The unplaced corner predicted again with the three placed ones, then
    // tried once more from there.
    std::vector<std::pair<int, Eigen::Vector2d>> own;
    for (int k = 0; k < 4; ++k) {
      if (valid[k]) own.emplace_back(k, corners[k]);
    }
    const auto again_predicted = Predict(id, known, own);
    for (int k = 0; k < 4; ++k) {
      if (valid[k] || !again_predicted) continue;
      corners[k] = (*again_predicted)[k];
      Corners again = corners;
      std::array<bool, 4> again_valid{};
      if (PlaceOnXJunctions(image, &again, max_shift_cells, &again_valid) > 0 && again_valid[k]) {
        corners[k] = again[k];
        valid[k] = true;
        ++placed;
      }
    }
  }
  if (placed < kMinJunctions) {
    corners = start;
    placed = 0;
    valid = {true, true, true, true};
    const tagdb::CornerRefinementSummary refined = tagdb::RefineTagCorners(
        image.data(), image.width, image.height, image.width, camera, refinement, &corners);
    if (refined.status != tagdb::CornerRefinementStatus::kRefined) return std::nullopt;
  }
  double contrast = 0.0;
  const auto wrong = WrongCells(image, id, corners, &contrast);
  if (!wrong || *wrong > options.completion.max_wrong_cells) return std::nullopt;
  tagdb::TagDetection d;
  d.id = id;
  d.hamming = *wrong;
  d.decision_margin = 0.5 * contrast;
  d.corners_px = corners;
  d.center_px = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  d.corner_method = tagdb::CornerMethod::kEdges;
  return BoardTag{d, BoardTagSource::kGrid, placed, valid};
}

void BoardDetector::Impl::SeedFromGrownImage(const tagdb::GrayImage& image, std::map<int, Corners>* known,
                                             BoardDetection* out) const {
  // Those detections are only starts: their edges moved by the growing.
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data()));
  cv::Mat grown;
  cv::dilate(gray, grown, cv::Mat::ones(3, 3, CV_8U));
  for (const tagdb::TagDetection& seed :
       seed_detector->Detect(grown.data, grown.cols, grown.rows, static_cast<int>(grown.step))) {
    if (!grid.HasTag(seed.id) || known->count(seed.id) > 0) continue;
    if (ShortestEdge(seed.corners_px) < refinement.min_edge_px) continue;
    // Growing the white by one pixel moved each edge one pixel inwards.
    Corners start = seed.corners_px;
    for (Eigen::Vector2d& corner : start) {
      const Eigen::Vector2d out_dir = corner - seed.center_px;
      corner += std::sqrt(2.0) * out_dir.normalized();
    }
    if (const auto tag = Locate(image, seed.id, start, *known, 0.5)) {
      out->tags.push_back(*tag);
      known->emplace(seed.id, tag->detection.corners_px);
    }
  }
}

void BoardDetector::Impl::CompleteFromGrid(const tagdb::GrayImage& image, std::map<int, Corners>* known,
                                           BoardDetection* out) const {
  for (int round = 0; round < options.completion.rounds; ++round) {
    std::map<int, Corners> added;
    for (int id = 0; id < grid.num_tags(); ++id) {
      if (known->count(id) > 0) continue;
      const auto predicted = Predict(id, *known);
      if (!predicted || ShortestEdge(*predicted) < refinement.min_edge_px) continue;
      if (const auto tag = Locate(image, id, *predicted, *known, 0.5)) {
        out->tags.push_back(*tag);
        added.emplace(id, tag->detection.corners_px);
      }
    }
    if (added.empty()) break;
    known->insert(added.begin(), added.end());
  }
}

BoardDetection BoardDetector::Detect(const tagdb::GrayImage& image) const {
  const Impl& m = *impl_;
  BoardDetection out;
  const std::map<int, tagdb::TagDetection> library = m.LibraryTags(image, &out);
  std::map<int, Corners> known;
  for (const auto& [id, d] : library) {
    if (d.decision_margin >= 0.0) known.emplace(id, d.corners_px);
  }
  if (m.options.completion.enabled) m.DropDisagreeing(&known, &out);
  for (const auto& [id, corners] : known) {
    out.tags.push_back({library.at(id), BoardTagSource::kLibrary, 0, {true, true, true, true}});
  }
  if (m.options.completion.enabled) {
    m.SeedFromGrownImage(image, &known, &out);
    m.CompleteFromGrid(image, &known, &out);
  }
  if (m.options.x_junctions) {
    for (BoardTag& tag : out.tags) {
      if (tag.source == BoardTagSource::kLibrary)
        tag.x_junction_corners = m.PlaceOnXJunctions(image, &tag.detection.corners_px);
    }
  }
  std::sort(out.tags.begin(), out.tags.end(),
            [](const BoardTag& a, const BoardTag& b) { return a.detection.id < b.detection.id; });
  return out;
}

}  // namespace twintag::calib
