#pragma once
// Angle constants and conversions, written once. The conversions keep the
// operation order `x * 180 / pi`, so replacing a hand-written one changes no
// output bit.

namespace twintag {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

inline constexpr double DegFromRad(double rad) { return rad * 180.0 / kPi; }
inline constexpr double RadFromDeg(double deg) { return deg * kPi / 180.0; }

}  // namespace twintag
