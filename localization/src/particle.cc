#include "twintag/localization/particle.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>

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

std::vector<Cluster> FindClusters(const std::vector<Particle>& particles, const BinSize& bins) {
  const int yaw_bins = YawBins(bins);
  std::unordered_map<long long, int> bin_label;  // Bin -> cluster (-1 unvisited).
  bin_label.reserve(particles.size() * 2);
  std::vector<long long> keys(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    keys[i] = BinKey(particles[i].map_from_base, bins);
    bin_label.emplace(keys[i], -1);
  }
  int clusters = 0;
  std::deque<long long> queue;
  for (auto& [key, label] : bin_label) {
    if (label >= 0) continue;
    label = clusters;
    queue.push_back(key);
    while (!queue.empty()) {
      const long long k = queue.front();
      queue.pop_front();
      const long long iyaw = k % kYawBinsMax;
      const long long iy = (k / kYawBinsMax) % kXYRange - kXYRange / 2;
      const long long ix = (k / kYawBinsMax) / kXYRange - kXYRange / 2;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int da = -1; da <= 1; ++da) {
            const long long nyaw = ((iyaw + da) % yaw_bins + yaw_bins) % yaw_bins;
            auto it = bin_label.find(Pack(ix + dx, iy + dy, nyaw));
            if (it != bin_label.end() && it->second < 0) {
              it->second = clusters;
              queue.push_back(it->first);
            }
          }
        }
      }
    }
    ++clusters;
  }
  std::vector<std::vector<Particle>> members(clusters);
  for (size_t i = 0; i < particles.size(); ++i) members[bin_label[keys[i]]].push_back(particles[i]);
  std::vector<Cluster> out(clusters);
  for (int c = 0; c < clusters; ++c) {
    for (const Particle& p : members[c]) out[c].weight += p.weight;
    out[c].count = static_cast<int>(members[c].size());
    out[c].spread = ComputeSpread(members[c]);
  }
  std::sort(out.begin(), out.end(), [](const Cluster& a, const Cluster& b) { return a.weight > b.weight; });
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
