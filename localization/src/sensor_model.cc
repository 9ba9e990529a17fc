#include "twintag/localization/sensor_model.h"

#include <algorithm>
#include <cmath>

namespace twintag::localization {
namespace {

// Multiplies each weight by the model's likelihood; returns the sum of prior
// weight x likelihood (the expected likelihood when the weights sum to one).
template <typename Model>
double WeighParticles(const Model& model, const ScanBeams& beams, std::vector<Particle>* particles) {
  double total = 0.0;
  for (Particle& particle : *particles) {
    const double likelihood = model.Likelihood(beams, particle.map_from_base);
    total += particle.weight * likelihood;
    particle.weight *= likelihood;
  }
  return total;
}

}  // namespace

BeamDirections BeamDirections::Of(const LaserSpec& laser) {
  BeamDirections d;
  for (int i = 0; i < laser.beams; ++i) {
    const double bearing = laser.base_from_laser.yaw + laser.BearingOf(i);
    d.bearing_in_base.push_back(bearing);
    d.cos.push_back(std::cos(bearing));
    d.sin.push_back(std::sin(bearing));
  }
  return d;
}

ScanBeams SelectBeams(const Scan& scan, const LaserSpec& laser, const BeamSelection& selection,
                      const BeamDirections* directions) {
  ScanBeams out;
  out.base_from_laser = laser.base_from_laser;
  out.range_max_m = selection.range_max_m;
  const int n = static_cast<int>(scan.ranges_m.size());
  if (n == 0) return out;
  // nav2 picks every step-th beam; so do we, so one beam per step is considered.
  const int step = selection.max_beams <= 1 || selection.max_beams >= n
                       ? 1
                       : std::max(1, (n - 1) / (selection.max_beams - 1));
  const Eigen::Vector2d laser_in_base = laser.base_from_laser.translation();
  for (int window = 0; window < n; window += step) {
    // The window's first measured beam: on an interleaved beam grid (CARMEN
    // start angles moving by a fraction of the step) most beams of a scan are
    // NaN, and a fixed stride could land on none of its readings.
    int i = window;
    while (i + 1 < std::min(n, window + step) && std::isnan(scan.ranges_m[i])) ++i;
    const float r = scan.ranges_m[i];
    if (std::isnan(r)) continue;
    if (std::isinf(r) || r >= selection.range_max_m) {
      ++out.no_return;
      continue;
    }
    if (r <= selection.range_min_m) continue;
    const bool cached = directions != nullptr && i < static_cast<int>(directions->cos.size());
    const double bearing =
        cached ? directions->bearing_in_base[i] : laser.base_from_laser.yaw + laser.BearingOf(i);
    out.range_m.push_back(r);
    out.bearing_in_base.push_back(static_cast<float>(bearing));
    const Eigen::Vector2d direction = cached ? Eigen::Vector2d(directions->cos[i], directions->sin[i])
                                             : Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    const Eigen::Vector2d end = laser_in_base + r * direction;
    out.end_in_base.push_back(end.cast<float>());
  }
  return out;
}

LikelihoodFieldModel::LikelihoodFieldModel(const DistanceField* field, const LikelihoodFieldParams& params,
                                           double range_max_m)
    : field_(field) {
  const int entries = (DistanceField::kMaxCode >> kLutShift) + 1;
  pz_cubed_.resize(entries);
  const double rand_term = range_max_m > 0.0 ? params.z_rand / range_max_m : 0.0;
  for (int i = 0; i < entries; ++i) {
    const double d = field->CodeToMetres(static_cast<uint16_t>(
        std::min<int>(DistanceField::kMaxCode, (i << kLutShift) + (1 << (kLutShift - 1)))));
    const double pz =
        params.z_hit * std::exp(-d * d / (2.0 * params.sigma_hit * params.sigma_hit)) + rand_term;
    pz_cubed_[i] = static_cast<float>(pz * pz * pz);
  }
}

double LikelihoodFieldModel::Likelihood(const ScanBeams& beams, const Pose2& map_from_base) const {
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  const float c = static_cast<float>(std::cos(grid_from_base.yaw));
  const float s = static_cast<float>(std::sin(grid_from_base.yaw));
  const float tx = static_cast<float>(grid_from_base.x);
  const float ty = static_cast<float>(grid_from_base.y);
  float p = 1.0f;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    const float gx = c * e.x() - s * e.y() + tx;
    const float gy = s * e.x() + c * e.y() + ty;
    p += pz_cubed_[field_->CodeAtGridPoint(gx, gy) >> kLutShift];
  }
  return p;
}

double LikelihoodFieldModel::Weigh(const ScanBeams& beams, std::vector<Particle>* particles) const {
  return WeighParticles(*this, beams, particles);
}

BeamModel::BeamModel(const mapping::OccupancyGrid* grid, const BeamModelParams& params)
    : grid_(grid), params_(params) {}

double BeamModel::CastRay(const Eigen::Vector2d& from_in_map, double bearing_in_map,
                          double range_max_m) const {
  // Steps of half a cell: cheap and accurate to the cell size.
  const double step = 0.5 * grid_->resolution();
  const Eigen::Vector2d dir(std::cos(bearing_in_map), std::sin(bearing_in_map));
  for (double r = 0.0; r < range_max_m; r += step) {
    const Eigen::Vector2i cell = grid_->CellOf(from_in_map + r * dir);
    if (!grid_->InBounds(cell.x(), cell.y())) return range_max_m;
    if (grid_->IsOccupied(cell.x(), cell.y())) return r;
  }
  return range_max_m;
}

double BeamModel::Likelihood(const ScanBeams& beams, const Pose2& map_from_base) const {
  const Pose2 map_from_laser = map_from_base * beams.base_from_laser;
  const double range_max = beams.range_max_m;
  double p = 1.0;
  for (size_t i = 0; i < beams.range_m.size(); ++i) {
    const double bearing = map_from_base.yaw + beams.bearing_in_base[i];
    const double expected = CastRay(map_from_laser.translation(), bearing, range_max);
    const double z = beams.range_m[i];
    const double dz = z - expected;
    double pz = params_.z_hit * std::exp(-dz * dz / (2.0 * params_.sigma_hit * params_.sigma_hit));
    if (z < expected) {
      pz += params_.z_short * params_.lambda_short * std::exp(-params_.lambda_short * z);
    }
    if (z >= range_max) pz += params_.z_max;
    if (z < range_max) pz += params_.z_rand / range_max;
    p += pz * pz * pz;
  }
  return p;
}

double BeamModel::Weigh(const ScanBeams& beams, std::vector<Particle>* particles) const {
  return WeighParticles(*this, beams, particles);
}

double ScanFit(const DistanceField& field, const ScanBeams& beams, const Pose2& map_from_base,
               double hit_distance_m) {
  if (beams.end_in_base.empty()) return 0.0;
  int hits = 0;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    if (field.DistanceAt(map_from_base * e.cast<double>()) <= hit_distance_m) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(beams.end_in_base.size());
}

}  // namespace twintag::localization
