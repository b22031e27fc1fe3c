// A body-shaped segment built from a 2D skeleton, for projects that have only
// OpenPose joints and video: thick limbs, a filled torso and a head disc, drawn in
// coordinates unwrapped about the neck so a person across the seam stays one mask.
#pragma once

#include <optional>

#include "engine/data/pose2d.h"
#include "engine/data/wrapped_mask.h"

namespace panopose {

struct SkeletonSegmentOptions {
  double min_confidence = 0.05;  // joints below are ignored
  int min_joints = 4;            // fewer present joints: no segment
  // Limb thickness as a fraction of the body scale (the longest of neck-hip,
  // shoulder span and the pose's vertical extent / 3).
  double limb_width = 0.30;
  double torso_pad = 0.12;
  double head_radius = 0.30;
  // Extend below the ankles (feet) by this fraction of the body scale.
  double foot_extend = 0.12;
};

// nullopt when the pose has too few joints. The mask is tight and wraps at the seam.
std::optional<WrappedMask> SegmentFromPose(const Pose2D& pose, int image_width, int image_height,
                                           const SkeletonSegmentOptions& options = {});

}  // namespace panopose
