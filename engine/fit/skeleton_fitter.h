// The temporally consistent 3D skeleton fit (section 3.3, eq. 7): per person,
// bone lengths from the naive triangulation (10 %-trimmed mean), then one LM solve
// of eq. 7's Ceres cost functions per frame (SolveBandedLm or ceres::Solve),
// initialised from the previous frame's skeleton, then the windowed smoother.
// Works for any rig with >= 2 input cameras of either model; evaluation cameras
// are ignored. Output is never NaN: frames without observations hold/coast and are
// flagged.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/camera/rig.h"
#include "engine/core/angles.h"
#include "engine/fit/eq7_terms.h"
#include "engine/session/settings.h"
#include "engine/skeleton/bone_lengths.h"
#include "engine/skeleton/kinematics.h"
#include "engine/skeleton/naive_triangulation.h"

namespace panopose {

struct CameraProjector;

// One person's 2D joints: frames[f][c] is the optional skeleton in rig camera c.
struct PersonObservations {
  int person_id = 0;
  std::vector<MultiViewPose2D> frames;
};

enum class FitStatus {
  kFitted,      // solved with >= 2 input cameras
  kSingleView,  // solved with one camera (depth from the temporal terms / damping)
  kCoasting,    // no observations: the previous skeleton, moved by its decaying velocity
  kMissing,     // not yet seen well enough to start: pose invalid
};
const char* ToString(FitStatus s);
FitStatus FitStatusFromString(const std::string& s);  // throws Error when unknown

struct FitFrame {
  Pose3D pose;  // valid[] all true unless kMissing
  FitStatus status = FitStatus::kMissing;
  // Mean reprojection error (pixels) of each joint over the input cameras that
  // observed it; -1 where no camera did.
  std::array<double, kNumJoints> residual_px{};
  int num_views = 0;   // input cameras with enough joints
  int iterations = 0;  // Ceres iterations
  Eq7Terms terms;      // eq. 7 sums at the solution
  double objective = 0;  // Eq7Objective(terms, s)
  int swapped_groups = 0;  // left/right groups un-swapped before the solve
  bool restarted = false;  // the divergence guard re-solved from the triangulation
  int mirrored_groups = 0;  // skeleton groups mirrored (the mirrored-skeleton solve won)
  int branch_flips = 0;    // limbs moved to their mirrored branch by the branch check
  bool turned = false;     // the turn hypothesis's solve won
  bool backward = false;   // the bidirectional fit's backward pass won this frame
  int floor_legs = 0;      // legs taken from the other pass (FitOptions::leg_floor_margin_m)
  // The single-view root target moved along the seeing camera's ray by the floor
  // rebase (FitOptions::single_view_floor_rebase_m), metres; 0: not moved.
  double floor_rebase_m = 0;
};

// Which lambda_mv / lambda_ac entries a (camera, joint) gets when that camera has no
// usable observation of the joint in this frame (docs/fitting.md, ablation).
enum class UnobservedTemporal {
  kBoth,              // every joint in every camera (the paper's sums, literally)
  kAccelerationOnly,  // lambda_ac only (constant image velocity), no lambda_mv
  kNone,              // neither
};
const char* ToString(UnobservedTemporal u);

struct FitOptions {
  // eq. 7
  double s = 2.0;
  // Defaults from the ablations in docs/fitting.md (the paper gives no weights).
  // NB FromSettings copies the project's weights; engine/session/settings.h still
  // defaults to 1, 1, 1 (see docs/fitting.md, "Defaults").
  double weight_cv = 1.0, weight_mv = 0.3, weight_ac = 0.1;
  UnobservedTemporal unobserved_temporal = UnobservedTemporal::kNone;
  // Ours: an elbow / wrist / knee / ankle seen by some input camera also gets
  // lambda_ac in the cameras that do not see it (its ray / sphere branch is then
  // held by constant velocity there); the torso and head keep `unobserved_temporal`.
  bool limb_ac_other_cameras = false;
  double limb_ac_scale = 1.0;   // their weight: weight_ac x this
  int limb_ac_min_views = 2;    // only in frames with at least this many cameras
  double robust_loss_px = 20.0;  // Cauchy knee for lambda_cv (<= 0: none)
  double min_confidence = 0.1;
  int max_iterations = 50;
  // Speed (same minimiser): merge the lambda_mv and lambda_ac residuals of a
  // (camera, joint) into one when s = 2; dense normal Cholesky instead of dense QR.
  bool merge_temporal = true;
  bool normal_cholesky = true;
  bool analytic_jacobian = true;  // SkeletonProjectionAnalyticCost instead of autodiff
  // The per-frame solve by SolveBandedLm (engine/fit/banded_lm.h, one block: J^T J
  // over each row's non-zero entries) instead of ceres::Solve with a dense J^T J;
  // the same LM rule (docs/fitting.md "Per-frame solver and increment damping").
  bool per_frame_banded = true;
  double function_tolerance = 1e-6;
  // Bone lengths
  double trim_fraction = 0.10;
  bool symmetric_bones = false;
  // De-biased lengths (EstimateBoneLengthsDebiased) instead of the paper's plain
  // trimmed mean; prior_relative_sd <= 0 switches the anthropometric prior off.
  bool debias_bone_lengths = true;
  double bone_prior_relative_sd = 0.12;
  // BoneLengthOptions::trim_correction (de-biased estimator).
  bool bone_trim_correction = false;
  // Population prior (ours; docs/fitting.md "Population prior"): in FitPeople
  // and RefitPeople each person's prior on the face bones is centred on the
  // proportions of the project's other people (EstimateBonePopulationPrior, their
  // estimates made with the trim correction); `bone_population_relative_sd` is the
  // person-to-person spread (BoneLengthOptions::population_relative_sd). One person:
  // no change. On 75 preset people: face-bone error 13.8 -> 10.0 %, 47 people better
  // and 17 worse (median -0.3 mm). `bone_population_body_relative_sd` pools the body
  // bones too (session 24: body-bone error 2.76 -> 2.45 %, bones within 3 % 789 ->
  // 826 of 1275, MPJPE median -0.1 mm).
  bool bone_population_prior = true;
  double bone_population_relative_sd = 0.06;
  double bone_population_body_relative_sd = 0.06;  // 0: the body bones keep the generic prior
  // BoneLengthOptions::dispersion_se and ::shoulder_span (session 25; docs/fitting.md
  // "Honest standard errors and the shoulder span"): together, shoulder bones within
  // 3 % 77 -> 97 of 150 on the 75 preset people, body-bone error 2.33 -> 2.17 %.
  bool bone_dispersion_se = true;
  bool bone_shoulder_span = true;
  // BoneLengthOptions::symmetric_data (session 25; docs/fitting.md "Symmetric data").
  bool bone_symmetric_data = true;
  // The face bones' data estimates from the rigid-head bundle (EstimateFaceShape,
  // engine/fit/face_shape.h; docs/fitting.md "Rigid-head face bones") instead of the
  // distances between triangulated face keypoints; the prior is blended as before,
  // and these bones no longer set the person scale. On 75 preset people: face-bone
  // error 9.98 -> 5.32 %, MPJPE mean 51.16 -> 50.12 mm, 43 better and 20 worse.
  bool face_shape_bundle = true;
  // FaceShapeOptions::bias_replicates: bootstrap replicates of the bundle's own noise
  // inflation (0: no correction; 4: face 5.59 -> 5.32 %, MPJPE 50.60 -> 50.12 mm).
  int face_shape_bias_replicates = 4;
  // Refine the trimmed-mean lengths by a joint solve over up to `refine_frames`
  // two-view frames, then fit again (ours). Off: on the test bed it costs ~6x the
  // fit time for ~1 mm MPJPE (docs/fitting.md, ablation).
  bool refine_bone_lengths = false;
  int refine_frames = 40;
  int refine_min_frames = 5;
  // Gauge / regularity (IncrementDampingCost): a prior on each solve's increments
  // from its start (the predicted skeleton), in cost units per m^2 / rad^2 at s = 2.
  // At another exponent s both are multiplied by (s^2 / 4) r0^(s - 2), r0 =
  // damping_reference_px: the ratio of the shaped reprojection term's Gauss-Newton
  // curvature at a residual of r0 pixels to its curvature at s = 2, so the prior
  // weighs the same against the data whatever s (docs/fitting.md "Per-frame solver
  // and increment damping").
  double damping_translation = 0.1;
  double damping_rotation = 10.0;
  double damping_reference_px = 5.0;
  double smoother_damping_scale = 1.0;  // the smoother's damping (towards the per-frame pass) x this
  // Image scale (docs/fitting.md "Damping in image units"): the weights above hold
  // for a camera of damping_reference_px_per_rad pixels per radian (1920-px-wide
  // equirect) and a person damping_reference_distance_m from it; elsewhere they are
  // multiplied by (pixels per radian / reference)^2 (pixel residuals grow with the
  // image) x (reference distance / distance)^e, e = damping_distance_exponent_near
  // nearer than the reference (2: the pixel-residual argument) and
  // damping_distance_exponent beyond it (4: the ablation), the mean over the cameras
  // in the solve. A reference <= 0 switches its factor off.
  double damping_reference_px_per_rad = 1920.0 / kTwoPi;
  double damping_reference_distance_m = 5.0;
  double damping_distance_exponent = 4.0;
  double damping_distance_exponent_near = 2.0;
  // Starting and holding
  int min_joints_per_view = 3;     // a camera counts as seeing the person from here
  int min_init_joints = 6;         // triangulated joints needed to start (neck included)
  int reinit_after_frames = 15;    // after this many frames unseen, restart from triangulation
  // Coasting (no usable view): the root moves on by its velocity, times coast_decay
  // per frame (0.98: a half-life of 34 frames, about 1.1 s at 30 fps; was 0.8), the
  // velocity measured over the last two-view frames when coast_windowed_velocity
  // (ours; else the last frame's step). docs/fitting.md "Coasting".
  double coast_decay = 0.98;
  bool coast_windowed_velocity = true;
  // Coasting after a single-view run (ours, docs/fitting.md "Coasting after one
  // camera"): the last two-view frames can be long past; the velocity is then the
  // least-squares slope of the run's last coast_run_velocity_frames roots (at least
  // half that many). <= 0: off.
  int coast_run_velocity_frames = 60;
  // Coast bridge (ours, docs/fitting.md "Coast bridge"): a run of coasting frames
  // with a seen frame on both sides (the person hidden and back) has its roots on
  // the straight line from the last seen root before it to the first after it, each
  // frame's pose as the coast left it (a rigid shift). Runs at either end of the
  // sequence keep the coast.
  bool coast_bridge = true;
  // The bridge's two ends (ours, same section): each is the median of the seen
  // frames in the run of up to coast_bridge_ends next to the gap (the median frame,
  // and the component-wise median root), so that one bad frame where the person
  // reappears (a single-view frame without an ankle, hence without a floor depth)
  // does not set the line; fewer than 3 seen frames in a row: the frame next to the
  // gap. 1: always the frame next to the gap (session 27).
  int coast_bridge_ends = 5;
  bool constant_velocity_init = true;  // start each solve at previous root + velocity
  // Left/right swaps: per camera and limb group, use the mirrored joints when their
  // error against the predicted skeleton is below this fraction of the direct one.
  bool swap_check = true;
  // Divergence guard: re-solve a two-view frame from the naive triangulation when
  // its median lambda_cv residual exceeds this (pixels; <= 0: off).
  // Off by default: on the presets it never triggered (residual) or made the fit
  // worse (distance; docs/fitting.md, ablation).
  double restart_residual_px = 0.0;
  // ... or when the median distance of the fitted joints to the naive triangulation
  // exceeds max(restart_distance_m, 3 x the triangulation's expected error).
  double restart_distance_m = 0.0;
  // Single-view frames: pull the root towards the constant-velocity extrapolation
  // from the last two-view frames (velocity over up to `anchor_window` frames,
  // multiplied by `single_view_velocity_decay` per frame); weight per m^2 (<= 0: off).
  double single_view_root_weight = 1e3;
  double single_view_velocity_decay = 1.0;
  int anchor_window = 10;
  // Floor contact in single-view frames (ours, docs/fitting.md "Floor contact"): the
  // lower ankle held at the person's floor height h, the median height of the lower
  // triangulated ankle over the sequence (pose_cost.h FloorContactCost); weight per
  // m^2 (<= 0: off). With one camera, nothing but the temporal terms holds the legs
  // in depth; a planted foot is where they meet the floor.
  double single_view_floor_weight = 1e4;
  // Floor depth in single-view frames (ours, docs/fitting.md "Floor depth"): the
  // seeing camera's ray to the nearer detected ankle meets the floor (height h as
  // above) under the person; that point's horizontal distance is a depth for the
  // root of its own. The root prior's target moves along the camera's ray to the
  // inverse-variance blend of the extrapolated depth (sd = frames since the last
  // two-view frame x single_view_velocity_sd, metres per frame) and the floor's
  // (sd single_view_floor_depth_sd, metres). <= 0: off.
  double single_view_floor_depth_sd = 0.16;
  double single_view_velocity_sd = 0.004;
  // Floor rebase (ours, docs/fitting.md "Floor rebase"): the extrapolation above
  // assumes the last two-view root was right. When the floor depths of the run's
  // latest single-view frames (up to single_view_floor_rebase_frames of them, the
  // same camera, at least half that many) disagree with the extrapolation, by a
  // median offset d along the rays, the extrapolation is moved by w d, w rising
  // from 0 at |d| = single_view_floor_rebase_m / 2 to 1 at single_view_floor_rebase_m.
  // <= 0: off.
  double single_view_floor_rebase_m = 0.3;
  int single_view_floor_rebase_frames = 15;
  // Facing (ours, docs/fitting.md "Facing"): the nose in front of the shoulder line.
  // One camera seeing a person side-on cannot tell the near shoulder from the far
  // one, and the fit can take the upper body turned by 180 degrees under a head that
  // faces the right way. A one-sided residual sqrt(w) max(0, m - (nose - neck) . f),
  // f the floor normal of the shoulder line (pose_cost.h FacingCost); weight per m^2
  // (<= 0: off), margin m in metres; in single-view frames only, or in every frame
  // with facing_all_frames.
  double facing_weight = 1e3;
  double facing_margin_m = 0.03;
  bool facing_all_frames = true;
  // Hip side (ours, docs/fitting.md "Hip side"): the left hip on the left of the
  // right hip along the shoulder line, in every frame. The skeleton has no pelvis, so
  // one camera's ray can carry a hip across to the other side. One-sided residual
  // sqrt(w) max(0, m - (l_hip - r_hip) . s), s the shoulder line over its two bones
  // (pose_cost.h HipSideCost); weight per m^2 (<= 0: off), margin m in metres.
  double hip_side_weight = 1e3;
  double hip_side_margin_m = 0.05;
  // Ours (docs/fitting.md "Legs one camera sees"): a leg whose knee and ankle at most
  // one camera sees has the same lambda_cv on either point of each ray, and the two
  // passes of the bidirectional fit can end on different ones. Where the passes meet
  // (the two-view merge, with leg_floor_two_view, and the gap blend), the leg takes
  // the other pass's thigh and shin when that ankle is nearer the person's floor
  // height by more than leg_floor_margin_m (metres; <= 0: off). Needs a floor height.
  double leg_floor_margin_m = 0.02;
  bool leg_floor_two_view = true;
  // Ours (docs/fitting.md "One camera only"): a person of FitPeople / RefitPeople
  // with no floor height of their own (fewer than 5 triangulated ankles) takes the
  // scene's, the median of the other people's.
  bool scene_floor = true;
  // Ours (docs/fitting.md "One camera only"): a person that no frame shows to two
  // cameras well enough to start from (InitialState) is fitted from one camera: it
  // starts where the ray to its neck stands over the point where the ray to its
  // planted ankle meets the floor, facing the best of four directions (eq. 7's cost
  // after the first solve); every frame's root target is that floor depth along the
  // ray to the predicted root; the bone lengths (priors only) are scaled so that the
  // neck's median height above the floor there is the skeleton's standing height.
  // Needs a floor height (own or the scene's). Flagged in PersonFitSummary::monocular;
  // every frame is single-view.
  bool monocular_start = true;
  double swap_ratio = 0.5;
  // Mirrored-skeleton hypothesis (ours; docs/fitting.md): when the swap check
  // un-swaps a group in some camera, also solve with the skeleton's group mirrored
  // and the detections as labelled; keep the lower eq. 7 cost. Follows fast turns.
  bool mirror_skeleton = true;
  int mirror_min_views = 1;         // only in frames with at least this many cameras
  double mirror_cost_ratio = 1.0;   // kept when its cost < this x the un-swapped one's
  // Turn hypothesis (ours, docs/fitting.md "Turn hypothesis"): in two-view frames
  // whose naive shoulders face more than turn_min_deg away from the start skeleton's,
  // also solve from the start turned to them; the lower eq. 7 cost wins.
  bool turn_check = true;
  double turn_min_deg = 45.0;
  // Bidirectional fit (ours, docs/fitting.md "Bidirectional pass"): the per-frame
  // pass also runs backwards in time, and in each two-view frame the pass with the
  // lower lambda_cv is kept before the smoother joins them. Costs one more per-frame
  // pass; a refit after an edit is then a full fit (RefitInfo::why_full says so).
  bool bidirectional = true;
  // Ours (docs/fitting.md "Gaps from both ends"): in a stretch of single-view and
  // coasting frames between two-view frames, the root is the inverse-variance blend
  // of the forward and backward passes' extrapolations (each from its own end), the
  // pose the surer pass's. Needs `bidirectional`.
  bool bidirectional_gaps = true;
  // Ours (docs/fitting.md "Lead-in"): the single-view frames before the first
  // two-view frame (missing to the forward pass, which starts only from two views)
  // take the backward pass's fit, which reaches them from that first two-view frame.
  // Needs `bidirectional`.
  bool bidirectional_lead_in = true;
  // Branch check (ours, docs/fitting.md "Limbs seen by one camera"): after each
  // solve, every arm/leg bone whose child joint is observed by exactly one input
  // camera is also tried mirrored about that camera's ray through the child (the
  // other intersection of the ray with the bone's sphere), the lower bone of the
  // limb re-placed on its own ray; candidates are scored with eq. 7's literal sums
  // (lambda_cv + lambda_mv + lambda_ac over every input camera and joint); the
  // best is polished by a second solve and kept when its score is lower.
  bool branch_check = false;
  // Windowed smoother (ours; docs/fitting.md "Windowed smoother"): after the per-frame
  // pass, blocks of `smoother_window` consecutive solved frames are solved again jointly
  // with eq. 7's lambda_cv of each frame (the per-frame pass's detections, after its
  // swap decisions) and its lambda_mv / lambda_ac between the frames of the block
  // (x `smoother_temporal_scale`), each block continuing from the smoothed frames
  // before it. 0 or 1: off. s = 2 only (ignored otherwise). On by default since the
  // block-banded solver (ablation in docs/fitting.md).
  int smoother_window = 40;
  double smoother_temporal_scale = 2.0;  // docs/fitting.md "Temporal scale"
  int smoother_iterations = 5;
  // The smoother's stop on the relative cost decrease (function_tolerance is the
  // per-frame pass's): 1e-4 stops ~2 of its iterations earlier than 1e-6 at the same
  // MPJPE (55-person ablation within 0.2 mm; docs/fitting.md "Smoother tolerance").
  double smoother_function_tolerance = 1e-4;
  // The smoother's solver: our block-banded LM (engine/fit/banded_lm.h; true) or
  // ceres::Solve with SPARSE_NORMAL_CHOLESKY (false). Same problem, same LM rule.
  bool smoother_banded = true;
  // The banded LM's first trust-region radius (mu = 1 / radius; Ceres's default is
  // 1e4): a smaller one damps the first steps, which the single-view stretches need.
  double smoother_initial_radius = 1e2;

  // Resume (RefitPersonFrom). Not part of the fit itself (ResumeKey ignores them).
  // Keep the per-frame loop state in PersonFit::loop_states (~3 kB per frame and
  // person, in memory only) so that a later refit can resume from any frame.
  // Ignored with `bidirectional` on: no refit can resume then (RefitPersonFrom).
  bool keep_loop_states = false;
  // The sequence-wide quantities (bone lengths, eq. 7's psi) of the edited
  // observations must equal the previous fit's for a resume; with these tolerances
  // (> 0) a resume also goes ahead when they moved by at most this much (metres per
  // bone, pixels per frame per joint), keeping the previous fit's lengths and psi.
  // 0: exact (bit-identical to a full fit of the edited observations).
  double resume_bone_tolerance_m = 0.0;
  double resume_psi_tolerance_px = 0.0;

  static FitOptions FromSettings(const Settings& settings);
  void Check() const;  // throws Error on an unusable option
};

struct PersonFitSummary {
  int fitted = 0, single_view = 0, coasting = 0, missing = 0;
  // FitOptions::monocular_start: fitted from one camera only, the depth from the floor
  // and the bone lengths scaled by `height_scale` (the apparent height; 1 otherwise).
  bool monocular = false;
  double height_scale = 1.0;
  // The floor height (world z, metres) the floor contact and depth used; NaN: none.
  double floor_height_m = std::numeric_limits<double>::quiet_NaN();
  double mean_iterations = 0;
  double seconds = 0;  // wall time of this person's fit
};

// Everything the per-frame loop carries from one frame to the next (the state after
// a frame; frame n of a resume starts from the state after frame n - 1).
struct FitLoopState {
  struct History {
    bool valid = false;  // the frame was solved (fitted or single view)
    std::vector<std::array<Eigen::Vector2d, kNumJoints>> proj;  // [rig camera][joint]
    Eigen::Vector3d root = Eigen::Vector3d::Zero();
  };
  bool initialised = false;
  int frames_unseen = 0;
  SkeletonState state;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // coasting
  History prev, prev2;                                  // frames n - 1 and n - 2
  // Two-view roots since the last (re)start: the ones the single-view anchor can
  // still use (within FitOptions::anchor_window of the newest).
  std::vector<std::pair<int, Eigen::Vector3d>> two_view_roots;
  // Single-view roots since the last two-view frame (FitOptions::coast_run_velocity_frames).
  std::vector<std::pair<int, Eigen::Vector3d>> single_view_roots;
};

struct SmootherMemo;  // engine/fit/skeleton_fitter.cc

struct PersonFit {
  int person_id = 0;
  BoneLengths bones;
  std::vector<FitFrame> frames;
  std::vector<Pose3D> naive;  // the naive triangulation per frame (the baseline)
  PersonFitSummary summary;
  // For RefitPersonFrom (in memory only, not saved): eq. 7's psi per rig camera as
  // used by this fit, the rig and options it was fitted with, and (with
  // FitOptions::keep_loop_states) the loop state after every frame.
  std::vector<std::array<Eigen::Vector2d, kNumJoints>> psi;
  std::string resume_key;
  std::shared_ptr<const std::vector<FitLoopState>> loop_states;
  // With keep_loop_states and the smoother on: the per-frame pass's output (what
  // the smoother starts from) for every frame, so a resume re-smooths only the
  // blocks from the edited one on.
  std::shared_ptr<const SmootherMemo> smoother_memo;
};

PersonFit FitPerson(const Rig& rig, const PersonObservations& person, const FitOptions& options);

// Per-frame progress and cancel: called after every fitted frame with (units done,
// units to do); a unit is one frame of the per-frame pass, and with the smoother on
// one more per frame, ticked block by block as the smoother finishes them. Returning
// false cancels within that frame (or smoother block). May be called from
// worker threads (FitPeople serialises the calls).
using FitProgressFn = std::function<bool(long done, long total)>;

// FitPerson with per-frame progress; nullopt when cancelled (nothing partial).
std::optional<PersonFit> FitPersonWithProgress(const Rig& rig, const PersonObservations& person,
                                               const FitOptions& options, const FitProgressFn& progress);

// What a refit did.
struct RefitInfo {
  bool resumed = false;   // frames < from_frame kept, the loop continued from there
  bool exact = true;      // resumed with the new observations' own lengths and psi
  int from_frame = 0;     // first frame solved again (0 for a full fit)
  std::string why_full;   // why it fell back to a full fit (empty when resumed)
};

// Refits `person` after an edit whose effect starts at `from_frame`: the
// observations of frames < from_frame must be those `previous` was fitted on (see
// FirstDifferentFrame). When `previous` comes from the same rig and options, with
// loop states, and the edited observations give the same bone lengths and psi
// (within FitOptions::resume_*_tolerance), frames < from_frame are kept and the loop
// continues from the state after frame from_frame - 1: bit-identical to a full fit
// of the edited observations when exact. Otherwise a full fit (`info->why_full`).
// nullopt when cancelled.
std::optional<PersonFit> RefitPersonFrom(const Rig& rig, const PersonObservations& person,
                                         const FitOptions& options, const PersonFit& previous, int from_frame,
                                         const FitProgressFn& progress = {}, RefitInfo* info = nullptr);

// The first frame where the two observation sequences differ (any camera, joint,
// pixel or confidence); the shorter length when one is a prefix of the other; the
// common length when equal.
int FirstDifferentFrame(const PersonObservations& a, const PersonObservations& b);

// The rig and the options that change a fit (not keep_loop_states / resume_*),
// as a string: a resume needs the same key.
std::string ResumeKey(const Rig& rig, const FitOptions& options);

// FitOptions' damping at exponent s: (s^2 / 4) reference_px^(s - 2), 1 at s = 2.
double DampingExponentScale(double s, double reference_px);

// FitOptions' image-scale factor on the damping for a solve whose start skeleton has
// its root at `root`, over `cameras` (indices into `cams`): the mean over them of
// (pixels per radian / damping_reference_px_per_rad)^2 x (damping_reference_distance_m
// / distance from the camera, floored at 0.3 m)^e, e = damping_distance_exponent_near
// within the reference distance, damping_distance_exponent beyond; 1 for no cameras.
double DampingImageScale(const std::vector<CameraProjector>& cams, const std::vector<int>& cameras,
                         const Eigen::Vector3d& root, const FitOptions& options);

// Per-frame poses of a fit; kMissing frames are all-invalid.
std::vector<Pose3D> FittedPoses(const PersonFit& fit);

// Fits everyone; people run in parallel on `num_threads` workers (0: hardware
// concurrency). Results are identical for any thread count. `progress` (may be
// empty) is called from worker threads with (people done, people total).
std::vector<PersonFit> FitPeople(const Rig& rig, const std::vector<PersonObservations>& people,
                                 const FitOptions& options, int num_threads = 0,
                                 const std::function<void(int, int)>& progress = {});

// One person's refit request for RefitPeople: `previous` null for a full fit.
struct PersonRefitRequest {
  const PersonFit* previous = nullptr;
  int from_frame = 0;
};

struct RefitPeopleResult {
  bool cancelled = false;        // then `people` and `info` are empty
  std::vector<PersonFit> people;  // in the order of the observations
  std::vector<RefitInfo> info;
};

// The requests for a refit of `people` after an edit: a person whose id was fitted
// before (`previous[i]`, from `previous_obs[i]`) resumes from the first frame where
// its observations differ (its frame count when none: nothing to solve); new people
// are fitted in full. Throws Error when previous and previous_obs do not pair up.
std::vector<PersonRefitRequest> ResumeRequests(const std::vector<PersonObservations>& previous_obs,
                                               const std::vector<PersonFit>& previous,
                                               const std::vector<PersonObservations>& people);

// FitPeople with resume and per-frame progress over everyone: `requests` is empty
// (full fits) or one per person; `progress` gets (frames done, frames to do) summed
// over the people; cancelling stops every worker within a frame.
RefitPeopleResult RefitPeople(const Rig& rig, const std::vector<PersonObservations>& people,
                              const FitOptions& options, const std::vector<PersonRefitRequest>& requests,
                              int num_threads = 0, const FitProgressFn& progress = {});

}  // namespace panopose
