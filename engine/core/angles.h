// Angles and circular arithmetic. Inside the engine angles are radians unless a
// name ends in `_deg`; files store degrees.
#pragma once

#include <cmath>
#include <vector>

namespace panopose {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// Wraps `a` into [-period/2, period/2). Never returns NaN for finite input.
double WrapSymmetric(double a, double period);
// Wraps `a` into [0, period).
double WrapPositive(double a, double period);

inline double WrapRad(double a) { return WrapSymmetric(a, kTwoPi); }   // [-pi, pi)
inline double WrapDeg(double a) { return WrapSymmetric(a, 360.0); }    // [-180, 180)

// eq. 4 — the shortest circular difference, signed: the value d in [-period/2,
// period/2) with a - b = d (mod period). The paper writes sigma_1 = a - b,
// sigma_2 = sigma_1 -/+ 360 and takes |min(sigma_1, sigma_2)|; for signed values
// `min` picks the more negative candidate (a = 10, b = 0 gives sigma_2 = -350 and
// a "distance" of 350), so we take the candidate of smallest magnitude instead.
double CircularDiff(double a, double b, double period);
inline double CircularDiffDeg(double a, double b) { return CircularDiff(a, b, 360.0); }
inline double CircularDiffRad(double a, double b) { return CircularDiff(a, b, kTwoPi); }

// eq. 4 as the paper uses it: the unsigned shortest circular distance in
// [0, period/2] (sigma(theta_1, theta_2) in the paper).
inline double CircularDist(double a, double b, double period) {
  return std::fabs(CircularDiff(a, b, period));
}
inline double CircularDistDeg(double a, double b) { return CircularDist(a, b, 360.0); }
inline double CircularDistRad(double a, double b) { return CircularDist(a, b, kTwoPi); }

// Weighted circular mean of angles (any period). Returns `fallback` when the
// resultant vector vanishes (empty input, or angles spread evenly round the circle).
double CircularMean(const std::vector<double>& angles, double period,
                    const std::vector<double>& weights = {}, double fallback = 0.0);

// Circular median: the sample that minimises the summed circular distance to all
// others (O(n^2); used for short hue lists). Returns `fallback` when empty.
double CircularMedian(std::vector<double> angles, double period, double fallback = 0.0);

}  // namespace panopose
