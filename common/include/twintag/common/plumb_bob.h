#pragma once
// The plumb_bob (OpenCV / ROS) distortion of a normalised image point, as a
// template so Ceres cost functors and CameraModel share one formula.
// k = {k1, k2, p1, p2, k3}.

namespace twintag {

template <typename T, typename K>
void PlumbBobDistort(const K* k, const T& x, const T& y, T* xd, T* yd) {
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  *xd = x * radial + T(2.0) * k[2] * x * y + k[3] * (r2 + T(2.0) * x * x);
  *yd = y * radial + k[2] * (r2 + T(2.0) * y * y) + T(2.0) * k[3] * x * y;
}

}  // namespace twintag
