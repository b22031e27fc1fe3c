// Naive per-joint triangulation (section 3.3): every joint seen with enough
// confidence by at least two input cameras is triangulated from its bearing rays.
// This is both the bone-length source and the baseline the fit is scored against.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "engine/camera/rig.h"
#include "engine/data/pose2d.h"
#include "engine/geometry/triangulation.h"

namespace panopose {

// One person in one frame: an optional 2D skeleton per rig camera (indexed like
// Rig::cameras; entries for evaluation cameras are ignored by the fitter).
using MultiViewPose2D = std::vector<std::optional<Pose2D>>;

struct NaiveTriangulationOptions {
  double min_confidence = 0.1;
  RayTriangulationOptions rays;
};

struct NaiveTriangulationResult {
  Pose3D pose;  // valid[j]: triangulated with status kOk
  std::array<TriangulationStatus, kNumJoints> status{};
  std::array<int, kNumJoints> num_views{};  // cameras that saw the joint
};

// Uses only the rig's input cameras.
NaiveTriangulationResult TriangulatePose(const Rig& rig, const MultiViewPose2D& views,
                                         const NaiveTriangulationOptions& options = {});

}  // namespace panopose
