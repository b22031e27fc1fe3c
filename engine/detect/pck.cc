#include "engine/detect/pck.h"

#include <algorithm>
#include <optional>
#include <tuple>

namespace panopose {
namespace {

double Reference(const PckPerson& p, PckReference ref) {
  if (ref == PckReference::kBoxSize) return std::max(p.box[2], p.box[3]);
  const auto& ls = p.truth.joints[kLShoulder];
  const auto& rh = p.truth.joints[kRHip];
  if (ls.present() && rh.present()) return (ls.px - rh.px).norm();
  return std::max(p.box[2], p.box[3]) * 0.4;  // no torso: a box-based stand-in
}

// (correct, counted) for one pair.
std::pair<int, int> Score(const PckPerson& t, const Pose2D* pred, double alpha, PckReference ref) {
  const double thr = alpha * Reference(t, ref);
  int correct = 0, counted = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kNeck || !t.truth.joints[j].present()) continue;
    ++counted;
    if (pred && pred->joints[j].present() && (pred->joints[j].px - t.truth.joints[j].px).norm() <= thr) ++correct;
  }
  return {correct, counted};
}

}  // namespace

PckResult PckMatched(const std::vector<PckPerson>& truth, const std::vector<std::optional<Pose2D>>& predictions,
                     double alpha, PckReference reference) {
  PckResult r;
  for (size_t i = 0; i < truth.size(); ++i) {
    const Pose2D* p = i < predictions.size() && predictions[i] ? &*predictions[i] : nullptr;
    const auto [c, n] = Score(truth[i], p, alpha, reference);
    if (n == 0) continue;
    ++r.people;
    r.matched += p != nullptr;
    r.correct += c;
    r.counted += n;
  }
  return r;
}

PckResult PckUnmatched(const std::vector<PckPerson>& truth, const std::vector<Pose2D>& predictions, double alpha,
                       PckReference reference) {
  std::vector<std::tuple<int, size_t, size_t>> pairs;  // (-correct, truth, prediction)
  for (size_t i = 0; i < truth.size(); ++i)
    for (size_t k = 0; k < predictions.size(); ++k) {
      const int c = Score(truth[i], &predictions[k], alpha, reference).first;
      if (c > 0) pairs.emplace_back(-c, i, k);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::optional<Pose2D>> assigned(truth.size());
  std::vector<bool> used(predictions.size(), false);
  for (const auto& [neg, i, k] : pairs) {
    if (assigned[i] || used[k]) continue;
    assigned[i] = predictions[k];
    used[k] = true;
  }
  return PckMatched(truth, assigned, alpha, reference);
}

}  // namespace panopose
