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
  // Uncertainty of each valid joint (for de-biasing bone lengths, bone_lengths.h).
  // Model: every ray's error is isotropic perpendicular to it with the same
  // variance sigma^2 (metres^2) for all cameras of this joint. Then the
  // least-squares point has covariance sigma^2 A^-1, A = sum_c (I - u_c u_c^T), and
  // `noise_factor` = tr(A^-1) (two rays at angle g: 1/2 + 2/sin^2 g); `rss` is the
  // sum of squared perpendicular distances of the point to its rays (metres^2),
  // whose expectation is sigma^2 * dof, dof = 2 * rays - 3.
  std::array<double, kNumJoints> noise_factor{};
  std::array<double, kNumJoints> rss{};
  std::array<int, kNumJoints> dof{};
};

// Uses only the rig's input cameras.
NaiveTriangulationResult TriangulatePose(const Rig& rig, const MultiViewPose2D& views,
                                         const NaiveTriangulationOptions& options = {});

}  // namespace panopose
