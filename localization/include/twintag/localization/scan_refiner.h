#pragma once
// Sub-cell refinement of a pose estimate against the map: the scan's end
// points are fitted (Newton's method on the full Hessian) to the bicubically
// interpolated closeness exp(-d^2 / 2 sigma^2) of the distance field
// (closeness_surface.h), with a weak prior
// on the starting pose. A particle cloud cannot be sharper than its
// likelihood, and the likelihood of a 5 cm grid is flat within a cell; the
// interpolated closeness peaks at the middle of a wall's occupied band.

#include <Eigen/Core>
#include <string>

#include "twintag/common/enum_names.h"
#include "twintag/localization/closeness_surface.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/sensor_model.h"

namespace twintag::localization {

struct ScanRefinerOptions {
  double sigma_m = 0.05;          // Closeness width; about one cell.
  double max_correction_m = 0.3;  // Larger moves are refused (a different minimum).
  double max_correction_rad = 0.15;
  double translation_weight = 0.0;  // Prior pull, per metre.
  double rotation_weight = 0.0;     // Prior pull, per radian.
  int min_points = 20;
  int max_iterations = 15;
  // Effective noise of one end point across its wall (laser noise, the map's
  // cells, and the correlation of neighbouring points): scales the fit's
  // curvature into the information of the refined pose.
  double point_sigma_m = 0.012;
  std::string Check() const;
};

enum class RefineStatus { kOk, kTooFewPoints, kNoImprovement, kTooFar };
inline constexpr EnumName<RefineStatus> kRefineStatusNames[] = {
    {RefineStatus::kOk, "ok"},
    {RefineStatus::kTooFewPoints, "too_few_points"},
    {RefineStatus::kNoImprovement, "no_improvement"},
    {RefineStatus::kTooFar, "too_far"},
};
inline const char* RefineStatusName(RefineStatus status) { return NameOf(kRefineStatusNames, status); }

struct RefineSummary {
  RefineStatus status = RefineStatus::kTooFewPoints;
  Pose2 map_from_base;            // The refined pose when ok, else the input.
  double closeness_before = 0.0;  // Mean closeness of the end points, in [0, 1].
  double closeness_after = 0.0;
  int evaluations = 0;  // Passes over the points (each: cost, gradient, Hessian).
  // Information of map_from_base (x, y, yaw in the map frame) from the fit's
  // curvature there: a direction the scan cannot constrain (along a
  // corridor) has none. Zero when too few points.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

class ScanRefiner {
 public:
  // The field must outlive the refiner.
  ScanRefiner(const DistanceField* field, const ScanRefinerOptions& options);
  RefineSummary Refine(const ScanBeams& beams, const Pose2& initial_map_from_base) const;
  double MeanCloseness(const ScanBeams& beams, const Pose2& map_from_base) const;
  // MeanCloseness from each end point's cell (no interpolation): 5x cheaper,
  // for comparing places.
  double CellCloseness(const ScanBeams& beams, const Pose2& map_from_base) const;
  // The best CellCloseness of the poses map_from_base + s * direction
  // (x, y, yaw per unit s) for s in [-half_range, half_range] in steps of
  // `step`, leaving out |s| <= exclusion: another place along a direction
  // that fits as well. -1 when no candidate is left.
  double BestAlternativeAlong(const ScanBeams& beams, const Pose2& map_from_base,
                              const Eigen::Vector3d& direction, double half_range, double step,
                              double exclusion) const;
  // The information the beams give about a pose (see RefineSummary).
  Eigen::Matrix3d Information(const ScanBeams& beams, const Pose2& map_from_base) const;

 private:
  struct Evaluation;
  // The cost 1/2 sum (1 - closeness)^2 (plus the prior) at a pose in grid
  // metres, its gradient and Hessian, in one pass over the points.
  Evaluation Evaluate(const ScanBeams& beams, const Eigen::Vector3d& grid_from_base,
                      const Eigen::Vector3d& prior) const;
  Eigen::Matrix3d ToMapInformation(const Eigen::Matrix3d& wall_hessian_in_grid) const;

  const DistanceField* field_;
  ScanRefinerOptions options_;
  ClosenessSurface surface_;
};

}  // namespace twintag::localization
