#pragma once
// Small worlds built in code for simulator tests.

#include "twintag/sim/world.h"

namespace twintag::sim::testing {

// A 0.2 m thick panel centred at the origin, its front (+x) carrying tags
// `ids` at `offsets_m` along the face, centres at `tag_height_m`.
inline World TagPanelWorld(std::vector<int> ids, std::vector<double> offsets_m, double tag_height_m = 0.6,
                           double tag_size_m = 0.16) {
  World world;
  world.name = "panel";
  Box panel;
  panel.name = "panel";
  panel.center = {0.0, 0.0};
  panel.size = {0.2, 6.0};
  panel.height_m = 2.5;
  panel.shade = 0.45;
  TagGroup group;
  group.face = BoxFace::kFront;
  group.ids = std::move(ids);
  group.offsets_m = std::move(offsets_m);
  group.height_m = tag_height_m;
  group.size_m = tag_size_m;
  panel.tags.push_back(group);
  world.boxes.push_back(panel);
  world.walls.push_back({{{-3.0, -8.0}, {12.0, -8.0}, {12.0, 8.0}, {-3.0, 8.0}}, true, 3.0, 0.65});
  return world;
}

}  // namespace twintag::sim::testing
