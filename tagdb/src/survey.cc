#include "twintag/tagdb/survey.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "twintag/common/angles.h"
#include "twintag/tagdb/image_detection.h"
#include "twintag/tagdb/tag_family.h"
#include "twintag/tagdb/tag_pose.h"

namespace twintag::tagdb {
namespace {

// One IPPE solution of a detection, placed in the map.
struct MapFromTagCandidate {
  Eigen::Isometry3d map_from_tag;
  double reprojection_rms_px;
};

double RotationAngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return DegFromRad(Eigen::AngleAxisd(a.transpose() * b).angle());
}

}  // namespace

std::string PairOptions::Check() const {
  if (!(max_distance_m > 0.0) || !(max_angle_deg > 0.0) || !(max_offset_m > 0.0)) {
    return "pair limits must be > 0";
  }
  if (!(min_distance_m >= 0.0) || min_distance_m >= max_distance_m)
    return "pair min_distance must be below max";
  return "";
}

std::string SurveyOptions::Check() const {
  if (const std::string why = detector.Check(); !why.empty()) return "detector: " + why;
  if (const std::string why = bundle.Check(); !why.empty()) return "bundle adjustment: " + why;
  if (const std::string why = pairs.Check(); !why.empty()) return why;
  if (const std::string why = faces.Check(); !why.empty()) return "faces: " + why;
  if (const std::string why = cameras.Check(); !why.empty()) return "cameras: " + why;
  if (min_detections < 1) return "min_detections must be >= 1";
  if (!(warn_rms_px > 0.0)) return "warn_rms_px must be > 0";
  if (!(ambiguity_deg > 0.0)) return "ambiguity_deg must be > 0";
  if (threads < 0) return "threads must be >= 0";
  if (!(max_pose_gap_s > 0.0)) return "max_pose_gap_s must be > 0";
  return "";
}

std::vector<std::pair<int, int>> FindPairs(const std::vector<TagRecord>& tags, const PairOptions& options) {
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < tags.size(); ++i) {
    const Eigen::Vector3d ni = tags[i].map_from_tag.linear().col(2);
    const Eigen::Vector3d ci = tags[i].map_from_tag.translation();
    int best = -1;
    double best_distance = 1e18;
    for (size_t j = 0; j < tags.size(); ++j) {
      if (j == i) continue;
      const Eigen::Vector3d nj = tags[j].map_from_tag.linear().col(2);
      const Eigen::Vector3d cj = tags[j].map_from_tag.translation();
      const double distance = (cj - ci).norm();
      const double angle = DegFromRad(std::acos(std::clamp(ni.dot(nj), -1.0, 1.0)));
      const bool coplanar = std::abs(ni.dot(cj - ci)) <= options.max_offset_m &&
                            std::abs(nj.dot(ci - cj)) <= options.max_offset_m;
      if (distance >= options.min_distance_m && distance <= options.max_distance_m &&
          angle <= options.max_angle_deg && coplanar && distance < best_distance) {
        best = static_cast<int>(j);
        best_distance = distance;
      }
    }
    if (best < 0) continue;
    const std::pair<int, int> p(std::min(tags[i].id, tags[best].id), std::max(tags[i].id, tags[best].id));
    if (std::find(pairs.begin(), pairs.end(), p) == pairs.end()) pairs.push_back(p);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

namespace {

// The detector options for the dataset's family; InputError naming
// dataset.yaml for a dataset that cannot be surveyed.
DetectorOptions CheckSurveyInputs(const Dataset& dataset, const SurveyOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  const std::string info_path = dataset.PathOf("dataset.yaml");
  if (!dataset.camera || !dataset.info.camera) {
    throw InputError({info_path, 0, "camera"}, "the dataset has no camera: there is nothing to survey");
  }
  if (!dataset.info.tags)
    throw InputError({info_path, 0, "tags"}, "the dataset has no tags block (family and size)");
  DetectorOptions detector = options.detector;
  detector.family = dataset.info.tags->family;
  try {
    TagFamily::Create(detector.family);
  } catch (const std::invalid_argument&) {
    throw InputError({info_path, 0, "tags.family"}, "unknown tag family '" + detector.family + "'");
  }
  return detector;
}

// Detections placed in the map, with both IPPE solutions as map_from_tag.
struct PlacedDetections {
  std::vector<CornerObservation> observations;
  std::vector<std::vector<MapFromTagCandidate>> candidates;  // Parallel to observations.
};

PlacedDetections PlaceDetections(const Dataset& dataset, const std::vector<TimedPose3>& map_from_base,
                                 const std::vector<ImageDetections>& found, double max_pose_gap_s,
                                 SurveySummary* s) {
  const Eigen::Isometry3d base_from_camera = dataset.info.camera->base_from_camera;
  const CameraModel& camera = *dataset.camera;
  const double size = dataset.info.tags->size_m;
  PlacedDetections placed;
  for (size_t i = 0; i < found.size(); ++i) {
    ++s->images;
    if (!found[i].readable) {
      ++s->images_unreadable;
      if (s->images_unreadable <= 5)
        s->warnings.push_back("image does not decode: " + dataset.images[i].file);
      continue;
    }
    if (camera.width > 0 && (found[i].width != camera.width || found[i].height != camera.height)) {
      throw InputError({dataset.PathOf(dataset.images[i].file), 0, ""},
                       "image is " + std::to_string(found[i].width) + " x " +
                           std::to_string(found[i].height) + ", the camera " + std::to_string(camera.width) +
                           " x " + std::to_string(camera.height) + " (another camera's calibration?)");
    }
    // In 3D: a robot's planar trajectory as well as a hand-held or tracked rig's.
    const std::optional<Eigen::Isometry3d> map_from_base_at =
        InterpolatePose3(map_from_base, dataset.images[i].t, max_pose_gap_s);
    if (!map_from_base_at) {
      ++s->images_outside_trajectory;
      continue;
    }
    const Eigen::Isometry3d map_from_camera = *map_from_base_at * base_from_camera;
    for (const TagDetection& d : found[i].detections) {
      ++s->detections;
      const std::vector<CameraFromTagCandidate> c = EstimateCameraFromTag(d.corners_px, camera, size);
      if (c.empty()) continue;
      CornerObservation o;
      o.tag_id = d.id;
      o.image = static_cast<int>(i);
      o.corners_px = d.corners_px;
      o.map_from_camera = map_from_camera;
      o.map_from_base = *map_from_base_at;
      placed.observations.push_back(o);
      std::vector<MapFromTagCandidate> in_map;
      in_map.reserve(c.size());
      for (const CameraFromTagCandidate& k : c)
        in_map.push_back({map_from_camera * k.camera_from_tag, k.reprojection_rms_px});
      placed.candidates.push_back(std::move(in_map));
    }
  }
  if (s->images_outside_trajectory > 0) {
    s->warnings.push_back(std::to_string(s->images_outside_trajectory) +
                          " image(s) outside the trajectory's time span (or in a gap of it) were not used");
  }
  if (s->images_outside_trajectory == s->images - s->images_unreadable && s->images > 0) {
    throw InputError({}, "the trajectory (" + std::to_string(map_from_base.size()) +
                             " poses) does not cover any image time of the dataset");
  }
  return placed;
}

// The candidate rotation most of a tag's detections agree with (ties: the
// lower reprojection error).
const Eigen::Isometry3d& MostSupportedRotation(
    const std::vector<size_t>& indices, const std::vector<std::vector<MapFromTagCandidate>>& candidates,
    double ambiguity_deg) {
  const Eigen::Isometry3d* best = nullptr;
  int best_support = -1;
  double best_error = 1e18;
  for (size_t i : indices) {
    for (const MapFromTagCandidate& c : candidates[i]) {
      int support = 0;
      for (size_t j : indices) {
        for (const MapFromTagCandidate& other : candidates[j]) {
          if (RotationAngleDeg(c.map_from_tag.linear(), other.map_from_tag.linear()) < ambiguity_deg) {
            ++support;
            break;
          }
        }
      }
      if (support > best_support || (support == best_support && c.reprojection_rms_px < best_error)) {
        best = &c.map_from_tag;
        best_support = support;
        best_error = c.reprojection_rms_px;
      }
    }
  }
  return *best;
}

struct InitialTags {
  std::vector<CornerObservation> kept;
  std::map<int, Eigen::Isometry3d> map_from_tag;
  std::map<int, double> sizes;
};

// Resolves IPPE's two-fold ambiguity per tag: the winning rotation, at the
// mean position of the solutions that agree with it.
InitialTags InitialTagPoses(const PlacedDetections& placed, double size, const SurveyOptions& options,
                            SurveySummary* s) {
  std::map<int, std::vector<size_t>> by_tag;
  for (size_t i = 0; i < placed.observations.size(); ++i) by_tag[placed.observations[i].tag_id].push_back(i);
  InitialTags out;
  for (const auto& [id, indices] : by_tag) {
    if (static_cast<int>(indices.size()) < options.min_detections) {
      ++s->tags_left_out;
      s->warnings.push_back("tag " + std::to_string(id) + " seen in " + std::to_string(indices.size()) +
                            " image(s), fewer than min_detections " + std::to_string(options.min_detections) +
                            ": left out");
      continue;
    }
    const Eigen::Isometry3d& best = MostSupportedRotation(indices, placed.candidates, options.ambiguity_deg);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i : indices) {
      const MapFromTagCandidate* nearest = nullptr;
      double nearest_angle = 1e18;
      for (const MapFromTagCandidate& c : placed.candidates[i]) {
        const double a = RotationAngleDeg(c.map_from_tag.linear(), best.linear());
        if (a < nearest_angle) nearest = &c, nearest_angle = a;
      }
      if (nearest_angle < options.ambiguity_deg) {
        mean += nearest->map_from_tag.translation();
        ++n;
      }
      out.kept.push_back(placed.observations[i]);
    }
    Eigen::Isometry3d start_pose = best;
    if (n > 0) start_pose.translation() = mean / n;
    out.map_from_tag[id] = start_pose;
    out.sizes[id] = size;
  }
  return out;
}

// The user's pairs when given (checked against the surveyed tags), else the
// discovered ones.
std::vector<std::pair<int, int>> PairsFor(const std::vector<TagRecord>& tags, const SurveyOptions& options) {
  if (options.pairs_file.empty()) return FindPairs(tags, options.pairs);
  TagDatabase surveyed;
  surveyed.tags = tags;
  return ReadPairsFile(options.pairs_file, surveyed);
}

// Optional stages after the tag bundle adjustment: the cameras' poses, then
// each face's tags sharing one plane.
void RefineCamerasAndFaces(const Dataset& dataset, const SurveyOptions& options,
                           std::vector<CornerObservation>* kept, BundleAdjustmentSummary* bundle,
                           SurveySummary* s) {
  if (options.cameras.Any() && bundle->status == BundleStatus::kOk) {
    s->cameras = RefineCameras(*kept, dataset.info.camera->base_from_camera, *dataset.camera, options.bundle,
                               options.cameras, bundle);
    if (!s->cameras.ran) {
      s->warnings.push_back("camera refinement did not run: " + s->cameras.message);
    } else {
      for (CornerObservation& o : *kept) {
        const auto refined = s->cameras.map_from_base.find(o.image);
        if (refined != s->cameras.map_from_base.end())
          o.map_from_camera = refined->second * s->cameras.base_from_camera;
      }
    }
  }
  if (options.face_prior && bundle->status == BundleStatus::kOk) {
    std::vector<TagRecord> preliminary;
    for (const TagEstimate& e : bundle->tags) {
      TagRecord r;
      r.id = e.id;
      r.map_from_tag = e.map_from_tag;
      preliminary.push_back(r);
    }
    const FaceAdjustmentSummary faces = AdjustFaces(*kept, PairsFor(preliminary, options), *dataset.camera,
                                                    options.bundle, options.faces, bundle);
    s->faces = faces.faces;
    s->faces_adjusted = faces.faces_adjusted;
    for (const std::string& note : faces.notes) s->warnings.push_back(note);
  }
}

// The tag database from the adjusted tags, with a warning per tag the
// trajectory does not agree with.
TagDatabase DatabaseOf(const BundleAdjustmentSummary& bundle, const std::string& family,
                       const SurveyOptions& options, SurveySummary* s) {
  TagDatabase db;
  db.family = family;
  for (const TagEstimate& e : bundle.tags) {
    TagRecord r;
    r.id = e.id;
    r.size_m = e.size_m;
    r.map_from_tag = e.map_from_tag;
    if (e.has_covariance) r.covariance = e.covariance;
    r.observations = e.detections_used;
    r.reprojection_rms_px = e.rms_px;
    db.tags.push_back(r);
    if (e.rms_px > s->worst_tag_rms_px) {
      s->worst_tag_rms_px = e.rms_px;
      s->worst_tag = e.id;
    }
    if (!e.has_covariance)
      s->warnings.push_back("tag " + std::to_string(e.id) + ": no covariance (degenerate views)");
    if (e.rms_px > options.warn_rms_px) {
      char buffer[200];
      std::snprintf(buffer, sizeof(buffer),
                    "tag %d: %.1f px RMS over %d detections: the trajectory does not agree with the images "
                    "(a kidnap or a broken map in the recording?); `twintag validate` will fail it",
                    e.id, e.rms_px, e.detections_used);
      s->warnings.push_back(buffer);
    }
  }
  if (db.tags.empty())
    throw JobError("no tag could be surveyed (" + std::to_string(s->detections) + " detections)");
  db.pairs = PairsFor(db.tags, options);
  if (!options.pairs_file.empty()) {
    for (const auto& p : FindPairs(db.tags, options.pairs)) {
      if (std::find(db.pairs.begin(), db.pairs.end(), p) == db.pairs.end() &&
          std::find(db.pairs.begin(), db.pairs.end(), std::make_pair(p.second, p.first)) == db.pairs.end()) {
        s->warnings.push_back("pair " + std::to_string(p.first) + "-" + std::to_string(p.second) +
                              " would be discovered but is not in " + options.pairs_file);
      }
    }
  }
  return db;
}

}  // namespace

SurveyResult RunSurvey(const Dataset& dataset, const std::vector<TimedPose3>& map_from_base,
                       const SurveyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const DetectorOptions detector = CheckSurveyInputs(dataset, options);
  SurveyResult result = RunSurvey(dataset, map_from_base, options,
                                  DetectInImages(dataset, detector, options.threads, options.progress));
  result.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

SurveyResult RunSurvey(const Dataset& dataset, const std::vector<TimedPose3>& map_from_base,
                       const SurveyOptions& options, const std::vector<ImageDetections>& found) {
  const auto start = std::chrono::steady_clock::now();
  const DetectorOptions detector = CheckSurveyInputs(dataset, options);
  if (found.size() != dataset.images.size())
    throw std::invalid_argument("RunSurvey: one ImageDetections per image of the dataset");
  SurveyResult result;
  SurveySummary& s = result.summary;
  const PlacedDetections placed = PlaceDetections(dataset, map_from_base, found, options.max_pose_gap_s, &s);
  InitialTags initial = InitialTagPoses(placed, dataset.info.tags->size_m, options, &s);
  BundleAdjustmentSummary bundle =
      AdjustTags(initial.kept, initial.map_from_tag, initial.sizes, *dataset.camera, options.bundle);
  if (bundle.status != BundleStatus::kOk && !initial.map_from_tag.empty()) {
    throw JobError("bundle adjustment failed: " + bundle.message);
  }
  RefineCamerasAndFaces(dataset, options, &initial.kept, &bundle, &s);
  s.bundle_seconds = bundle.seconds;
  s.detections_used = bundle.detections_used;
  s.detections_rejected = bundle.detections_rejected;
  s.rms_px = bundle.rms_px;
  result.database = DatabaseOf(bundle, detector.family, options, &s);
  s.tags = static_cast<int>(result.database.tags.size());
  s.pairs = static_cast<int>(result.database.pairs.size());
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace twintag::tagdb
