#include "twintag/localization/tag_fix.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>

#include "twintag/common/angles.h"

namespace twintag::localization {
namespace {

Eigen::Matrix2d Rot(double yaw) { return Pose2(0, 0, yaw).rotation(); }

double LargestEigenvalue(const Eigen::Matrix2d& symmetric) {
  const double mean = 0.5 * (symmetric(0, 0) + symmetric(1, 1));
  const double half_diff = 0.5 * (symmetric(0, 0) - symmetric(1, 1));
  return mean + std::hypot(half_diff, symmetric(0, 1));
}

Eigen::Matrix2d MapPositionCovariance(const tagdb::TagRecord& record) {
  if (!record.covariance) return Eigen::Matrix2d::Zero();
  return record.covariance->topLeftCorner<2, 2>();
}

// The paper's closed form: yaw from the two baselines, translation from the
// midpoints (the least-squares answer for two equally weighted points).
Pose2 DualClosedForm(const Eigen::Vector2d& b1, const Eigen::Vector2d& b2, const Eigen::Vector2d& m1,
                     const Eigen::Vector2d& m2) {
  const Eigen::Vector2d db = b2 - b1;
  const Eigen::Vector2d dm = m2 - m1;
  const double yaw = NormalizeAngle(std::atan2(dm.y(), dm.x()) - std::atan2(db.y(), db.x()));
  const Eigen::Vector2d t = 0.5 * (m1 + m2) - Rot(yaw) * (0.5 * (b1 + b2));
  return Pose2(t.x(), t.y(), yaw);
}

Eigen::Vector3d PoseDelta(const Pose2& a, const Pose2& b) {
  return {a.x - b.x, a.y - b.y, NormalizeAngle(a.yaw - b.yaw)};
}

std::string Join(const std::vector<int>& ids) {
  std::ostringstream s;
  for (size_t i = 0; i < ids.size(); ++i) s << (i ? "," : "") << ids[i];
  return s.str();
}

struct KnownTag {
  const TagObservation* observation;
  const tagdb::TagRecord* record;
  Eigen::Vector2d in_base;
  Eigen::Vector2d in_map;
  Eigen::Matrix2d base_cov;
  Eigen::Matrix2d map_cov;
};

std::vector<KnownTag> Known(const std::vector<TagObservation>& observations,
                            const tagdb::TagDatabase& database, std::vector<int>* unknown) {
  std::vector<KnownTag> out;
  for (const TagObservation& o : observations) {
    const tagdb::TagRecord* record = database.Find(o.id);
    if (!record) {
      unknown->push_back(o.id);
      continue;
    }
    out.push_back({&o, record, o.base_from_tag.translation().head<2>(),
                   record->map_from_tag.translation().head<2>(), o.position_covariance.topLeftCorner<2, 2>(),
                   MapPositionCovariance(*record)});
  }
  return out;
}

// Weighted Gauss-Newton over (x, y, yaw), in place from `pose`.
void RefineRigidFit(const std::vector<KnownTag>& tags, Pose2* pose) {
  for (int iteration = 0; iteration < 6; ++iteration) {
    const Eigen::Matrix2d r = Rot(pose->yaw);
    const Eigen::Matrix2d dr = r * (Eigen::Matrix2d() << 0, -1, 1, 0).finished();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const KnownTag& k : tags) {
      const Eigen::Vector2d residual = r * k.in_base + pose->translation() - k.in_map;
      const Eigen::Matrix2d cov =
          r * k.base_cov * r.transpose() + k.map_cov + 1e-10 * Eigen::Matrix2d::Identity();
      const Eigen::Matrix2d w = cov.inverse();
      Eigen::Matrix<double, 2, 3> j;
      j << Eigen::Matrix2d::Identity(), dr * k.in_base;
      h += j.transpose() * w * j;
      g += j.transpose() * w * residual;
    }
    const Eigen::Vector3d step = -h.ldlt().solve(g);
    *pose = Pose2(pose->x + step.x(), pose->y + step.y(), NormalizeAngle(pose->yaw + step.z()));
    if (step.norm() < 1e-12) break;
  }
}

// A fit's covariance by sigma points, not by its Jacobian: seen from far
// away, a small yaw error swings the robot through an arc whose bow (lever
// arm times yaw error squared) exceeds the tags' lateral precision, and a
// first-order covariance claims that bow impossible (mean NEES 10-40 at
// 6-9 m on rendered dual fixes, bench/tag-model). Each tag's position in
// base_link and in the map is moved along its covariance's axes, the fit
// solved again; the spread is taken about the estimate, so the bow counts.
Eigen::Matrix3d SigmaPointCovariance(const std::vector<KnownTag>& tags, const Pose2& estimate,
                                     const std::function<Pose2(const std::vector<KnownTag>&)>& solve) {
  struct Offset {
    size_t tag;
    bool in_map;
    Eigen::Vector2d step;
  };
  std::vector<Offset> offsets;
  for (size_t i = 0; i < tags.size(); ++i) {
    for (const bool in_map : {false, true}) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(in_map ? tags[i].map_cov : tags[i].base_cov);
      for (int k = 0; k < 2; ++k) {
        if (eigen.eigenvalues()[k] > 0.0)
          offsets.push_back({i, in_map, std::sqrt(eigen.eigenvalues()[k]) * eigen.eigenvectors().col(k)});
      }
    }
  }
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  if (offsets.empty()) return covariance;
  const double spread_sq = static_cast<double>(offsets.size());
  std::vector<KnownTag> moved = tags;
  for (const Offset& o : offsets) {
    for (const double sign : {-1.0, 1.0}) {
      Eigen::Vector2d& point = o.in_map ? moved[o.tag].in_map : moved[o.tag].in_base;
      const Eigen::Vector2d original = point;
      point += sign * std::sqrt(spread_sq) * o.step;
      const Eigen::Vector3d d = PoseDelta(solve(moved), estimate);
      covariance += d * d.transpose();
      point = original;
    }
  }
  return covariance / (2.0 * spread_sq);
}

}  // namespace

std::string TagFixOptions::Check() const {
  if (!(min_baseline_m > 0.0)) return "min_baseline_m must be > 0";
  if (!(baseline_tolerance_m > 0.0)) return "baseline_tolerance_m must be > 0";
  if (!(min_view_angle_deg >= 0.0 && min_view_angle_deg < 90.0))
    return "min_view_angle_deg must be in [0, 90)";
  if (!(outlier_sigma > 0.0) || !(outlier_min_m > 0.0)) return "outlier thresholds must be > 0";
  return "";
}

TagFix SingleTagFix(const TagObservation& observation, const tagdb::TagDatabase& database) {
  TagFix fix;
  fix.method = TagFixMethod::kSingle;
  const tagdb::TagRecord* record = database.Find(observation.id);
  if (!record) {
    fix.status = TagFixStatus::kTooFewTags;
    fix.reason = "tag " + std::to_string(observation.id) + " is not in the tag database";
    fix.tags_rejected = {observation.id};
    return fix;
  }
  // params: translation (3) and a rotation vector (3) of base_from_tag.
  const auto solve = [&](const Eigen::Matrix<double, 6, 1>& p) {
    Eigen::Isometry3d base_from_tag = observation.base_from_tag;
    base_from_tag.translation() += p.head<3>();
    const Eigen::Vector3d w = p.tail<3>();
    if (w.norm() > 0.0) {
      base_from_tag.linear() = base_from_tag.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
    }
    return Pose2::FromIsometry3(record->map_from_tag * base_from_tag.inverse());
  };
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  fix.map_from_base = solve(zero);
  Eigen::Matrix<double, 6, 6> input = Eigen::Matrix<double, 6, 6>::Zero();
  input.topLeftCorner<3, 3>() = observation.position_covariance;
  input.bottomRightCorner<3, 3>() =
      std::pow(std::max(observation.rotation_sigma_rad, 1e-4), 2) * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 6> j;
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 6, 1> step = zero;
    step[i] = 1e-6;
    j.col(i) = (PoseDelta(solve(step), solve(-step))) / 2e-6;
  }
  fix.covariance = j * input * j.transpose();
  if (record->covariance) {
    // The tag's own pose uncertainty, through the same lever arm (first order).
    Eigen::Matrix<double, 3, 6> jm;
    for (int i = 0; i < 6; ++i) {
      const auto perturbed = [&](double h) {
        Eigen::Matrix<double, 6, 1> p = zero;
        p[i] = h;
        Eigen::Isometry3d map_from_tag = record->map_from_tag;
        const Eigen::Vector3d w = p.tail<3>();
        if (w.norm() > 0.0)
          map_from_tag.linear() =
              Eigen::AngleAxisd(w.norm(), w.normalized()).matrix() * map_from_tag.linear();
        map_from_tag.translation() += p.head<3>();
        return Pose2::FromIsometry3(map_from_tag * observation.base_from_tag.inverse());
      };
      jm.col(i) = PoseDelta(perturbed(1e-6), perturbed(-1e-6)) / 2e-6;
    }
    fix.covariance += jm * (*record->covariance) * jm.transpose();
  }
  fix.status = TagFixStatus::kOk;
  fix.tags_used = {observation.id};
  return fix;
}

TagFix DualTagFix(const TagObservation& a, const TagObservation& b, const tagdb::TagDatabase& database,
                  const TagFixOptions& options) {
  TagFix fix;
  fix.method = TagFixMethod::kDual;
  std::vector<int> unknown;
  const std::vector<TagObservation> both = {a, b};
  const std::vector<KnownTag> known = Known(both, database, &unknown);
  if (known.size() < 2) {
    fix.status = TagFixStatus::kTooFewTags;
    fix.reason = "tag " + Join(unknown) + " is not in the tag database";
    fix.tags_rejected = unknown;
    return fix;
  }
  fix.tags_used = {a.id, b.id};
  const KnownTag& k1 = known[0];
  const KnownTag& k2 = known[1];
  const double measured = (k2.in_base - k1.in_base).norm();
  const double surveyed = (k2.in_map - k1.in_map).norm();
  std::ostringstream why;
  if (measured < options.min_baseline_m || surveyed < options.min_baseline_m) {
    why << "tags " << a.id << " and " << b.id << " are " << std::min(measured, surveyed)
        << " m apart, below min_baseline " << options.min_baseline_m << " m";
    fix.status = TagFixStatus::kRejected;
    fix.reason = why.str();
    return fix;
  }
  const Eigen::Vector2d dir = (k2.in_base - k1.in_base) / measured;
  const double baseline_sigma =
      std::sqrt(dir.dot((k1.base_cov + k2.base_cov + k1.map_cov + k2.map_cov) * dir));
  if (std::abs(measured - surveyed) > options.baseline_tolerance_m + 4.0 * baseline_sigma) {
    why << "tags " << a.id << " and " << b.id << " measure " << measured << " m apart but were surveyed "
        << surveyed << " m apart (moved or misidentified)";
    fix.status = TagFixStatus::kRejected;
    fix.reason = why.str();
    return fix;
  }
  const Eigen::Vector2d camera = 0.5 * (a.camera_in_base + b.camera_in_base).head<2>();
  const Eigen::Vector2d ray = 0.5 * (k1.in_base + k2.in_base) - camera;
  const double sin_angle = std::abs(dir.x() * ray.y() - dir.y() * ray.x()) / std::max(ray.norm(), 1e-9);
  const bool collinear = sin_angle < std::sin(RadFromDeg(options.min_view_angle_deg));
  fix.map_from_base = DualClosedForm(k1.in_base, k2.in_base, k1.in_map, k2.in_map);
  fix.covariance = SigmaPointCovariance({k1, k2}, fix.map_from_base, [](const std::vector<KnownTag>& t) {
    return DualClosedForm(t[0].in_base, t[1].in_base, t[0].in_map, t[1].in_map);
  });
  if (collinear) {
    why << "tags " << a.id << " and " << b.id << " are nearly in line with the camera ("
        << DegFromRad(std::asin(sin_angle)) << " deg < " << options.min_view_angle_deg << " deg)";
    fix.status = TagFixStatus::kAmbiguous;
    fix.reason = why.str();
    return fix;
  }
  fix.status = TagFixStatus::kOk;
  return fix;
}

TagFix MultiTagFix(const std::vector<TagObservation>& observations, const tagdb::TagDatabase& database,
                   const TagFixOptions& options) {
  TagFix fix;
  fix.method = TagFixMethod::kMulti;
  std::vector<int> unknown;
  const std::vector<KnownTag> known = Known(observations, database, &unknown);
  fix.tags_rejected = unknown;
  if (known.size() < 2) {
    fix.status = TagFixStatus::kTooFewTags;
    fix.reason = std::to_string(known.size()) + " known tag(s) in view" +
                 (unknown.empty() ? "" : "; not in the database: " + Join(unknown));
    return fix;
  }
  // Hypotheses from every pair; the one most tags agree with wins, so one
  // moved tag cannot pull the fit (n <= a dozen tags in view: cheap).
  const auto inliers_of = [&](const Pose2& pose, double* cost) {
    std::vector<size_t> in;
    *cost = 0.0;
    const Eigen::Matrix2d r = pose.rotation();
    for (size_t i = 0; i < known.size(); ++i) {
      const Eigen::Vector2d residual = r * known[i].in_base + pose.translation() - known[i].in_map;
      const Eigen::Matrix2d cov = r * known[i].base_cov * r.transpose() + known[i].map_cov;
      const double sigma = std::sqrt(std::max(LargestEigenvalue(cov), 0.0));
      const double limit = std::max(options.outlier_min_m, options.outlier_sigma * sigma);
      if (residual.norm() <= limit) {
        in.push_back(i);
        *cost += residual.norm();
      }
    }
    return in;
  };
  std::vector<size_t> best;
  double best_cost = 0.0;
  for (size_t i = 0; i < known.size(); ++i) {
    for (size_t j = i + 1; j < known.size(); ++j) {
      if ((known[j].in_base - known[i].in_base).norm() < options.min_baseline_m) continue;
      const Pose2 hypothesis =
          DualClosedForm(known[i].in_base, known[j].in_base, known[i].in_map, known[j].in_map);
      double cost = 0.0;
      const std::vector<size_t> in = inliers_of(hypothesis, &cost);
      if (in.size() > best.size() || (in.size() == best.size() && cost < best_cost)) {
        best = in;
        best_cost = cost;
      }
    }
  }
  if (best.size() < 2) {
    fix.status = TagFixStatus::kRejected;
    fix.reason = "no two tags agree on a pose (all tag pairs closer than min_baseline or inconsistent)";
    return fix;
  }
  std::vector<KnownTag> inliers;
  for (size_t i = 0; i < known.size(); ++i) {
    if (std::find(best.begin(), best.end(), i) != best.end()) {
      inliers.push_back(known[i]);
      fix.tags_used.push_back(known[i].observation->id);
    } else {
      fix.tags_rejected.push_back(known[i].observation->id);
    }
  }
  if (inliers.size() == 2) {
    TagFix dual = DualTagFix(*inliers[0].observation, *inliers[1].observation, database, options);
    dual.tags_rejected = fix.tags_rejected;
    if (!fix.tags_rejected.empty() && dual.ok())
      dual.reason = "outliers rejected: " + Join(fix.tags_rejected);
    return dual;
  }
  Pose2 pose = DualClosedForm(inliers.front().in_base, inliers.back().in_base, inliers.front().in_map,
                              inliers.back().in_map);
  RefineRigidFit(inliers, &pose);
  fix.covariance = SigmaPointCovariance(inliers, pose, [&pose](const std::vector<KnownTag>& t) {
    Pose2 moved = pose;
    RefineRigidFit(t, &moved);
    return moved;
  });
  fix.map_from_base = pose;
  fix.status = TagFixStatus::kOk;
  if (!fix.tags_rejected.empty()) fix.reason = "outliers rejected: " + Join(fix.tags_rejected);
  return fix;
}

TagFix BestTagFix(const std::vector<TagObservation>& observations, const tagdb::TagDatabase& database,
                  const TagFixOptions& options) {
  if (observations.size() >= 3) return MultiTagFix(observations, database, options);
  if (observations.size() == 2) return DualTagFix(observations[0], observations[1], database, options);
  TagFix fix;
  fix.status = TagFixStatus::kTooFewTags;
  fix.reason = observations.empty() ? "no tag in view" : "one tag in view; dual-tag start-up needs two";
  return fix;
}

}  // namespace twintag::localization
