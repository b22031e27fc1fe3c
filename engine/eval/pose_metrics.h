// 3D pose evaluation: MPJPE and PA-MPJPE against ground-truth 3D joints, and the
// paper's Table 3 protocol (section 4.2): project the estimate onto the
// evaluation-only camera and measure the pixel error against that camera's 2D joints.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "engine/camera/rig.h"
#include "engine/data/pose2d.h"

namespace panopose {

struct PoseErrors {
  double mpjpe_mm = 0;     // mean per-joint position error
  double pa_mpjpe_mm = 0;  // after a per-frame similarity (Procrustes with scale) alignment
  std::array<double, kNumJoints> per_joint_mm{};  // MPJPE per joint (0 where none)
  long joints = 0;         // (frame, joint) pairs scored
  int frames = 0;          // frames with at least one scored joint
  int pa_frames = 0;       // frames with >= 3 joints (PA-MPJPE needs them)
};

// Scores joints valid in both `estimate[f]` and `gt[f]` (and in `mask[f]` when a
// mask is given, e.g. to compare two methods on the same joints). Frames beyond
// the shorter sequence are ignored.
PoseErrors ComputePoseErrors(const std::vector<Pose3D>& estimate, const std::vector<Pose3D>& gt,
                             const std::vector<Pose3D>* mask = nullptr);

// `a` with valid[] = a.valid && b.valid, per frame.
std::vector<Pose3D> IntersectValid(const std::vector<Pose3D>& a, const std::vector<Pose3D>& b);

// The similarity transform (scale s, rotation R, translation t) minimising
// sum |s R x_i + t - y_i|^2 (Umeyama 1991), applied to `x`. Needs >= 3 points.
std::vector<Eigen::Vector3d> ProcrustesAlign(const std::vector<Eigen::Vector3d>& x,
                                             const std::vector<Eigen::Vector3d>& y);

struct ReprojectionOptions {
  double min_confidence = 0.1;
  // Distance normalisation (section 4.2 "normalised throughout the scene to prevent
  // error being linked to distance from the camera"): each frame's pixel error is
  // multiplied by d_f / d_mean, d_f the distance from the camera to the person's
  // neck (estimate), d_mean its mean over the scored frames. Same units as pixels,
  // same mean scale as the raw error, but a far person's error counts as much as a
  // near one's.
};

struct ReprojectionErrors {
  double mean_px = 0;             // raw mean pixel error over scored joints
  double normalised_px = 0;       // distance-normalised (see ReprojectionOptions)
  long joints = 0;
  int frames = 0;
};

// Table 3: estimate[f] projected into `camera` against `reference[f]` (that
// camera's 2D joints, e.g. OpenPose on the evaluation view or ground truth).
ReprojectionErrors ComputeReprojectionErrors(const RigCamera& camera,
                                             const std::vector<Pose3D>& estimate,
                                             const std::vector<std::optional<Pose2D>>& reference,
                                             const ReprojectionOptions& options = {});

}  // namespace panopose
