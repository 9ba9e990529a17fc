#pragma once
// The map with what happened on it: ground-truth and estimated paths, the
// tags and their pairs, a particle cloud and the poses at one moment.

#include <optional>
#include <string>
#include <vector>

#include "twintag/common/trajectory.h"
#include "twintag/localization/particle.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::report {

struct MapLayers {
  const mapping::OccupancyGrid* grid = nullptr;  // Required.
  const tagdb::TagDatabase* tags = nullptr;
  std::vector<TimedPose2> truth_path;
  std::vector<TimedPose2> estimated_path;
  std::vector<localization::Particle> particles;
  std::optional<Pose2> truth_pose;
  std::optional<Pose2> estimated_pose;
  std::string caption;  // Drawn in the top-left corner.
  int max_side_px = 1200;
  // Show only the part of the map around the particles and the poses
  // (padded, at least min_view_m across), enlarged to max_side_px.
  bool zoom_to_particles = false;
  double min_view_m = 6.0;
};

// PNG bytes. Throws JobError if OpenCV cannot encode.
std::vector<unsigned char> RenderMapPng(const MapLayers& layers);

// Several pictures side by side in rows of `columns` (the experiments'
// snapshot panels), as one PNG.
std::vector<unsigned char> RenderMapPanelPng(const std::vector<MapLayers>& panels, int columns);

// Writes bytes through a temporary sibling and a rename.
void WriteBytesAtomically(const std::string& path, const std::vector<unsigned char>& bytes);

}  // namespace twintag::report
