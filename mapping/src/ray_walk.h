#pragma once
// The cells of a ray from one lattice cell to another. A return's ray walks
// Bresenham's line (8-connected: the fewest cells, as the matcher expects);
// a ray that must stop at walls walks 4-connected (every step changes x or y,
// never both), so it cannot slip between two diagonally touching wall cells.

#include <Eigen/Core>
#include <cstdlib>

namespace twintag::mapping::internal {

enum class Connectivity { kEight, kFour };

// Calls visit(cell) for every cell from `from` up to, not including, `to`;
// stops early when visit returns false. Returns whether the walk reached `to`.
template <typename Visit>
bool WalkRay(const Eigen::Vector2i& from, const Eigen::Vector2i& to, Connectivity connectivity,
             Visit&& visit) {
  Eigen::Vector2i c = from;
  const long dx = std::abs(to.x() - c.x()), dy = std::abs(to.y() - c.y());
  const int sx = c.x() < to.x() ? 1 : -1, sy = c.y() < to.y() ? 1 : -1;
  if (connectivity == Connectivity::kEight) {
    long error = dx - dy;
    while (c != to) {
      if (!visit(c)) return false;
      const long e2 = 2 * error;
      if (e2 >= -dy) {
        error -= dy;
        c.x() += sx;
      }
      if (e2 <= dx) {
        error += dx;
        c.y() += sy;
      }
    }
    return true;
  }
  // error = (2 * steps in y + 1) * dx - (2 * steps in x + 1) * dy: positive
  // when the line leaves the cell through its x edge first.
  long error = dx - dy;
  while (c != to) {
    if (!visit(c)) return false;
    if (error > 0 || (error == 0 && dx >= dy)) {
      c.x() += sx;
      error -= 2 * dy;
    } else {
      c.y() += sy;
      error += 2 * dx;
    }
  }
  return true;
}

}  // namespace twintag::mapping::internal
