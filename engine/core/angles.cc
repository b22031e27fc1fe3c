#include "engine/core/angles.h"

#include <algorithm>

namespace panopose {

double WrapPositive(double a, double period) {
  if (!std::isfinite(a)) return 0.0;
  double r = std::fmod(a, period);
  if (r < 0) r += period;
  if (r >= period) r -= period;  // fmod rounding can land exactly on `period`
  return r;
}

double WrapSymmetric(double a, double period) {
  if (!std::isfinite(a)) return 0.0;
  const double half = 0.5 * period;
  double r = WrapPositive(a + half, period) - half;
  if (r >= half) r -= period;
  return r;
}

double CircularDiff(double a, double b, double period) {
  // Candidates sigma_1 = a - b and sigma_1 +/- period; wrapping picks the one of
  // smallest magnitude (see the header for why not min()).
  return WrapSymmetric(a - b, period);
}

double CircularMean(const std::vector<double>& angles, double period,
                    const std::vector<double>& weights, double fallback) {
  double s = 0, c = 0;
  const double k = kTwoPi / period;
  for (size_t i = 0; i < angles.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    s += w * std::sin(angles[i] * k);
    c += w * std::cos(angles[i] * k);
  }
  if (std::hypot(s, c) < 1e-12) return fallback;
  return WrapSymmetric(std::atan2(s, c) / k, period);
}

double CircularMedian(std::vector<double> angles, double period, double fallback) {
  if (angles.empty()) return fallback;
  double best = angles[0], best_cost = 1e300;
  for (double cand : angles) {
    double cost = 0;
    for (double a : angles) cost += CircularDist(a, cand, period);
    if (cost < best_cost) {
      best_cost = cost;
      best = cand;
    }
  }
  return best;
}

}  // namespace panopose
