// The face bones from a rigid-head bundle (ours; docs/fitting.md "Rigid-head face
// bones"). The face bones (nose -> eye, eye -> ear) end at detector keypoints a few
// centimetres apart, and far from the cameras the triangulation's depth noise
// exceeds their length: the distance between two triangulated keypoints carries
// almost no information about it (de-biased estimates of 4.6 cm eye bones came out
// as 0 +- 5 cm on outdoor presets). The 2D keypoints do: the head is rigid, so its
// five face keypoints share one pose per frame and one shape over the sequence,
// and across frames the head turns, so each camera sees the offsets from many sides.
//
// Model: per frame f a head pose (rotation R_f = R0_f Exp(w_f), nose position t_f);
// one template over the sequence, the eyes and ears relative to the nose in the head
// frame, p_k. Keypoint k of frame f is at t_f + R_f p_k (the nose at t_f). The cost
// is the confidence-weighted reprojection error of every face keypoint in every input
// camera (seam-wrapped), with a Cauchy loss whose knee is `robust_m` at the head's
// distance (left/right detector swaps put an eye ~6 cm off). R0_f faces the way the
// shoulders (else the hips) face, upright; a head-turn prior ties frames <= 3 apart.
// The template is mirror-symmetric by default. The gauge (a rotation shared by every
// R_f and the template) is fixed by holding the best-observed frame's pitch (its
// whole w with the free template). The bone lengths are |p_eye| and |p_ear - p_eye|,
// their standard errors from the template's covariance scaled by the residual
// variance; a parametric bootstrap (`bias_replicates`) removes the inflation that the
// per-frame head poses' noise-fitting gives the template.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/fit/camera_projector.h"
#include "engine/skeleton/naive_triangulation.h"

namespace ceres {
class CostFunction;
}

namespace panopose {

struct FaceShapeOptions {
  double min_confidence = 0.1;
  int min_frames = 10;       // fewer usable frames: no estimate
  int max_frames = 150;      // at most this many frames, evenly spaced
  int min_keypoints = 6;     // face keypoints (all input cameras) a frame needs
  double robust_m = 0.04;    // Cauchy knee, metres at the head's distance
  double noise_m = 0.02;     // a keypoint's typical error (metres at the head), for the turn prior's units
  double turn_sd_rad = 0.15; // head turn prior: sd per frame (<= 0: none)
  int max_turn_gap = 3;      // frames further apart than this get no turn prior
  bool symmetric = true;     // mirror-symmetric template (left = right)
  int bias_replicates = 4;   // parametric bootstrap of the bundle's own bias (0: none)
  int max_iterations = 50;
};

struct FaceShapeEstimate {
  bool ok = false;
  // Indexed like kBones; only the four eye / ear bones (FaceShapeBones) are set.
  std::array<double, kNumBones> length_m{}, se_m{};
  int frames = 0;         // frames in the bundle
  double rms_px = 0;      // weighted reprojection rms at the solution
  int replicates = 0;     // bootstrap replicates behind the bias correction
  std::string why;        // when !ok
};

// The bones the estimate sets: nose -> REye, nose -> LEye, REye -> REar, LEye -> LEar.
const std::array<int, 4>& FaceShapeBones();

// `frames[f]` the person's 2D joints per rig camera, `tri[f]` its naive triangulation
// (same length); `cams` indexed like the rig, `inputs` the input cameras;
// `init_lengths` (indexed like kBones) seeds the template.
FaceShapeEstimate EstimateFaceShape(const std::vector<CameraProjector>& cams, const std::vector<int>& inputs,
                                    const std::vector<MultiViewPose2D>& frames,
                                    const std::vector<NaiveTriangulationResult>& tri,
                                    const std::array<double, kNumBones>& init_lengths,
                                    const FaceShapeOptions& options = {});

// The bundle's cost functions (autodiff), exposed for the gradient checks.
// Keypoint `slot` (-1 the nose; 0..3 REye, LEye, REar, LEar) in camera `cam`:
// parameters the frame's head pose (w, t) and the template (12 values, or 6 when
// `symmetric`), residual weight x (target - projection), seam-wrapped. `analytic`:
// the closed-form Jacobian the bundle uses; false: the autodiff reference.
ceres::CostFunction* MakeFaceKeypointCost(const CameraProjector* cam, const Eigen::Vector2d& target, double weight,
                                          int slot, const Eigen::Matrix3d& r0, bool symmetric, bool analytic = true);
// The head turn prior between two frames: parameters both head poses (w, t),
// residual scale x the small-angle rotation vector of R_a^T R_b.
ceres::CostFunction* MakeHeadTurnCost(const Eigen::Matrix3d& r0a, const Eigen::Matrix3d& r0b, double scale);

}  // namespace panopose
