// 2D joints in OpenPose COCO-18 order, as detectors (or the user) give them.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/skeleton/skeleton_def.h"

namespace panopose {

struct Keypoint2D {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // pixels, centres at integers
  double confidence = 0.0;  // 0 = missing (never a joint at (0, 0))
  bool present() const { return confidence > 0.0; }
};

struct Pose2D {
  std::array<Keypoint2D, kNumJoints> joints{};
  double score = 0.0;  // detector's person score, if any
  int NumPresent(double min_confidence = 0.0) const {
    int n = 0;
    for (const auto& k : joints) n += k.confidence > min_confidence;
    return n;
  }
};

// 3D joints of one person in one frame (world, metres); `valid[j]` false = unknown.
struct Pose3D {
  std::array<Eigen::Vector3d, kNumJoints> joints{};
  std::array<bool, kNumJoints> valid{};
};

}  // namespace panopose
