// PCK (percentage of correct keypoints) of predicted 2D poses against ground truth.
// A predicted joint is correct when it is present and within alpha x the person's
// reference size of the ground-truth joint; ground-truth joints that are missing
// are not counted; a person without a matched prediction counts all its joints as
// wrong. Reference size: the larger side of the ground-truth box ("bbox", the
// mmpose convention for COCO-style data) or the torso diameter (distance from the
// left shoulder to the right hip, "torso"; stricter).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "engine/data/pose2d.h"

namespace panopose {

enum class PckReference { kBoxSize, kTorso };

struct PckPerson {
  Pose2D truth;
  std::array<double, 4> box{0, 0, 0, 0};  // ground-truth [x, y, w, h]
};

struct PckResult {
  int correct = 0, counted = 0;
  int people = 0, matched = 0;
  double Value() const { return counted ? static_cast<double>(correct) / counted : 0.0; }
};

// Joints compared: the 17 COCO joints (the neck is derived, so it is skipped).
// `predictions[i]` is the prediction for `truth[i]` (nullopt: none).
PckResult PckMatched(const std::vector<PckPerson>& truth, const std::vector<std::optional<Pose2D>>& predictions,
                     double alpha, PckReference reference);
// Predictions not in ground-truth order: each person takes the unused prediction
// with the most correct joints (greedy, best pairs first).
PckResult PckUnmatched(const std::vector<PckPerson>& truth, const std::vector<Pose2D>& predictions, double alpha,
                       PckReference reference);

}  // namespace panopose
