// Person-specific bone lengths (section 3.3): the 10 %-trimmed mean over the
// sequence of each bone's length in the naive triangulation, with its spread.
// Units: metres.
#pragma once

#include <array>
#include <vector>

#include "engine/data/pose2d.h"
#include "engine/skeleton/naive_triangulation.h"
#include "engine/skeleton/skeleton_def.h"

namespace panopose {

// Section 3.3: sort, drop the lowest and highest `trim_fraction` of the samples
// (floor(n * trim_fraction) at each end), average the rest. Empty input gives 0.
// Example: {1, 2, 3, 4, 100} with 0.2 drops 1 and 100 and returns 3.
double TrimmedMean(std::vector<double> values, double trim_fraction);

struct BoneLengthStats {
  double length_m = 0;   // the estimate (trimmed mean, or the fallback)
  double std_m = 0;      // standard deviation of the kept samples
  double iqr_m = 0;      // interquartile range of all samples
  int count = 0;         // number of frames the bone was triangulated in
  bool estimated = false;  // false: no samples, `length_m` is a fallback
  double trimmed_mean_m = 0;  // the section 3.3 estimate (or the fallback)
  bool refined = false;       // `length_m` was refined by the fitter
  // De-biased estimate only (EstimateBoneLengthsDebiased): the data estimate and its
  // standard error before the prior is blended in, and the prior's weight (0..1).
  double data_m = 0, data_se_m = 0, prior_weight = 0;
  bool data_override = false;  // data_m / data_se_m came from a BoneDataOverride (the face bundle)
  bool shoulder_span = false;  // data_m / data_se_m include half the shoulder span (BoneLengthOptions::shoulder_span)
};

struct BoneLengths {
  std::array<BoneLengthStats, kNumBones> bones{};  // indexed like kBones
  // De-biased estimate only: the person scale (median data / generic length over the
  // reliable bones) that the anthropometric prior multiplies.
  double scale = 1.0;
  double Length(int bone) const { return bones[bone].length_m; }
  std::array<double, kNumBones> Lengths() const;
};

struct BoneLengthOptions {
  double trim_fraction = 0.10;
  int min_samples = 3;  // fewer samples than this: fall back (mirror bone, then default)
  // Average each left/right pair (weighted by sample count). Off by default: an
  // ablation on synthetic data decides (docs/fitting.md).
  bool symmetric = false;
  double default_height_m = 1.75;  // scales the generic fallback lengths
  // De-biased estimator only (EstimateBoneLengthsDebiased):
  int noise_window = 10;           // frames each side pooled for the per-joint noise variance
  double prior_relative_sd = 0.12; // anthropometric prior: generic length x person scale, this relative sd
  double reliable_relative_se = 0.05;  // bones below this relative standard error set the person scale
  // Remove the trim's own bias under the noise model (ours; the trimmed c_i are
  // right-skewed under heavy noise and the count trim then biases L short).
  bool trim_correction = false;
  // Population prior (ours, EstimateBonePopulationPrior): the person-to-person spread
  // of a bone's length relative to the person scale. prior_relative_sd is then read as
  // this spread combined with the generic proportions' own uncertainty, so with no
  // other people the population prior is the generic one exactly. Values above
  // prior_relative_sd count as prior_relative_sd.
  double population_relative_sd = 0.06;
  // The same for the body bones (ours, session 24): > 0 pools them too, with this
  // person-to-person spread; 0 keeps their generic prior (docs/fitting.md "The body
  // bones pooled too": body-bone error 2.76 -> 2.45 % on the 75 preset people).
  double population_body_relative_sd = 0.06;
  // De-biased estimator only: grow each data estimate's standard error when its
  // samples scatter more than their noise model says (ours, session 25; docs/fitting.md
  // "Honest standard errors and the shoulder span").
  bool dispersion_se = true;
  // De-biased estimator only: the shoulder bones also from half the shoulder span,
  // as the neck keypoint is the shoulders' midpoint (ours, session 25; same section).
  bool shoulder_span = true;
  // De-biased estimator only: each left / right pair's data estimates combined into
  // one (ours, session 25; docs/fitting.md "Symmetric data"). `symmetric` above is the
  // paper's trimmed mean's count-weighted version.
  bool symmetric_data = true;
};

// The proportions of the other people of a project, as a prior on one person's bone
// lengths (ours; docs/fitting.md "Population prior"). Per bone, mirror pairs pooled:
// `ratio` = the length relative to scale x generic, `ratio_se` its standard error.
struct BonePopulationPrior {
  std::array<double, kNumBones> ratio{}, ratio_se{};
  int people = 0;  // how many other people contributed
};

// Data estimates made elsewhere (the rigid-head face bundle, engine/fit/face_shape.h)
// that replace the triangulation's for the bones marked `use`, before the person
// scale and the prior are applied (EstimateBoneLengthsDebiased).
struct BoneDataOverride {
  std::array<bool, kNumBones> use{};
  std::array<double, kNumBones> length_m{}, se_m{};
};

// Bone lengths from per-frame 3D joints (only joints marked valid are used).
BoneLengths EstimateBoneLengths(const std::vector<Pose3D>& frames,
                                const BoneLengthOptions& options = {});

// Ours (docs/fitting.md, "Bone lengths"): the trimmed mean of lengths between noisy
// triangulated points is biased long, E|a - b|^2 = |Ea - Eb|^2 + tr(Cov a + Cov b).
// Per bone and frame the squared length is corrected by that trace,
// c_i = L_i^2 - sigma_a^2 k_a - sigma_b^2 k_b, with k the ray-geometry factor of
// each joint's triangulation (NaiveTriangulationResult::noise_factor) and sigma^2
// the joint's perpendicular ray noise pooled over +-noise_window frames from the
// triangulation residuals (rss / dof, per-sample values clipped at 20x the window
// median). The c_i are trimmed (trim_fraction at each end) and averaged with
// weights 1 / Var(c_i) ~ 1 / (4 L^2 v_i + 2 v_i^2); L = sqrt(mean). The data
// estimate is then blended (inverse variance) with an anthropometric prior: the
// generic length scaled to the person by the median ratio over the reliable bones
// (relative se < reliable_relative_se), relative sd prior_relative_sd. This matters
// for the 4-8 cm face bones, whose triangulation noise exceeds their length.
// With `population`, for the face bones (IsFaceBone) the prior's centre is
// generic x scale x population->ratio and its relative sd
// sqrt(population_relative_sd^2 + ratio_se^2) (no other people: the generic prior
// above, unchanged); the body bones the same with population_body_relative_sd, or
// the generic prior when that is 0. With `dispersion_se` a data estimate's standard
// error grows by sqrt(phi) when its kept samples scatter phi > 1 times more than
// their variances say; with `shoulder_span` the shoulder bones' data also come from
// half the shoulder-to-shoulder distance (the neck is the shoulders' midpoint); with
// `symmetric_data` each left / right pair's data are combined into one, and a bone
// with no data of its own takes its mirror's final length. With `data`, the bones it
// marks take its length and standard error as their data estimate.
BoneLengths EstimateBoneLengthsDebiased(const std::vector<NaiveTriangulationResult>& frames,
                                        const BoneLengthOptions& options = {},
                                        const BonePopulationPrior* population = nullptr,
                                        const BoneDataOverride* data = nullptr);

// The bones ending at the nose, the eyes or the ears: the detector's face keypoints,
// whose proportions the generic lengths only guess.
bool IsFaceBone(int bone);

// Ours: a hierarchical (random-effects) pool of the other people's de-biased data
// estimates. Person q's bone k gives r = data_m / (scale_q x generic_k) with variance
// (data_se_m / (scale_q x generic_k))^2 + tau^2 (tau = population_relative_sd for the
// face bones, population_body_relative_sd for the others); the generic
// proportions enter as one more observation, r = 1 with variance
// prior_relative_sd^2 - tau^2; the pool is their inverse-variance
// mean over the bone and its mirror (with symmetric_data a pair counts once, unless
// its data came from a BoneDataOverride: the head bundle's two sides count twice).
// `others` should come from estimates with trim_correction on: under heavy noise
// (the face bones) the count trim biases data_m short, and pooling would keep that
// bias.
BonePopulationPrior EstimateBonePopulationPrior(const std::vector<const BoneLengths*>& others,
                                                const BoneLengthOptions& options = {});

// Generic adult bone lengths (metres) for a person of `height_m`, indexed like kBones.
std::array<double, kNumBones> DefaultBoneLengths(double height_m = 1.75);

// Unit direction of each bone (indexed like kBones) in a person-local frame
// (+X forward, +Y left, +Z up). `RestDirection`: a T-pose (arms out), used as the
// BVH rest pose. `NeutralDirection`: standing, arms down, used to fill bones that
// could not be triangulated when a fit starts.
Eigen::Vector3d RestDirection(int bone);
Eigen::Vector3d NeutralDirection(int bone);

}  // namespace panopose
