#pragma once
// Items found by their time stamp within a tolerance (relations against
// poses, against scans): one sorted (t, index) table.

#include <algorithm>
#include <utility>
#include <vector>

namespace twintag::evaluation {

class TimeIndex {
 public:
  template <typename T, typename TimeOf>
  TimeIndex(const std::vector<T>& items, TimeOf time_of) {
    sorted_.reserve(items.size());
    for (size_t i = 0; i < items.size(); ++i) sorted_.emplace_back(time_of(items[i]), i);
    std::sort(sorted_.begin(), sorted_.end());
  }

  // Index of the first item at t within the tolerance, or -1.
  long Find(double t, double tolerance) const {
    const auto it =
        std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(t - tolerance, size_t{0}));
    if (it == sorted_.end() || it->first > t + tolerance) return -1;
    return static_cast<long>(it->second);
  }

 private:
  std::vector<std::pair<double, size_t>> sorted_;
};

}  // namespace twintag::evaluation
