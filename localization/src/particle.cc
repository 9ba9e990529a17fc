#include "twintag/localization/particle.h"

#include <algorithm>
#include <cmath>

#include "twintag/common/angles.h"

namespace twintag::localization {

ParticleSpread ComputeSpread(const std::vector<Particle>& particles) {
  ParticleSpread s;
  double total = 0.0, mx = 0.0, my = 0.0, c = 0.0, sn = 0.0;
  for (const Particle& p : particles) {
    total += p.weight;
    mx += p.weight * p.map_from_base.x;
    my += p.weight * p.map_from_base.y;
    c += p.weight * std::cos(p.map_from_base.yaw);
    sn += p.weight * std::sin(p.map_from_base.yaw);
  }
  if (!(total > 0.0)) return s;
  mx /= total;
  my /= total;
  c /= total;
  sn /= total;
  s.mean = Pose2(mx, my, std::atan2(sn, c));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Particle& p : particles) {
    const Eigen::Vector3d d(p.map_from_base.x - mx, p.map_from_base.y - my,
                            NormalizeAngle(p.map_from_base.yaw - s.mean.yaw));
    cov += (p.weight / total) * d * d.transpose();
  }
  const double resultant = std::min(1.0, std::hypot(c, sn));
  s.var_x = cov(0, 0);
  s.var_y = cov(1, 1);
  s.var_yaw = resultant > 1e-12 ? -2.0 * std::log(resultant) : 1e9;
  s.covariance = cov;
  return s;
}

namespace {

constexpr int kYawBinsMax = 4096;
constexpr long long kXYRange = 1LL << 21;  // Bins per axis, offset to be non-negative.

int YawBins(const BinSize& bins) {
  return std::clamp(static_cast<int>(std::ceil(2.0 * kPi / bins.yaw_rad)), 1, kYawBinsMax);
}

long long Pack(long long ix, long long iy, long long iyaw) {
  return ((ix + kXYRange / 2) * kXYRange + (iy + kXYRange / 2)) * kYawBinsMax + iyaw;
}

}  // namespace

long long BinKey(const Pose2& pose, const BinSize& bins) {
  const int yaw_bins = YawBins(bins);
  const long long ix = static_cast<long long>(std::floor(pose.x / bins.xy_m));
  const long long iy = static_cast<long long>(std::floor(pose.y / bins.xy_m));
  const double turn = (NormalizeAngle(pose.yaw) + kPi) / (2.0 * kPi);
  long long iyaw = static_cast<long long>(std::floor(turn * yaw_bins));
  iyaw = ((iyaw % yaw_bins) + yaw_bins) % yaw_bins;
  return Pack(ix, iy, iyaw);
}

namespace {

// Open addressing over the occupied bins (a few hundred): the 27-neighbour
// flood fill looks each one up often.
class BinTable {
 public:
  explicit BinTable(size_t expected) {
    size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    keys_.assign(capacity, kEmpty);
    values_.assign(capacity, -1);
    mask_ = capacity - 1;
  }
  // The slot of key, inserted if absent (then *inserted is set).
  size_t Insert(long long key, bool* inserted) {
    size_t i = Hash(key) & mask_;
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    *inserted = keys_[i] == kEmpty;
    keys_[i] = key;
    return i;
  }
  // The slot of key, or npos.
  size_t Find(long long key) const {
    size_t i = Hash(key) & mask_;
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return i;
      i = (i + 1) & mask_;
    }
    return kNone;
  }
  int& value(size_t slot) { return values_[slot]; }
  long long key(size_t slot) const { return keys_[slot]; }
  static constexpr size_t kNone = static_cast<size_t>(-1);

 private:
  static constexpr long long kEmpty = -1;  // Packed keys are non-negative.
  static size_t Hash(long long key) {
    return static_cast<size_t>((static_cast<unsigned long long>(key) * 0x9E3779B97F4A7C15ULL) >> 17);
  }
  std::vector<long long> keys_;
  std::vector<int> values_;
  size_t mask_ = 0;
};

}  // namespace

std::vector<Cluster> FindClusters(const std::vector<Particle>& particles, const BinSize& bins) {
  const int yaw_bins = YawBins(bins);
  // Bins in the order particles first occupy them; labels follow that order,
  // so equal-weight clusters come out in the same order on every platform.
  BinTable table(std::min<size_t>(particles.size(), 1 << 16));
  std::vector<size_t> slot_of(particles.size());
  std::vector<size_t> bins_in_order;
  for (size_t i = 0; i < particles.size(); ++i) {
    bool inserted = false;
    slot_of[i] = table.Insert(BinKey(particles[i].map_from_base, bins), &inserted);
    if (inserted) bins_in_order.push_back(slot_of[i]);
  }
  int clusters = 0;
  std::vector<size_t> queue;
  for (const size_t start : bins_in_order) {
    if (table.value(start) >= 0) continue;
    table.value(start) = clusters;
    queue.assign(1, start);
    while (!queue.empty()) {
      const long long k = table.key(queue.back());
      queue.pop_back();
      const long long iyaw = k % kYawBinsMax;
      const long long iy = (k / kYawBinsMax) % kXYRange - kXYRange / 2;
      const long long ix = (k / kYawBinsMax) / kXYRange - kXYRange / 2;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int da = -1; da <= 1; ++da) {
            const long long nyaw = ((iyaw + da) % yaw_bins + yaw_bins) % yaw_bins;
            const size_t slot = table.Find(Pack(ix + dx, iy + dy, nyaw));
            if (slot != BinTable::kNone && table.value(slot) < 0) {
              table.value(slot) = clusters;
              queue.push_back(slot);
            }
          }
        }
      }
    }
    ++clusters;
  }
  std::vector<std::vector<Particle>> members(clusters);
  for (size_t i = 0; i < particles.size(); ++i) members[table.value(slot_of[i])].push_back(particles[i]);
  std::vector<Cluster> out(clusters);
  for (int c = 0; c < clusters; ++c) {
    for (const Particle& p : members[c]) out[c].weight += p.weight;
    out[c].count = static_cast<int>(members[c].size());
    out[c].spread = ComputeSpread(members[c]);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Cluster& a, const Cluster& b) { return a.weight > b.weight; });
  return out;
}

std::vector<size_t> SystematicResample(const std::vector<Particle>& particles, int count, double u) {
  std::vector<size_t> out;
  if (particles.empty() || count <= 0) return out;
  out.reserve(count);
  const double step = 1.0 / count;
  double pointer = std::clamp(u, 0.0, std::nextafter(1.0, 0.0)) * step;
  double cumulative = particles[0].weight;
  size_t i = 0;
  for (int j = 0; j < count; ++j, pointer += step) {
    while (pointer >= cumulative && i + 1 < particles.size()) cumulative += particles[++i].weight;
    out.push_back(i);
  }
  return out;
}

int KldSampleCount(int occupied_bins, double pf_err, double pf_z) {
  if (occupied_bins <= 1) return 1;
  const double k = occupied_bins - 1;
  const double b = 2.0 / (9.0 * k);
  const double x = 1.0 - b + std::sqrt(b) * pf_z;
  const double n = std::ceil(k / (2.0 * pf_err) * x * x * x);
  return n > 1e9 ? 1000000000 : static_cast<int>(n);
}

}  // namespace twintag::localization
