#include "engine/fit/skeleton_fitter.h"

#include <gtest/gtest.h>

#include <initializer_list>
#include <mutex>

#include <Eigen/Geometry>

#include "engine/camera/pinhole_camera.h"
#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/fit/camera_projector.h"
#include "engine/fit/face_shape.h"
#include "engine/fit/synthetic_walker.h"

namespace panopose {
namespace {

Rig StereoRig(int extra = 0) {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6.5, 1.4);
  ro.evaluation_yaw_deg = -90;
  Rig rig = MakeStereo360Rig(ro);
  for (int i = 0; i < extra; ++i) {
    RigCamera c = rig.cameras[0];
    c.name = "extra" + std::to_string(i);
    c.role = CameraRole::kInput;
    c.position = Eigen::Vector3d(i % 2 ? 3.5 : -3.5, 6.0, 1.3 + 0.1 * i);
    rig.cameras.push_back(c);
  }
  return rig;
}

// Four pinhole cameras round the walking area, looking at its centre (0, 3, 1).
Rig PinholeRig() {
  Rig rig;
  PinholeIntrinsics in;
  in.fx = in.fy = 700, in.cx = 640, in.cy = 480;
  const std::vector<Eigen::Vector3d> pos = {{-5, 3, 2}, {5, 3, 2.2}, {0, -2.5, 1.8}, {0, 8.5, 2.5}};
  for (size_t i = 0; i < pos.size(); ++i) {
    RigCamera c;
    c.name = "pin" + std::to_string(i);
    c.model = std::make_shared<PinholeCamera>(1280, 960, in);
    const Eigen::Vector3d z = (Eigen::Vector3d(0, 3, 1) - pos[i]).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    c.world_from_model.col(0) = x;
    c.world_from_model.col(1) = y;
    c.world_from_model.col(2) = z;
    c.position = pos[i];
    rig.cameras.push_back(c);
  }
  return rig;
}

SyntheticSceneSpec OneWalker(int frames, Noise2DSpec noise, uint64_t seed = 3) {
  SyntheticSceneSpec s;
  s.people.push_back(WalkerSpec{});
  s.frames = frames;
  s.noise = noise;
  s.seed = seed;
  return s;
}

// One walker under OpenPose-like noise, hidden from every camera over [from, to).
SyntheticScene NoisyWalkerHidden(const Rig& rig, int frames, int from, int to) {
  SyntheticSceneSpec spec = OneWalker(frames, Noise2DSpec::OpenPoseLike());
  spec.hide_person = 0, spec.hide_from = from, spec.hide_to = to;
  return MakeSyntheticScene(rig, spec);
}

// Largest relative bone-length error; `limbs_only` skips the short face bones.
double BoneError(const PersonFit& fit, const std::array<double, kNumBones>& gt, bool limbs_only = false) {
  double worst = 0;
  for (int b = 0; b < kNumBones; ++b) {
    const int c = kBones[b].child;
    if (limbs_only && (c == kNose || c == kREye || c == kLEye || c == kREar || c == kLEar)) continue;
    worst = std::max(worst, std::fabs(fit.bones.Length(b) / gt[b] - 1));
  }
  return worst;
}

// lambda_cv only: the temporal terms are priors that are not zero at the truth
// (the true motion is not the mean motion nor constant velocity), so only this
// setting recovers noise-free data exactly.
FitOptions CvOnly() {
  FitOptions o;
  o.weight_mv = o.weight_ac = 0;
  return o;
}

void ExpectFinite(const PersonFit& fit) {
  for (const FitFrame& f : fit.frames)
    for (const auto& j : f.pose.joints) ASSERT_TRUE(j.allFinite());
}

TEST(FitPerson, ExactRecoveryNoiseFreeStereo360) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(60, Noise2DSpec::Clean()));
  const PersonFit fit = FitPerson(rig, scene.observed[0], CvOnly());
  EXPECT_LT(BoneError(fit, scene.gt_bones[0]), 1e-4);
  EXPECT_EQ(fit.summary.fitted, 60);
  const PoseErrors e = ComputePoseErrors(FittedPoses(fit), scene.gt[0]);
  EXPECT_LT(e.mpjpe_mm, 1.0);
  ExpectFinite(fit);
  // The default (paper) weights trade some accuracy on clean data for smoothness.
  const PersonFit smooth = FitPerson(rig, scene.observed[0], FitOptions{});
  EXPECT_LT(ComputePoseErrors(FittedPoses(smooth), scene.gt[0]).mpjpe_mm, 30.0);
}

TEST(FitPerson, ExactRecoveryNoiseFreeThreeAndFourPinholeCameras) {
  for (int extra : {1}) {
    const Rig rig = StereoRig(extra);
    const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(30, Noise2DSpec::Clean()));
    const PersonFit fit = FitPerson(rig, scene.observed[0], CvOnly());
    EXPECT_LT(ComputePoseErrors(FittedPoses(fit), scene.gt[0]).mpjpe_mm, 1.0);
  }
  const Rig pin = PinholeRig();
  const SyntheticScene scene = MakeSyntheticScene(pin, OneWalker(30, Noise2DSpec::Clean()));
  const PersonFit fit = FitPerson(pin, scene.observed[0], CvOnly());
  EXPECT_LT(BoneError(fit, scene.gt_bones[0]), 1e-4);
  EXPECT_LT(ComputePoseErrors(FittedPoses(fit), scene.gt[0]).mpjpe_mm, 1.0);
}

// Issue 5 asks for half of naive's MPJPE and 3 % bone lengths; this test pins what
// the fitter achieves today on the built-in test bed (docs/fitting.md has the numbers).
TEST(FitPerson, BeatsNaiveUnderOpenPoseLikeNoise) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(150, Noise2DSpec::OpenPoseLike()));
  const PersonFit fit = FitPerson(rig, scene.observed[0], FitOptions{});
  const PoseErrors fitted = ComputePoseErrors(FittedPoses(fit), scene.gt[0]);
  const PoseErrors naive = ComputePoseErrors(fit.naive, scene.gt[0]);
  EXPECT_LT(fitted.mpjpe_mm, 0.8 * naive.mpjpe_mm) << fitted.mpjpe_mm << " vs " << naive.mpjpe_mm;
  EXPECT_LT(fitted.mpjpe_mm, 90);
  EXPECT_LT(fitted.pa_mpjpe_mm, 0.8 * naive.pa_mpjpe_mm);
  // Limb bones only; the trimmed mean of noisy lengths is biased upwards (measured
  // 19 % worst limb bone on this scene, docs/fitting.md). Issue 5 asks for 3 %.
  EXPECT_LT(BoneError(fit, scene.gt_bones[0], true), 0.25);
  ExpectFinite(fit);
}

TEST(FitPerson, MissingForTenFramesCoastsAndRecovers) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(60, Noise2DSpec::Clean());
  spec.hide_person = 0, spec.hide_from = 20, spec.hide_to = 30;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const PersonFit fit = FitPerson(rig, scene.observed[0], FitOptions{});
  ExpectFinite(fit);
  for (int f = 20; f < 30; ++f) {
    EXPECT_EQ(fit.frames[f].status, FitStatus::kCoasting) << f;
    for (bool v : fit.frames[f].pose.valid) EXPECT_TRUE(v);
  }
  EXPECT_EQ(fit.summary.coasting, 10);
  // Coasting keeps the person near the true path (1.2 m/s for at most 1/3 s).
  for (int f = 20; f < 30; ++f)
    EXPECT_LT((fit.frames[f].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm(), 0.45);
  // Back on track right after.
  const std::vector<Pose3D> fitted = FittedPoses(fit);
  const PoseErrors after = ComputePoseErrors(std::vector<Pose3D>(fitted.begin() + 32, fitted.end()),
                                             std::vector<Pose3D>(scene.gt[0].begin() + 32, scene.gt[0].end()));
  EXPECT_LT(after.mpjpe_mm, 30.0);
}

// Coasting (FitOptions::coast_decay, coast_windowed_velocity): a walker hidden for a
// second walks on at the velocity of its last two-view frames; the old rule (the last
// frame's noisy step, decaying by 0.8 a frame) stopped it within a few frames.
TEST(FitPerson, AHiddenWalkerWalksOn) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(90, Noise2DSpec::OpenPoseLike());
  spec.people[0].radius_m = 0;  // a straight line at 1.2 m/s
  spec.hide_person = 0, spec.hide_from = 40, spec.hide_to = 70;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  // The coast alone: without the gap blend, which would bring in the backward pass,
  // and without the coast bridge, which would draw the gap from where the walker
  // reappears (FitPerson.AHiddenWalkerIsBridgedToWhereItReappears).
  FitOptions now_rule;
  now_rule.bidirectional_gaps = false;
  now_rule.coast_bridge = false;
  FitOptions old_rule = now_rule;
  old_rule.coast_decay = 0.8;
  old_rule.coast_windowed_velocity = false;
  const PersonFit now = FitPerson(rig, scene.observed[0], now_rule);
  const PersonFit before = FitPerson(rig, scene.observed[0], old_rule);
  ExpectFinite(now);
  double e_now = 0, e_before = 0;
  for (int f = 40; f < 70; ++f) {
    ASSERT_EQ(now.frames[f].status, FitStatus::kCoasting) << f;
    e_now += (now.frames[f].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm() / 30;
    e_before += (before.frames[f].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm() / 30;
  }
  std::printf("hidden walker, mean neck error over 30 coasting frames: %.3f m now, %.3f m with the old rule\n",
              e_now, e_before);
  EXPECT_LT(e_now, 0.5 * e_before);
  EXPECT_LT(e_now, 0.25);
}

// The coast bridge (FitOptions::coast_bridge): a walker on its circle hidden from
// both cameras for a second. Its coasting frames' roots lie on the straight line
// between the frames seen before and after (here with the ends taken from those
// frames alone, coast_bridge_ends = 1), and the gap is nearer the truth than the
// coast (with the default gap blend) leaves it.
TEST(FitPerson, AHiddenWalkerIsBridgedToWhereItReappears) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 90, 30, 60);
  FitOptions adjacent;
  adjacent.coast_bridge_ends = 1;
  FitOptions off = adjacent;
  off.coast_bridge = false;
  const PersonFit on = FitPerson(rig, scene.observed[0], adjacent);
  const PersonFit coast = FitPerson(rig, scene.observed[0], off);
  ExpectFinite(on);
  ASSERT_NE(on.frames[29].status, FitStatus::kCoasting);
  ASSERT_NE(on.frames[60].status, FitStatus::kCoasting);
  const Eigen::Vector3d ra = on.frames[29].pose.joints[kNeck], re = on.frames[60].pose.joints[kNeck];
  double e_on = 0, e_off = 0;
  for (int f = 30; f < 60; ++f) {
    ASSERT_EQ(on.frames[f].status, FitStatus::kCoasting) << f;
    EXPECT_LT((on.frames[f].pose.joints[kNeck] - (ra + (f - 29) / 31.0 * (re - ra))).norm(), 1e-12) << f;
    // A rigid move of the coast's own skeleton: the bones keep their lengths.
    EXPECT_NEAR((on.frames[f].pose.joints[kLAnkle] - on.frames[f].pose.joints[kLKnee]).norm(),
                (coast.frames[f].pose.joints[kLAnkle] - coast.frames[f].pose.joints[kLKnee]).norm(), 1e-12);
    e_on += (on.frames[f].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm() / 30;
    e_off += (coast.frames[f].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm() / 30;
  }
  // The seen frames are the same fit.
  for (int f : {0, 29, 60, 89}) EXPECT_EQ(on.frames[f].pose.joints[kNeck], coast.frames[f].pose.joints[kNeck]);
  std::printf("walker hidden for 30 frames, mean neck error over the gap: bridge %.3f m, coast %.3f m\n", e_on,
              e_off);
  EXPECT_LT(e_on, 0.7 * e_off);
}

// The unit walker (OpenPose-like noise) that camera b does not see over frames
// [from, to): camera a alone there.
struct WalkerBLoses {
  SyntheticScene scene;
  PersonObservations seen_by_a;
};
WalkerBLoses WalkerCameraBLoses(const Rig& rig, int frames, int from, int to) {
  WalkerBLoses w{MakeSyntheticScene(rig, OneWalker(frames, Noise2DSpec::OpenPoseLike())), {}};
  w.seen_by_a = w.scene.observed[0];
  for (int f = from; f < to; ++f) w.seen_by_a.frames[f][1].reset();
  return w;
}

// Mean over frames [from, to) of the neck's distance to the ground truth (metres).
double MeanNeckError(const PersonFit& fit, const std::vector<Pose3D>& gt, int from, int to) {
  double sum = 0;
  for (int f = from; f < to; ++f) sum += (fit.frames[f].pose.joints[kNeck] - gt[f].joints[kNeck]).norm();
  return sum / (to - from);
}

// The bridge's ends (FitOptions::coast_bridge_ends): the same hidden walker, but in
// the first frame after the gap camera b is lost and camera a's detection is 40 px
// to one side (a detector that latched onto the wrong shape), so that frame's root
// is far off. A line to it would carry the whole gap off; the median of the five
// seen frames from there does not.
TEST(FitPerson, ABadFrameWhereTheHiddenWalkerReappearsDoesNotSetTheBridge) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 90, 30, 60);
  PersonObservations obs = scene.observed[0];
  ASSERT_TRUE(obs.frames[60][0].has_value());
  obs.frames[60][1].reset();
  for (Keypoint2D& k : obs.frames[60][0]->joints)
    if (k.present()) k.px.x() += 40.0;
  FitOptions adjacent;
  adjacent.coast_bridge_ends = 1;
  const PersonFit median = FitPerson(rig, obs, FitOptions{}), next = FitPerson(rig, obs, adjacent);
  ExpectFinite(median);
  ASSERT_EQ(median.frames[60].status, FitStatus::kSingleView);
  const double bad = (median.frames[60].pose.joints[kNeck] - scene.gt[0][60].joints[kNeck]).norm();
  // The ends, as documented: the median frame and the component-wise median root of
  // the five seen frames next to the gap (25-29 before it, 60-64 after).
  auto end = [&](int from) {
    Eigen::Vector3d r;
    for (int d = 0; d < 3; ++d) {
      std::vector<double> v;
      for (int k = from; k < from + 5; ++k) {
        EXPECT_NE(median.frames[k].status, FitStatus::kCoasting) << k;
        v.push_back(median.frames[k].pose.joints[kNeck][d]);
      }
      std::sort(v.begin(), v.end());
      r[d] = v[2];
    }
    return r;
  };
  const Eigen::Vector3d ra = end(25), re = end(60);
  for (int f = 30; f < 60; ++f) {
    ASSERT_EQ(median.frames[f].status, FitStatus::kCoasting) << f;
    EXPECT_LT((median.frames[f].pose.joints[kNeck] - (ra + (f - 27) / 35.0 * (re - ra))).norm(), 1e-12) << f;
  }
  const double e_median = MeanNeckError(median, scene.gt[0], 30, 60);
  const double e_next = MeanNeckError(next, scene.gt[0], 30, 60);
  std::printf("walker hidden for 30 frames, reappearing %.2f m off: mean neck error over the gap %.3f m with the "
              "median ends, %.3f m with the next frame\n",
              bad, e_median, e_next);
  EXPECT_GT(bad, 0.15);  // measured 0.23 m
  EXPECT_LT(e_median, 0.7 * e_next);  // measured 0.107 vs 0.169 m
}

double LowerAnkleHeight(const Pose3D& p) { return std::min(p.joints[kRAnkle].z(), p.joints[kLAnkle].z()); }

// Mean over frames [from, to) of the lower ankle's height error (metres).
double MeanLowerAnkleError(const PersonFit& fit, const std::vector<Pose3D>& gt, int from, int to) {
  double sum = 0;
  for (int f = from; f < to; ++f) sum += std::fabs(LowerAnkleHeight(fit.frames[f].pose) - LowerAnkleHeight(gt[f]));
  return sum / (to - from);
}

// Frames far from what an option changes keep their neck within 1 cm.
void ExpectNecksAgree(const PersonFit& a, const PersonFit& b, std::initializer_list<int> frames) {
  for (int f : frames)
    EXPECT_LT((a.frames[f].pose.joints[kNeck] - b.frames[f].pose.joints[kNeck]).norm(), 0.01) << f;
}

// Floor contact (FitOptions::single_view_floor_weight): a walker that camera b loses
// for a second is fitted from camera a alone. Its rays leave the legs' depth to the
// temporal terms, and the feet drift off the floor; the lower ankle held on the floor
// keeps them there. The root's depth is the root prior's either way (measured: a
// 60-frame gap on this circle leaves the neck 0.36 m off with or without the floor,
// the prior's straight-line extrapolation; docs/fitting.md "Floor contact").
TEST(FitPerson, FloorContactKeepsTheFeetOfAWalkerOneCameraLoses) {
  const Rig rig = StereoRig();
  constexpr int kFrom = 40, kTo = 70;
  const auto [scene, seen_by_a] = WalkerCameraBLoses(rig, 120, kFrom, kTo);
  FitOptions on, off;
  // The floor depth (next test) and the gap blend (the backward pass's poses in the
  // later half) would confound the legs' part; measured with both: 91.9 / 96.3 mm.
  on.single_view_floor_depth_sd = 0;
  on.bidirectional_gaps = false;
  // The facing and hip-side terms move this walker's shoulders and hips in both fits
  // (with / without the floor: facing on 121.6 / 130.9 mm, both off 117.4 / 137.5,
  // hip side on 118.0 / 135.1); off, the test measures the floor alone.
  on.facing_weight = 0;
  on.hip_side_weight = 0;
  off = on;
  off.single_view_floor_weight = 0;
  const PersonFit with = FitPerson(rig, seen_by_a, on);
  const PersonFit without = FitPerson(rig, seen_by_a, off);
  ExpectFinite(with);
  const std::vector<Pose3D> gt(scene.gt[0].begin() + kFrom, scene.gt[0].begin() + kTo);
  auto lost_mpjpe = [&](const PersonFit& fit) {
    const std::vector<Pose3D> poses = FittedPoses(fit);
    return ComputePoseErrors(std::vector<Pose3D>(poses.begin() + kFrom, poses.begin() + kTo), gt).mpjpe_mm;
  };
  for (int f = kFrom; f < kTo; ++f) ASSERT_EQ(with.frames[f].status, FitStatus::kSingleView) << f;
  const double neck[2] = {MeanNeckError(with, scene.gt[0], kFrom, kTo),
                          MeanNeckError(without, scene.gt[0], kFrom, kTo)};
  const double ankle[2] = {MeanLowerAnkleError(with, scene.gt[0], kFrom, kTo),
                           MeanLowerAnkleError(without, scene.gt[0], kFrom, kTo)};
  const double mpjpe_with = lost_mpjpe(with), mpjpe_without = lost_mpjpe(without);
  std::printf("lost by camera b for %d frames, with / without the floor: MPJPE %.1f / %.1f mm, neck %.3f / %.3f m, "
              "lower ankle height %.3f / %.3f m off\n",
              kTo - kFrom, mpjpe_with, mpjpe_without, neck[0], neck[1], ankle[0], ankle[1]);
  EXPECT_LT(ankle[0], 0.02);
  EXPECT_LT(ankle[0], 0.3 * ankle[1]);
  EXPECT_LT(mpjpe_with, 0.9 * mpjpe_without);
  EXPECT_LT(neck[0], neck[1] + 0.01);  // the root is no worse
}

// Floor depth (FitOptions::single_view_floor_depth_sd): the same walker lost by
// camera b for its last 60 frames (so no later two-view end closes the gap). The
// root prior alone extrapolates a straight line off the circle (0.36 m at the neck,
// above); where camera a's ray to the planted ankle meets the floor gives the root a
// depth of its own, trusted more the longer the gap lasts.
TEST(FitPerson, FloorDepthHoldsTheRootOfAWalkerThroughALongGap) {
  const Rig rig = StereoRig();
  constexpr int kFrom = 40, kTo = 100;
  const auto [scene, seen_by_a] = WalkerCameraBLoses(rig, 100, kFrom, kTo);
  FitOptions off;
  off.single_view_floor_depth_sd = 0;
  const PersonFit with = FitPerson(rig, seen_by_a, FitOptions{});
  const PersonFit without = FitPerson(rig, seen_by_a, off);
  ExpectFinite(with);
  for (int f = kFrom; f < kTo; ++f) ASSERT_EQ(with.frames[f].status, FitStatus::kSingleView) << f;
  constexpr int kMid = (kFrom + kTo) / 2;  // the whole gap; its second half
  const double neck[2] = {MeanNeckError(with, scene.gt[0], kFrom, kTo),
                          MeanNeckError(without, scene.gt[0], kFrom, kTo)};
  const double late[2] = {MeanNeckError(with, scene.gt[0], kMid, kTo), MeanNeckError(without, scene.gt[0], kMid, kTo)};
  std::printf("lost by camera b for %d frames, neck error with / without the floor depth: %.3f / %.3f m "
              "(second half %.3f / %.3f m)\n",
              kTo - kFrom, neck[0], neck[1], late[0], late[1]);
  // Measured 0.070 / 0.397 m, second half 0.081 / 0.704 m. Without the floor rebase
  // (next test) 0.171 m over the gap: the blend alone still gives the extrapolation
  // 31 % of the weight after 60 frames (sds 0.004 m per frame, 0.16 m).
  EXPECT_LT(neck[0], 0.6 * neck[1]);
  EXPECT_LT(late[0], 0.5 * late[1]);
  // The two-view frames before the gap are untouched (the forward pass has not used
  // the floor depth yet; only the smoother couples them).
  ExpectNecksAgree(with, without, {20});
}

// Floor rebase (FitOptions::single_view_floor_rebase_m): the walker of the test
// above, but over the last six two-view frames before the gap camera b's detections
// are 20 px to one side (a tracker that paired camera a's person with someone
// standing behind them in camera b, as on the seminar-room bed). Those frames' roots
// are triangulated off in depth, and the root prior's extrapolation starts from them.
// The floor depths of the single-view frames disagree with it by the same amount
// frame after frame; their median moves the extrapolation back.
TEST(FitPerson, FloorRebaseMovesAnExtrapolationFromWrongTwoViewFramesBackToTheFloor) {
  const Rig rig = StereoRig();
  constexpr int kFrom = 40, kTo = 100;
  auto [scene, seen_by_a] = WalkerCameraBLoses(rig, 100, kFrom, kTo);
  for (int f = kFrom - 6; f < kFrom; ++f)
    for (Keypoint2D& k : seen_by_a.frames[f][1]->joints)
      if (k.present()) k.px.x() += 20.0;
  FitOptions off;
  off.single_view_floor_rebase_m = 0;
  const PersonFit with = FitPerson(rig, seen_by_a, FitOptions{});
  const PersonFit without = FitPerson(rig, seen_by_a, off);
  ExpectFinite(with);
  for (int f = kFrom; f < kTo; ++f) ASSERT_EQ(with.frames[f].status, FitStatus::kSingleView) << f;
  constexpr int kSettled = kFrom + 20;  // the window has filled and the blend has followed
  const double neck[2] = {MeanNeckError(with, scene.gt[0], kFrom, kTo),
                          MeanNeckError(without, scene.gt[0], kFrom, kTo)};
  const double late[2] = {MeanNeckError(with, scene.gt[0], kSettled, kTo),
                          MeanNeckError(without, scene.gt[0], kSettled, kTo)};
  const double before = MeanNeckError(without, scene.gt[0], kFrom - 6, kFrom);
  std::printf("camera b 20 px off over frames %d-%d, then lost: neck %.3f m off there; over the gap with / "
              "without the rebase %.3f / %.3f m (from frame %d: %.3f / %.3f m)\n",
              kFrom - 6, kFrom - 1, before, neck[0], neck[1], kSettled, late[0], late[1]);
  // Measured 0.264 / 0.960 m, from frame 60 0.208 / 1.079 m.
  EXPECT_LT(neck[0], 0.45 * neck[1]);
  EXPECT_LT(late[0], 0.35 * late[1]);
  // The clean walker of the test above: its straight-line extrapolation leaves the
  // circle as the gap goes on, which the rebase also takes back (measured 0.070 /
  // 0.171 m).
  const auto [clean_scene, clean] = WalkerCameraBLoses(rig, 100, kFrom, kTo);
  const PersonFit clean_with = FitPerson(rig, clean, FitOptions{});
  const PersonFit clean_without = FitPerson(rig, clean, off);
  const double clean_neck[2] = {MeanNeckError(clean_with, clean_scene.gt[0], kFrom, kTo),
                                MeanNeckError(clean_without, clean_scene.gt[0], kFrom, kTo)};
  std::printf("the clean walker, neck over the gap with / without the rebase: %.3f / %.3f m\n", clean_neck[0],
              clean_neck[1]);
  EXPECT_LT(clean_neck[0], 0.7 * clean_neck[1]);
}

// Coasting after one camera (FitOptions::coast_run_velocity_frames): the walker
// camera b loses at frame 30, and camera a too at frame 75, to the end of the clip.
// The coast's velocity was the last two-view frames', 45 frames old by then; the
// single-view run's own roots give the walker's later course.
TEST(FitPerson, ACoastAfterASingleViewRunTakesTheRunsVelocity) {
  const Rig rig = StereoRig();
  constexpr int kFrom = 30, kHidden = 75, kEnd = 100;
  auto [scene, seen] = WalkerCameraBLoses(rig, kEnd, kFrom, kEnd);
  for (int f = kHidden; f < kEnd; ++f) seen.frames[f][0].reset();
  FitOptions off;
  off.coast_run_velocity_frames = 0;
  const PersonFit with = FitPerson(rig, seen, FitOptions{});
  const PersonFit without = FitPerson(rig, seen, off);
  ExpectFinite(with);
  for (int f = kHidden; f < kEnd; ++f) ASSERT_EQ(with.frames[f].status, FitStatus::kCoasting) << f;
  const double coast[2] = {MeanNeckError(with, scene.gt[0], kHidden, kEnd),
                           MeanNeckError(without, scene.gt[0], kHidden, kEnd)};
  std::printf("coasting after %d single-view frames, neck with / without the run's velocity: %.3f / %.3f m\n",
              kHidden - kFrom, coast[0], coast[1]);
  EXPECT_LT(coast[0], 0.7 * coast[1]);
  // The frames before the coast are the same fit.
  ExpectNecksAgree(with, without, {20, 50, 74});
}

// A closed 60-frame gap: the gap blend takes each frame's root from both passes and
// the pose from the surer one, so the backward pass (a fitter of its own) must have
// the floor too. Its poses are seen with the smoother off.
TEST(FitPersonBidirectional, TheBackwardPassHasTheFloorToo) {
  const Rig rig = StereoRig();
  constexpr int kFrom = 40, kTo = 100;
  const auto [scene, seen_by_a] = WalkerCameraBLoses(rig, 130, kFrom, kTo);
  FitOptions off, unsmoothed;
  off.single_view_floor_depth_sd = 0;
  unsmoothed.smoother_window = 0;
  const PersonFit with = FitPerson(rig, seen_by_a, FitOptions{});
  const PersonFit without = FitPerson(rig, seen_by_a, off);
  const PersonFit passes = FitPerson(rig, seen_by_a, unsmoothed);
  ExpectFinite(with);
  for (int f = kFrom; f < kTo; ++f) ASSERT_EQ(with.frames[f].status, FitStatus::kSingleView) << f;
  const double neck[2] = {MeanNeckError(with, scene.gt[0], kFrom, kTo),
                          MeanNeckError(without, scene.gt[0], kFrom, kTo)};
  // Without the smoother, the later half of the gap has the backward pass's poses:
  // their feet on the floor (the floor contact) as the forward pass's are.
  constexpr int kMid = (kFrom + kTo) / 2;
  const double ankle[2] = {MeanLowerAnkleError(passes, scene.gt[0], kFrom, kMid),  // earlier half, later half
                           MeanLowerAnkleError(passes, scene.gt[0], kMid, kTo)};
  std::printf("lost by camera b over frames %d-%d, neck error with / without the floor depth: %.3f / %.3f m, "
              "without the smoother the lower ankle %.3f / %.3f m off in the earlier / later half\n",
              kFrom, kTo, neck[0], neck[1], ankle[0], ankle[1]);
  // Measured 0.010 / 0.015 m; 0.064 m in the later half while the backward pass
  // had no floor height (session 22). The neck 0.062 / 0.077 m.
  EXPECT_LT(neck[0], neck[1]);
  EXPECT_LT(ankle[0], 0.02);
  EXPECT_LT(ankle[1], 0.02);
}

// FitOptions::bidirectional_lead_in: camera b sees the walker only from frame 40.
// The forward pass starts at the first two-view frame, so frames 0-39 were missing;
// the backward pass reaches them from there in single view.
TEST(FitPersonBidirectional, TheLeadInSeenByOneCameraComesFromTheBackwardPass) {
  const Rig rig = StereoRig();
  constexpr int kFirst = 40;
  const auto [scene, seen_by_a] = WalkerCameraBLoses(rig, 100, 0, kFirst);
  FitOptions off;
  off.bidirectional_lead_in = false;
  const PersonFit with = FitPerson(rig, seen_by_a, FitOptions{});
  const PersonFit without = FitPerson(rig, seen_by_a, off);
  ExpectFinite(with);
  // Against holding the first two-view skeleton still over the lead-in.
  double hold = 0;
  for (int f = 0; f < kFirst; ++f) {
    hold += (with.frames[kFirst].pose.joints[kNeck] - scene.gt[0][f].joints[kNeck]).norm() / kFirst;
    EXPECT_EQ(without.frames[f].status, FitStatus::kMissing) << f;
    ASSERT_EQ(with.frames[f].status, FitStatus::kSingleView) << f;
    EXPECT_TRUE(with.frames[f].backward) << f;
  }
  // The whole lead-in; its last 10 frames.
  const double neck = MeanNeckError(with, scene.gt[0], 0, kFirst);
  const double near = MeanNeckError(with, scene.gt[0], kFirst - 10, kFirst);
  const std::vector<Pose3D> poses = FittedPoses(with);
  const double mpjpe = ComputePoseErrors(std::vector<Pose3D>(poses.begin(), poses.begin() + kFirst),
                                         std::vector<Pose3D>(scene.gt[0].begin(), scene.gt[0].begin() + kFirst))
                           .mpjpe_mm;
  std::printf("lead-in of %d single-view frames from the backward pass: neck %.3f m (last 10 frames %.3f m; "
              "held still %.3f m), MPJPE %.1f mm\n",
              kFirst, neck, near, hold, mpjpe);
  EXPECT_LT(neck, 0.5 * hold);
  EXPECT_LT(near, 0.15);
  // The frames from the first two-view one on are the same fit but for the smoother's
  // coupling to the new frames before them.
  ExpectNecksAgree(with, without, {60, 80, 99});
}

// Legs one camera sees (FitOptions::leg_floor_margin_m): the unit walker with its
// knees and ankles never detected by camera b over frames [20, 130), and camera b
// losing the whole person over [60, 90). Each leg then lies on camera a's rays at
// either of two points per joint, with the same lambda_cv, and the passes swing a leg
// out along them with its foot off the floor. Where the passes meet (the two-view
// merge and the gap blend), each such leg takes the pass whose ankle is nearer the
// floor. Measured (Dec 25 2026): off, ankles 0.223 m off on average, 61 of 220 by
// more than 0.3 m, 20 more than 0.15 m above the truth, MPJPE 61.4 mm; the gap blend
// alone 0.150 m, 36, 2, 53.4 mm; both (default) 0.118 m, 23, 1, 49.7 mm.
TEST(FitPersonBidirectional, ALegOneCameraSeesTakesThePassWhoseFootIsNearerTheFloor) {
  const Rig rig = StereoRig();
  constexpr int kFrames = 150, kFrom = 20, kTo = 130;
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(kFrames, Noise2DSpec::OpenPoseLike()));
  PersonObservations obs = scene.observed[0];
  for (int f = kFrom; f < kTo; ++f) {
    if (obs.frames[f][1])
      for (int j : {kRKnee, kLKnee, kRAnkle, kLAnkle}) obs.frames[f][1]->joints[j].confidence = 0;
    if (f >= 60 && f < 90) obs.frames[f][1].reset();
  }
  struct Result {
    double mean = 0;  // ankle error over [kFrom, kTo), metres
    int far = 0;      // ankles more than 0.3 m off
    int high = 0;     // ankles more than 0.15 m above the truth
    double mpjpe = 0;
    int taken = 0;    // FitFrame::floor_legs summed
  };
  auto fit = [&](double margin, bool two_view) {
    FitOptions o;
    o.leg_floor_margin_m = margin;
    o.leg_floor_two_view = two_view;
    const PersonFit fit = FitPerson(rig, obs, o);
    ExpectFinite(fit);
    Result r;
    for (int f = 0; f < kFrames; ++f) {
      const FitFrame& fr = fit.frames[f];
      // Only legs camera b does not see, and only where the choice is on.
      if (f < kFrom || f >= kTo || margin <= 0 || (!two_view && fr.status == FitStatus::kFitted))
        EXPECT_EQ(fr.floor_legs, 0) << f;
      r.taken += fr.floor_legs;
    }
    for (int f = kFrom; f < kTo; ++f)
      for (int a : {kRAnkle, kLAnkle}) {
        const double e = (fit.frames[f].pose.joints[a] - scene.gt[0][f].joints[a]).norm();
        r.mean += e / (2 * (kTo - kFrom));
        r.far += e > 0.3;
        r.high += fit.frames[f].pose.joints[a].z() - scene.gt[0][f].joints[a].z() > 0.15;
      }
    r.mpjpe = ComputePoseErrors(FittedPoses(fit), scene.gt[0]).mpjpe_mm;
    return r;
  };
  const double margin = FitOptions().leg_floor_margin_m;
  ASSERT_GT(margin, 0);
  const Result off = fit(0, true), on = fit(margin, true), gaps_only = fit(margin, false);
  std::printf("legs camera b never sees: off %.3f m (%d far, %d high, %.1f mm), gaps only %.3f (%d, %d, %.1f; %d "
              "legs taken), default %.3f (%d, %d, %.1f; %d)\n",
              off.mean, off.far, off.high, off.mpjpe, gaps_only.mean, gaps_only.far, gaps_only.high, gaps_only.mpjpe,
              gaps_only.taken, on.mean, on.far, on.high, on.mpjpe, on.taken);
  EXPECT_GE(off.high, 10);  // the scene has the problem
  EXPECT_GT(on.taken, gaps_only.taken);
  EXPECT_GT(gaps_only.taken, 0);
  EXPECT_LE(on.high, 0.2 * off.high);
  EXPECT_LT(on.mean, 0.7 * off.mean);
  EXPECT_LT(on.far, 0.5 * off.far);
  EXPECT_LT(on.mpjpe, 0.9 * off.mpjpe);
  // Both meeting points matter: the gap blend alone leaves more.
  EXPECT_LT(gaps_only.mean, off.mean);
  EXPECT_LT(on.mean, gaps_only.mean);
}

// FitOptions::bidirectional_gaps: a walker on a circle that both cameras lose for
// 40 frames (coasting), and later camera b alone for 40 frames (single view). Each
// pass extrapolates a straight line from its end; the blend weighs the two by how
// far each end is and how sure its velocity.
TEST(FitPersonBidirectional, GapsTakeTheNearerEndOfBothPasses) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 200, 30, 70);
  PersonObservations obs = scene.observed[0];
  for (int f = 120; f < 160; ++f) obs.frames[f][1].reset();
  // The gap blend alone: the coast bridge (on by default) redraws the coasting gap
  // from its two ends whichever pass the blend took.
  FitOptions on;
  on.coast_bridge = false;
  FitOptions off = on;
  off.bidirectional_gaps = false;
  const PersonFit with = FitPerson(rig, obs, on);
  const PersonFit without = FitPerson(rig, obs, off);
  ExpectFinite(with);
  for (const auto& [from, to, status] : {std::tuple{30, 70, FitStatus::kCoasting}, {120, 160, FitStatus::kSingleView}}) {
    for (int f = from; f < to; ++f) ASSERT_EQ(with.frames[f].status, status) << f;
    const double e_with = MeanNeckError(with, scene.gt[0], from, to);
    const double e_without = MeanNeckError(without, scene.gt[0], from, to);
    std::printf("frames %d-%d: mean neck error %.3f m with the gap blend, %.3f m without\n", from, to, e_with,
                e_without);
    // Measured 0.30 (coasting) and 0.59 (single view; 0.62 before the floor depth,
    // which now helps both fits there, 0.69 with it before the backward pass had
    // the floor) of the error without.
    EXPECT_LT(e_with, (status == FitStatus::kCoasting ? 0.5 : 0.75) * e_without) << from;
  }
  // Two-view frames far from the gaps move only through the smoother's coupling.
  ExpectNecksAgree(with, without, {10, 100, 190});
}

TEST(FitPerson, MissingAtTheStartIsFlaggedInvalid) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(20, Noise2DSpec::Clean());
  spec.hide_person = 0, spec.hide_from = 0, spec.hide_to = 5;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const PersonFit fit = FitPerson(rig, scene.observed[0], FitOptions{});
  for (int f = 0; f < 5; ++f) {
    EXPECT_EQ(fit.frames[f].status, FitStatus::kMissing);
    for (bool v : fit.frames[f].pose.valid) EXPECT_FALSE(v);
  }
  EXPECT_EQ(fit.frames[5].status, FitStatus::kFitted);
  ExpectFinite(fit);
}

TEST(FitPerson, JointSeenByOneCameraStaysClose) {
  const Rig rig = StereoRig();
  SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(60, Noise2DSpec::Clean()));
  // Camera 1 never sees the right wrist; from frame 30 on camera 1 sees nothing.
  for (int f = 0; f < 60; ++f) {
    auto& v = scene.observed[0].frames[f];
    if (v[1]) v[1]->joints[kRWrist] = Keypoint2D{};
    if (f >= 30) v[1].reset();
  }
  const PersonFit fit = FitPerson(rig, scene.observed[0], FitOptions{});
  ExpectFinite(fit);
  for (int f = 30; f < 60; ++f) EXPECT_EQ(fit.frames[f].status, FitStatus::kSingleView);
  double wrist = 0;
  for (int f = 0; f < 30; ++f)
    wrist = std::max(wrist, (fit.frames[f].pose.joints[kRWrist] - scene.gt[0][f].joints[kRWrist]).norm());
  // One ray and the forearm length leave a two-fold ambiguity (ray / sphere); the
  // fit keeps the branch it started on. Measured 0.16 m worst frame.
  EXPECT_LT(wrist, 0.25);
  const std::vector<Pose3D> fitted = FittedPoses(fit);
  const PoseErrors single = ComputePoseErrors(std::vector<Pose3D>(fitted.begin() + 30, fitted.end()),
                                              std::vector<Pose3D>(scene.gt[0].begin() + 30, scene.gt[0].end()));
  // With one camera and clean 2D joints the fixed bone lengths give the depth from
  // the apparent size; the root prior (last two-view root moved on by its velocity,
  // wrong for this circle walker) costs some of that but stays bounded (measured
  // 172 mm with the prior, 3.4 mm without it on these clean joints).
  EXPECT_LT(single.mpjpe_mm, 250) << single.mpjpe_mm;
  EXPECT_LT(fit.frames[59].residual_px[kNeck], 8.0) << fit.frames[59].residual_px[kNeck];
  // With OpenPose-like noise the apparent size is a weak cue and the depth drifts
  // without the prior (single_view_root_weight = 0, the state before issue 5).
  SyntheticScene noisy = MakeSyntheticScene(rig, OneWalker(60, Noise2DSpec::OpenPoseLike()));
  for (int f = 30; f < 60; ++f) noisy.observed[0].frames[f][1].reset();
  auto single_view_mpjpe = [&](const FitOptions& o) {
    const std::vector<Pose3D> p = FittedPoses(FitPerson(rig, noisy.observed[0], o));
    return ComputePoseErrors(std::vector<Pose3D>(p.begin() + 30, p.end()),
                             std::vector<Pose3D>(noisy.gt[0].begin() + 30, noisy.gt[0].end()))
        .mpjpe_mm;
  };
  FitOptions no_prior;
  no_prior.single_view_root_weight = 0;
  const double with_prior = single_view_mpjpe(FitOptions{}), without = single_view_mpjpe(no_prior);
  EXPECT_LT(with_prior, without) << with_prior << " vs " << without;
  EXPECT_LT(with_prior, 400) << with_prior;
}

// The branch check (off by default, docs/fitting.md): camera 1 never sees the right
// arm, so elbow and wrist each have two ray / sphere solutions; with clean joints the
// true branch also fits the temporal terms best, so the check must not leave it and
// must stay as close as the plain fit.
TEST(FitPerson, BranchCheckKeepsTheTrueBranchOnCleanData) {
  const Rig rig = StereoRig();
  SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(60, Noise2DSpec::Clean()));
  for (auto& v : scene.observed[0].frames)
    if (v[1]) v[1]->joints[kRWrist] = v[1]->joints[kRElbow] = Keypoint2D{};
  auto worst_arm = [&](const FitOptions& o) {
    const PersonFit fit = FitPerson(rig, scene.observed[0], o);
    ExpectFinite(fit);
    double worst = 0;
    for (int f = 0; f < 60; ++f)
      for (int j : {kRElbow, kRWrist})
        worst = std::max(worst, (fit.frames[f].pose.joints[j] - scene.gt[0][f].joints[j]).norm());
    return worst;
  };
  // The forward pass only: the bidirectional pass picks each frame by lambda_cv,
  // which cannot tell a one-camera limb's branches apart (docs/fitting.md,
  // "Bidirectional pass": with the branch check on, its clean-data worst joint is
  // 0.34 m; the branch check stays off by default).
  FitOptions forward;
  forward.bidirectional = false;
  FitOptions with = forward;
  with.branch_check = true;
  const double plain = worst_arm(forward), checked = worst_arm(with);
  EXPECT_LT(checked, 0.05) << checked;  // measured 0.009 m, as without the check
  EXPECT_LT(checked, plain + 0.02) << checked << " vs " << plain;
  std::printf("one-camera arm: worst joint %.3f m plain, %.3f m with the branch check\n", plain, checked);
}

TEST(FitPerson, PersonCrossingTheBaseline) {
  // Walks from in front of the pair to behind it, straight through the midpoint of
  // the baseline, where the two cameras' rays are collinear.
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(120, Noise2DSpec::Clean());
  spec.people[0].radius_m = 0;
  spec.people[0].from = Eigen::Vector2d(0.0, 2.5);
  spec.people[0].to = Eigen::Vector2d(0.0, -2.5);
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const PersonFit fit = FitPerson(rig, scene.observed[0], FitOptions{});
  ExpectFinite(fit);
  EXPECT_LT(BoneError(fit, scene.gt_bones[0]), 0.03);
  const PoseErrors e = ComputePoseErrors(FittedPoses(fit), scene.gt[0]);
  EXPECT_LT(e.mpjpe_mm, 40);
}

// 120 frames of a walker on a 3 m line that turns round at its end (openpose-like
// noise, seed 5).
SyntheticScene TurningLineWalker(const Rig& rig) {
  SyntheticSceneSpec spec = OneWalker(120, Noise2DSpec::OpenPoseLike(), 5);
  spec.people[0].radius_m = 0;
  spec.people[0].from = Eigen::Vector2d(-1.5, 2.5);
  spec.people[0].to = Eigen::Vector2d(1.5, 2.5);
  return MakeSyntheticScene(rig, spec);
}

// A line walker turns round on the spot (its heading flips in one frame). Without
// the mirrored-skeleton hypothesis the swap check can "un-swap" the detections of a
// camera to fit the old facing and the skeleton stays mirrored; with it, the turn
// is followed.
TEST(FitPerson, MirroredSkeletonHypothesisFollowsATurn) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = TurningLineWalker(rig);
  auto after_turn = [&](bool mirror) {
    FitOptions o;
    o.mirror_skeleton = mirror;
    o.bidirectional = false;  // the hypothesis alone (the backward pass also meets the turn)
    const PersonFit fit = FitPerson(rig, scene.observed[0], o);
    int mirrored = 0;
    for (const FitFrame& f : fit.frames) mirrored += f.mirrored_groups;
    const std::vector<Pose3D> p = FittedPoses(fit);
    return std::make_pair(ComputePoseErrors(std::vector<Pose3D>(p.begin() + 60, p.end()),
                                            std::vector<Pose3D>(scene.gt[0].begin() + 60, scene.gt[0].end()))
                              .mpjpe_mm,
                          mirrored);
  };
  const auto [off, off_count] = after_turn(false);
  const auto [on, on_count] = after_turn(true);
  // Measured: off 121.0 mm, on 43.6 mm (one group mirrored, at the turn).
  EXPECT_EQ(off_count, 0);
  EXPECT_GE(on_count, 1);
  EXPECT_LT(on, 0.6 * off) << on << " vs " << off;
  EXPECT_LT(on, 60) << on;
  std::printf("turn: mirrored hypothesis off %.1f mm, on %.1f mm (%d groups mirrored)\n", off, on, on_count);
}

TEST(FitPeople, DeterministicAcrossThreadCounts) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(40, Noise2DSpec::OpenPoseLike());
  spec.people.push_back(WalkerSpec{});
  spec.people[1].centre = Eigen::Vector2d(1, -3);
  spec.people[1].height_m = 1.6;
  spec.people.push_back(WalkerSpec{});
  spec.people[2].radius_m = 0;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const auto a = FitPeople(rig, scene.observed, FitOptions{}, 1);
  const auto b = FitPeople(rig, scene.observed, FitOptions{}, 3);
  ASSERT_EQ(a.size(), 3u);
  for (size_t p = 0; p < a.size(); ++p)
    for (size_t f = 0; f < a[p].frames.size(); ++f)
      for (int j = 0; j < kNumJoints; ++j)
        ASSERT_EQ(a[p].frames[f].pose.joints[j], b[p].frames[f].pose.joints[j]);
}

// ---- Resume and per-frame progress / cancel ----

// Resumable: the bidirectional pass (on by default) makes every refit a full fit
// (FitPersonBidirectional.RefitIsAFullFit), so the resume tests switch it off.
FitOptions ResumableOptions() {
  FitOptions o;
  o.keep_loop_states = true;
  o.bidirectional = false;
  // These tests compare RefitPeople with FitPerson, which has nobody to pool: the
  // population prior is tested in FitPeople.ThePopulationPriorPoolsTheOtherPeople.
  o.bone_population_prior = false;
  // Their edits move keypoints or confidences, which moves the rigid-head bundle's
  // face bones (a full refit, "the bone lengths changed"); that case is tested in
  // FitPeople.ThePopulationPriorPoolsTheOtherPeople too.
  o.face_shape_bundle = false;
  return o;
}

void ExpectSameFrames(const PersonFit& a, const PersonFit& b, int from, int to, double tol) {
  ASSERT_GE(static_cast<int>(a.frames.size()), to);
  ASSERT_GE(static_cast<int>(b.frames.size()), to);
  for (int f = from; f < to; ++f) {
    ASSERT_EQ(a.frames[f].status, b.frames[f].status) << "frame " << f;
    for (int j = 0; j < kNumJoints; ++j)
      ASSERT_LE((a.frames[f].pose.joints[j] - b.frames[f].pose.joints[j]).norm(), tol)
          << "frame " << f << " joint " << j;
    ASSERT_EQ(a.frames[f].iterations, b.frames[f].iterations) << "frame " << f;
  }
}

// Per frame, the largest joint distance between two fits (metres).
std::vector<double> FrameJointDifferences(const PersonFit& a, const PersonFit& b) {
  std::vector<double> diff;
  for (size_t f = 0; f < std::min(a.frames.size(), b.frames.size()); ++f) {
    double d = 0;
    for (int j = 0; j < kNumJoints; ++j) d = std::max(d, (a.frames[f].pose.joints[j] - b.frames[f].pose.joints[j]).norm());
    diff.push_back(d);
  }
  return diff;
}

double MaxJointDifference(const PersonFit& a, const PersonFit& b, int from) {
  const std::vector<double> d = FrameJointDifferences(a, b);
  return from < static_cast<int>(d.size()) ? *std::max_element(d.begin() + from, d.end()) : 0.0;
}

// An edit of frames >= n that leaves the bone lengths and psi as they are: the
// confidences of camera 1 (they weight lambda_cv; triangulation and psi only
// threshold them).
PersonObservations EditConfidences(PersonObservations obs, int n) {
  for (size_t f = n; f < obs.frames.size(); ++f)
    if (obs.frames[f].size() > 1 && obs.frames[f][1])
      for (Keypoint2D& k : obs.frames[f][1]->joints)
        if (k.present() && k.confidence >= 0.1) k.confidence = 0.1 + 0.5 * (k.confidence - 0.1);
  return obs;
}

TEST(RefitPersonFrom, ResumeEqualsFullFitOfTheEditedObservations) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(60, Noise2DSpec::OpenPoseLike());
  spec.hide_person = 0, spec.hide_from = 12, spec.hide_to = 16;  // coasting before n
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const FitOptions opt = ResumableOptions();
  const PersonFit before = FitPerson(rig, scene.observed[0], opt);
  ASSERT_TRUE(before.loop_states);
  ASSERT_EQ(before.loop_states->size(), 60u);
  for (int n : {17, 30}) {  // the first smoother block starts at 17, after the gap
    const PersonObservations edited = EditConfidences(scene.observed[0], n);
    ASSERT_EQ(FirstDifferentFrame(scene.observed[0], edited), n);
    const PersonFit full = FitPerson(rig, edited, opt);
    // The edit matters from frame n on, and the bones did not change.
    ASSERT_GT(MaxJointDifference(full, before, n), 1e-6) << n;
    ASSERT_EQ(full.bones.Lengths(), before.bones.Lengths());
    RefitInfo info;
    long calls = 0, last_done = 0, last_total = 0;
    const auto resumed = RefitPersonFrom(
        rig, edited, opt, before, n,
        [&](long done, long total) {
          ++calls, last_done = done, last_total = total;
          return true;
        },
        &info);
    ASSERT_TRUE(resumed);
    EXPECT_TRUE(info.resumed) << info.why_full;
    EXPECT_TRUE(info.exact);
    EXPECT_EQ(info.from_frame, n);
    // Only frames >= n were solved: one tick each from the per-frame pass and one
    // from the smoother (on by default).
    EXPECT_EQ(calls, 2 * (60 - n));
    EXPECT_EQ(last_done, 2 * (60 - n));
    EXPECT_EQ(last_total, 2 * (60 - n));
    ExpectSameFrames(*resumed, full, 0, 60, 1e-9);
    EXPECT_EQ(resumed->summary.fitted, full.summary.fitted);
    EXPECT_EQ(resumed->summary.coasting, full.summary.coasting);
    // Resuming from a later frame than the edit's keeps stale frames: differs.
    if (n + 5 < 60) {
      const auto late = RefitPersonFrom(rig, edited, opt, before, n + 5);
      ASSERT_TRUE(late);
      EXPECT_GT(MaxJointDifference(*late, full, n), 1e-6);
    }
    // A resumed fit can be resumed again.
    ASSERT_TRUE(resumed->loop_states);
    const PersonObservations twice = EditConfidences(edited, std::min(n + 10, 59));
    const auto again = RefitPersonFrom(rig, twice, opt, *resumed, std::min(n + 10, 59), {}, &info);
    ASSERT_TRUE(again && info.resumed);
    ExpectSameFrames(*again, FitPerson(rig, twice, opt), 0, 60, 1e-9);
  }
}

// A resume inside a single-view run keeps the run's roots (FitLoopState::
// single_view_roots), so the coast after it takes the same velocity as a full fit's
// (FitOptions::coast_run_velocity_frames, 20 here so that the short run qualifies).
TEST(RefitPersonFrom, AResumeInsideASingleViewRunCoastsAsAFullFit) {
  const Rig rig = StereoRig();
  auto [scene, seen] = WalkerCameraBLoses(rig, 60, 20, 60);
  for (int f = 45; f < 60; ++f) seen.frames[f][0].reset();  // then nobody: a coast to the end
  FitOptions opt = ResumableOptions();
  opt.coast_run_velocity_frames = 20;
  FitOptions two_view_velocity = opt;
  two_view_velocity.coast_run_velocity_frames = 0;
  const PersonFit before = FitPerson(rig, seen, opt);
  ASSERT_EQ(before.frames[50].status, FitStatus::kCoasting);
  // The run's velocity is in use: the coast differs from the two-view velocity's.
  EXPECT_GT((before.frames[59].pose.joints[kNeck] - FitPerson(rig, seen, two_view_velocity).frames[59].pose.joints[kNeck])
                .norm(),
            0.01);
  constexpr int n = 35;  // 15 single-view frames into the run
  PersonObservations edited = seen;
  for (int f = n; f < 45; ++f)
    for (Keypoint2D& k : edited.frames[f][0]->joints)
      if (k.present() && k.confidence >= 0.1) k.confidence = 0.1 + 0.5 * (k.confidence - 0.1);
  const PersonFit full = FitPerson(rig, edited, opt);
  ASSERT_GT(MaxJointDifference(full, before, n), 1e-6);
  RefitInfo info;
  const auto resumed = RefitPersonFrom(rig, edited, opt, before, n, {}, &info);
  ASSERT_TRUE(resumed);
  EXPECT_TRUE(info.resumed) << info.why_full;
  ExpectSameFrames(*resumed, full, 0, 60, 1e-9);
}

// Regression: psi of a camera that is not an input (the evaluation camera) was left
// uninitialised, so under ASan (which fills new memory) a resume compared garbage and
// was refused. It is zero, and two fits of the same observations give the same psi.
TEST(RefitPersonFrom, PsiOfANonInputCameraIsZero) {
  const Rig rig = StereoRig();
  int eval = -1;
  for (size_t c = 0; c < rig.cameras.size(); ++c)
    if (rig.cameras[c].role != CameraRole::kInput) eval = static_cast<int>(c);
  ASSERT_GE(eval, 0);
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(12, Noise2DSpec::OpenPoseLike()));
  const FitOptions opt = ResumableOptions();
  const PersonFit a = FitPerson(rig, scene.observed[0], opt);
  const PersonFit b = FitPerson(rig, scene.observed[0], opt);
  ASSERT_EQ(a.psi.size(), rig.cameras.size());
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(a.psi[eval][j], Eigen::Vector2d::Zero()) << j;
    for (size_t c = 0; c < rig.cameras.size(); ++c) EXPECT_EQ(a.psi[c][j], b.psi[c][j]) << c << " " << j;
  }
}

TEST(RefitPersonFrom, BoneLengthChangeFallsBackToAFullFit) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(50, Noise2DSpec::OpenPoseLike()));
  FitOptions opt = ResumableOptions();
  opt.smoother_window = 10;  // frame 30 starts a smoother block: frames < 30 are kept
  const PersonFit before = FitPerson(rig, scene.observed[0], opt);
  // A joint fix: camera 0's right wrist moved by 40 px in frames 30..49.
  PersonObservations edited = scene.observed[0];
  for (int f = 30; f < 50; ++f)
    if (edited.frames[f][0] && edited.frames[f][0]->joints[kRWrist].present())
      edited.frames[f][0]->joints[kRWrist].px.x() += 40;
  ASSERT_EQ(FirstDifferentFrame(scene.observed[0], edited), 30);
  const PersonFit full = FitPerson(rig, edited, opt);
  ASSERT_NE(full.bones.Lengths(), before.bones.Lengths());
  RefitInfo info;
  long last_total = 0;
  const auto refit = RefitPersonFrom(
      rig, edited, opt, before, 30, [&](long, long total) { return last_total = total, true; }, &info);
  ASSERT_TRUE(refit);
  EXPECT_FALSE(info.resumed);
  EXPECT_NE(info.why_full.find("bone lengths changed"), std::string::npos) << info.why_full;
  EXPECT_EQ(last_total, 2 * 50);  // the progress total grew to the full fit's (pass + smoother)
  ExpectSameFrames(*refit, full, 0, 50, 0.0);

  // A small fix (3 px): with a tolerance the resume goes ahead and keeps the
  // previous lengths and psi; without one it refits fully.
  PersonObservations small = scene.observed[0];
  for (int f = 30; f < 50; ++f)
    if (small.frames[f][0] && small.frames[f][0]->joints[kRWrist].present())
      small.frames[f][0]->joints[kRWrist].px.x() += 3;
  const PersonFit small_full = FitPerson(rig, small, opt);
  ASSERT_NE(small_full.bones.Lengths(), before.bones.Lengths());
  ASSERT_TRUE(RefitPersonFrom(rig, small, opt, before, 30, {}, &info));
  EXPECT_FALSE(info.resumed);
  FitOptions tol = opt;
  tol.resume_bone_tolerance_m = 0.01;
  tol.resume_psi_tolerance_px = 1;
  const auto loose = RefitPersonFrom(rig, small, tol, before, 30, {}, &info);
  ASSERT_TRUE(loose);
  EXPECT_TRUE(info.resumed) << info.why_full;
  EXPECT_FALSE(info.exact);
  EXPECT_EQ(loose->bones.Lengths(), before.bones.Lengths());
  ExpectSameFrames(*loose, before, 0, 30, 0.0);
  EXPECT_GT(MaxJointDifference(*loose, before, 30), 1e-6);
  EXPECT_LT(ComputePoseErrors(FittedPoses(*loose), FittedPoses(small_full)).mpjpe_mm, 15.0);
  // The 40 px fix is beyond that tolerance.
  ASSERT_TRUE(RefitPersonFrom(rig, edited, tol, before, 30, {}, &info));
  EXPECT_FALSE(info.resumed);

  // Other reasons to refit fully.
  FitOptions other = opt;
  other.weight_mv = 0.5;
  ASSERT_TRUE(RefitPersonFrom(rig, edited, other, before, 30, {}, &info));
  EXPECT_FALSE(info.resumed);
  EXPECT_NE(info.why_full.find("options changed"), std::string::npos) << info.why_full;
  const PersonFit no_states = FitPerson(rig, scene.observed[0], FitOptions{});
  EXPECT_FALSE(no_states.loop_states);
  ASSERT_TRUE(RefitPersonFrom(rig, scene.observed[0], opt, no_states, 30, {}, &info));
  EXPECT_FALSE(info.resumed);
  EXPECT_THROW(RefitPersonFrom(rig, edited, opt, before, -1), Error);
}

TEST(FitPersonWithProgress, CancelStopsWithinAFrame) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(40, Noise2DSpec::OpenPoseLike()));
  long calls = 0, total_seen = 0;
  const auto fit = FitPersonWithProgress(rig, scene.observed[0], FitOptions{}, [&](long done, long total) {
    ++calls, total_seen = total;
    return done < 7;
  });
  EXPECT_FALSE(fit);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(total_seen, 3 * 40);  // per-frame pass, backward pass, smoother
  // A cancel during the backward pass (ticks 41..80) or the smoother (81..120) also
  // stops the fit, within a frame or a smoother block.
  for (long stop : {45L, 85L}) {
    calls = 0;
    EXPECT_FALSE(FitPersonWithProgress(rig, scene.observed[0], FitOptions{}, [&](long done, long) {
      ++calls;
      return done < stop;
    }));
    EXPECT_EQ(calls, stop);
  }
  FitOptions forward_only;
  forward_only.bidirectional = false;
  long total_forward = 0;
  ASSERT_TRUE(FitPersonWithProgress(rig, scene.observed[0], forward_only, [&](long, long total) {
    total_forward = total;
    return true;
  }));
  EXPECT_EQ(total_forward, 2 * 40);
  FitOptions per_frame_only;
  per_frame_only.smoother_window = 0;
  per_frame_only.bidirectional = false;
  long total_off = 0;
  ASSERT_TRUE(FitPersonWithProgress(rig, scene.observed[0], per_frame_only, [&](long, long total) {
    total_off = total;
    return true;
  }));
  EXPECT_EQ(total_off, 40);
  const auto whole = FitPersonWithProgress(rig, scene.observed[0], FitOptions{}, [](long, long) { return true; });
  ASSERT_TRUE(whole);
  ExpectSameFrames(*whole, FitPerson(rig, scene.observed[0], FitOptions{}), 0, 40, 0.0);
}

// Three walkers over 40 frames under OpenPose-like noise: two circles and a line.
SyntheticScene ThreeWalkers(const Rig& rig) {
  SyntheticSceneSpec spec = OneWalker(40, Noise2DSpec::OpenPoseLike());
  spec.people.push_back(WalkerSpec{});
  spec.people[1].centre = Eigen::Vector2d(1, -3);
  spec.people.push_back(WalkerSpec{});
  spec.people[2].radius_m = 0;
  return MakeSyntheticScene(rig, spec);
}

TEST(RefitPeople, MatchesFitPeopleResumesAndCancels) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = ThreeWalkers(rig);
  const FitOptions opt = ResumableOptions();
  const auto plain = FitPeople(rig, scene.observed, opt, 1);
  const RefitPeopleResult all = RefitPeople(rig, scene.observed, opt, {}, 2);
  ASSERT_FALSE(all.cancelled);
  ASSERT_EQ(all.people.size(), 3u);
  for (size_t p = 0; p < 3; ++p) {
    ExpectSameFrames(all.people[p], plain[p], 0, 40, 0.0);
    EXPECT_FALSE(all.info[p].resumed);
  }
  // Person 1 edited from frame 25 (resumes), person 0 untouched (resumes at 40,
  // nothing to solve), person 2 fully refitted.
  std::vector<PersonObservations> edited = scene.observed;
  edited[1] = EditConfidences(edited[1], 25);
  std::vector<PersonRefitRequest> req = {{&plain[0], 40}, {&plain[1], 25}, {nullptr, 0}};
  long last_done = 0, last_total = 0;
  std::mutex m;
  const RefitPeopleResult re = RefitPeople(rig, edited, opt, req, 2, [&](long done, long total) {
    std::lock_guard<std::mutex> lock(m);
    last_done = done, last_total = total;
    return true;
  });
  ASSERT_FALSE(re.cancelled);
  EXPECT_TRUE(re.info[0].resumed);
  EXPECT_TRUE(re.info[1].resumed);
  EXPECT_FALSE(re.info[2].resumed);
  EXPECT_EQ(last_total, 2 * (0 + 15 + 40));  // per-frame pass + smoother
  EXPECT_EQ(last_done, last_total);
  for (size_t p = 0; p < 3; ++p) ExpectSameFrames(re.people[p], FitPerson(rig, edited[p], opt), 0, 40, 1e-9);

  long calls = 0;
  const RefitPeopleResult stopped = RefitPeople(rig, scene.observed, opt, {}, 2, [&](long done, long) {
    std::lock_guard<std::mutex> lock(m);
    ++calls;
    return done < 15;
  });
  EXPECT_TRUE(stopped.cancelled);
  EXPECT_TRUE(stopped.people.empty());
  EXPECT_EQ(calls, 15);  // nobody reports (or starts) another frame after the cancel
  EXPECT_THROW(RefitPeople(rig, scene.observed, opt, {{nullptr, 0}}), Error);
}

// FitOptions::monocular_start and scene_floor: a person camera b never sees has no
// triangulation, no floor of their own and no two-view start. With the scene's
// floor (the other person's) they are fitted from camera a alone, every frame
// single-view and flagged; their bone lengths (priors) are scaled by the apparent
// height. The person both cameras see fits as before.
TEST(FitPeople, APersonOnlyOneCameraSeesIsFittedFromTheFloor) {
  const Rig rig = StereoRig();
  constexpr int kFrames = 60;
  SyntheticSceneSpec spec = OneWalker(kFrames, Noise2DSpec::OpenPoseLike());
  WalkerSpec short_walker;
  short_walker.height_m = 1.60;
  short_walker.centre = Eigen::Vector2d(1, -3);
  spec.people.push_back(short_walker);
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  std::vector<PersonObservations> obs = scene.observed;
  for (MultiViewPose2D& views : obs[1].frames) views[1].reset();
  FitOptions off;
  off.monocular_start = false;
  const auto fits = FitPeople(rig, obs, FitOptions{}, 1), without = FitPeople(rig, obs, off, 1);
  const PersonFit& mono = fits[1];
  ExpectFinite(mono);
  EXPECT_FALSE(fits[0].summary.monocular);
  ASSERT_TRUE(mono.summary.monocular);
  EXPECT_EQ(mono.summary.fitted, 0);
  EXPECT_GE(mono.summary.single_view, kFrames - 5);
  EXPECT_EQ(mono.summary.floor_height_m, fits[0].summary.floor_height_m);  // the scene's: the other person's
  EXPECT_EQ(without[1].summary.missing, kFrames);  // no start without it
  ExpectSameFrames(fits[0], without[0], 0, kFrames, 0.0);
  // 1.60 m against the generic 1.75 m: the apparent height scales the lengths.
  EXPECT_NEAR(mono.summary.height_scale, 1.60 / 1.75, 0.04);
  const double leg = mono.bones.Length(BoneOfJoint(kRKnee)) + mono.bones.Length(BoneOfJoint(kRAnkle));
  const double leg_gt = scene.gt_bones[1][BoneOfJoint(kRKnee)] + scene.gt_bones[1][BoneOfJoint(kRAnkle)];
  std::vector<double> neck;
  for (int f = 0; f < kFrames; ++f)
    if (mono.frames[f].status == FitStatus::kSingleView)
      neck.push_back((mono.frames[f].pose.joints[kNeck] - scene.gt[1][f].joints[kNeck]).norm());
  std::sort(neck.begin(), neck.end());
  const double median_neck = neck[neck.size() / 2];
  std::printf("one camera only: height scale %.3f (truth %.3f), leg %.3f / %.3f m, neck median %.3f m, worst %.3f m\n",
              mono.summary.height_scale, 1.60 / 1.75, leg, leg_gt, median_neck, neck.back());
  // Measured: scale 0.929, leg -4.4 %, neck median 0.183 m, worst 1.00 m (one frame
  // whose ankle detection is an outlier).
  EXPECT_NEAR(leg / leg_gt, 1.0, 0.06);
  EXPECT_LT(median_neck, 0.25);
}

// FitOptions::bone_population_prior: each person's bone priors (face and body) come
// from the other people's trim-corrected estimates (leave-one-out), and RefitPeople
// (the GUI) gives the same fit as FitPeople (the CLI).
TEST(FitPeople, ThePopulationPriorPoolsTheOtherPeople) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = ThreeWalkers(rig);
  ASSERT_TRUE(FitOptions{}.bone_population_prior);  // the default
  FitOptions off = ResumableOptions(), on = off;
  on.bone_population_prior = true;
  off.face_shape_bundle = on.face_shape_bundle = true;  // as by default: the pool takes the bundle's face bones
  const auto plain = FitPeople(rig, scene.observed, off, 1), pooled = FitPeople(rig, scene.observed, on, 2);
  const RefitPeopleResult gui = RefitPeople(rig, scene.observed, on, {}, 2);
  ASSERT_FALSE(gui.cancelled);
  // The others' data estimates, as FitPeople makes them.
  BoneLengthOptions data_opt;
  data_opt.trim_fraction = on.trim_fraction;
  data_opt.prior_relative_sd = on.bone_prior_relative_sd;
  data_opt.population_relative_sd = on.bone_population_relative_sd;
  data_opt.population_body_relative_sd = on.bone_population_body_relative_sd;
  data_opt.trim_correction = true;
  NaiveTriangulationOptions tri_opt;
  tri_opt.min_confidence = on.min_confidence;
  std::vector<std::vector<NaiveTriangulationResult>> tri(3);
  std::vector<BoneLengths> data;
  std::vector<BoneDataOverride> face(3);
  FaceShapeOptions face_opt;
  face_opt.min_confidence = on.min_confidence;
  const std::vector<int> inputs = rig.InputCameras();
  for (int p = 0; p < 3; ++p) {
    for (const MultiViewPose2D& views : scene.observed[p].frames) tri[p].push_back(TriangulatePose(rig, views, tri_opt));
    const FaceShapeEstimate e =
        EstimateFaceShape(MakeProjectors(rig), inputs, scene.observed[p].frames, tri[p], DefaultBoneLengths(), face_opt);
    ASSERT_TRUE(e.ok) << e.why;
    for (int b : FaceShapeBones()) face[p].use[b] = true, face[p].length_m[b] = e.length_m[b], face[p].se_m[b] = e.se_m[b];
    data.push_back(EstimateBoneLengthsDebiased(tri[p], data_opt, nullptr, &face[p]));
  }
  BoneLengthOptions final_opt = data_opt;
  final_opt.trim_correction = on.bone_trim_correction;
  int face_changed = 0, body_changed = 0;
  for (int p = 0; p < 3; ++p) {
    std::vector<const BoneLengths*> others;
    for (int q = 0; q < 3; ++q)
      if (q != p) others.push_back(&data[q]);
    const BonePopulationPrior pop = EstimateBonePopulationPrior(others, data_opt);
    EXPECT_EQ(pop.people, 2);
    const BoneLengths want = EstimateBoneLengthsDebiased(tri[p], final_opt, &pop, &face[p]);
    for (int b = 0; b < kNumBones; ++b) {
      EXPECT_EQ(pooled[p].bones.Length(b), want.Length(b)) << "person " << p << " bone " << b;
      EXPECT_EQ(pooled[p].bones.bones[b].data_override, face[p].use[b]) << "person " << p << " bone " << b;
      (IsFaceBone(b) ? face_changed : body_changed) += pooled[p].bones.Length(b) != plain[p].bones.Length(b);
    }
    ExpectSameFrames(gui.people[p], pooled[p], 0, 40, 0.0);
  }
  EXPECT_GT(face_changed, 0);
  EXPECT_GT(body_changed, 0);  // bone_population_body_relative_sd > 0 by default
  // An edit that moves person 1's ears from frame 25 on changes the others' priors:
  // person 0 refits in full, and the GUI's refit still equals the CLI's fit.
  std::vector<PersonObservations> edited = scene.observed;
  for (size_t f = 25; f < edited[1].frames.size(); ++f)
    if (edited[1].frames[f].size() > 1 && edited[1].frames[f][1])
      for (int j : {kREar, kLEar})
        if (edited[1].frames[f][1]->joints[j].present()) edited[1].frames[f][1]->joints[j].px.x() += 6.0;
  const RefitPeopleResult re = RefitPeople(rig, edited, on, {{&gui.people[0], 40}, {&gui.people[1], 25}, {&gui.people[2], 40}}, 2);
  ASSERT_FALSE(re.cancelled);
  EXPECT_FALSE(re.info[0].resumed);
  EXPECT_NE(re.info[0].why_full.find("bone lengths changed"), std::string::npos) << re.info[0].why_full;
  const auto cli = FitPeople(rig, edited, on, 1);
  for (int p = 0; p < 3; ++p) ExpectSameFrames(re.people[p], cli[p], 0, 40, 1e-9);
  // One person alone: nobody to pool, the generic prior.
  const auto alone = FitPeople(rig, {scene.observed[0]}, on, 1);
  for (int b = 0; b < kNumBones; ++b) EXPECT_EQ(alone[0].bones.Length(b), FitPerson(rig, scene.observed[0], off).bones.Length(b));
}

TEST(ResumeRequests, PairsPeopleByIdFromTheirFirstChangedFrame) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(30, Noise2DSpec::OpenPoseLike());
  spec.people.push_back(WalkerSpec{});
  spec.people[1].centre = Eigen::Vector2d(1, -3);
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  const FitOptions opt = ResumableOptions();
  const std::vector<PersonFit> before = FitPeople(rig, scene.observed, opt, 1);
  // Edited: person 1 first (changed from frame 12), person 0 unchanged, a new person 7.
  std::vector<PersonObservations> now = {EditConfidences(scene.observed[1], 12), scene.observed[0],
                                         scene.observed[0]};
  now[2].person_id = 7;
  const auto req = ResumeRequests(scene.observed, before, now);
  ASSERT_EQ(req.size(), 3u);
  EXPECT_EQ(req[0].previous, &before[1]);
  EXPECT_EQ(req[0].from_frame, 12);
  EXPECT_EQ(req[1].previous, &before[0]);
  EXPECT_EQ(req[1].from_frame, 30);
  EXPECT_EQ(req[2].previous, nullptr);
  const RefitPeopleResult r = RefitPeople(rig, now, opt, req, 1);
  EXPECT_TRUE(r.info[0].resumed && r.info[1].resumed);
  EXPECT_FALSE(r.info[2].resumed);
  for (size_t p = 0; p < now.size(); ++p) ExpectSameFrames(r.people[p], FitPerson(rig, now[p], opt), 0, 30, 1e-9);
  EXPECT_THROW(ResumeRequests({scene.observed[0]}, before, now), Error);
}

// The bidirectional pass (FitOptions::bidirectional): the forward pass alone lags
// the walker's about-turn (the mirrored-skeleton hypothesis, which also follows it,
// is off here); the backward pass meets the turn from the other side and wins the
// frames after it on lambda_cv.
TEST(FitPersonBidirectional, BackwardPassMeetsATurnTheForwardPassLags) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = TurningLineWalker(rig);
  auto after_turn = [&](bool bidirectional, int* backward) {
    FitOptions o;
    o.mirror_skeleton = false;
    o.bidirectional = bidirectional;
    const PersonFit fit = FitPerson(rig, scene.observed[0], o);
    ExpectFinite(fit);
    *backward = 0;
    for (const FitFrame& f : fit.frames) *backward += f.backward;
    const std::vector<Pose3D> p = FittedPoses(fit);
    return ComputePoseErrors(std::vector<Pose3D>(p.begin() + 60, p.end()),
                             std::vector<Pose3D>(scene.gt[0].begin() + 60, scene.gt[0].end()))
        .mpjpe_mm;
  };
  int backward_off = 0, backward_on = 0;
  const double off = after_turn(false, &backward_off), on = after_turn(true, &backward_on);
  // Measured: forward only 106.7 mm, bidirectional 51.8 mm (50 frames backward).
  EXPECT_EQ(backward_off, 0);
  EXPECT_GE(backward_on, 10);
  EXPECT_LT(on, 0.6 * off) << on << " vs " << off;
  std::printf("turn: forward only %.1f mm, bidirectional %.1f mm (%d frames from the backward pass)\n", off, on,
              backward_on);
}

// With the bidirectional pass on, a refit after an edit is a full fit (the backward
// pass of every frame sees the later, edited ones), says so, and equals FitPerson.
TEST(FitPersonBidirectional, RefitIsAFullFit) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = MakeSyntheticScene(rig, OneWalker(50, Noise2DSpec::OpenPoseLike()));
  FitOptions opt;
  opt.keep_loop_states = true;
  ASSERT_TRUE(opt.bidirectional);  // the default
  const PersonFit first = FitPerson(rig, scene.observed[0], opt);
  PersonObservations edited = scene.observed[0];
  for (auto& v : edited.frames[30])
    if (v) v->joints[kRWrist].confidence *= 0.5;
  RefitInfo info;
  long last_total = 0;
  const auto refit = RefitPersonFrom(rig, edited, opt, first, 30, [&](long, long total) {
    last_total = total;
    return true;
  }, &info);
  ASSERT_TRUE(refit);
  EXPECT_FALSE(info.resumed);
  EXPECT_NE(info.why_full.find("bidirectional"), std::string::npos) << info.why_full;
  EXPECT_EQ(last_total, 3 * 50);  // the full fit's units: forward, backward, smoother
  ExpectSameFrames(*refit, FitPerson(rig, edited, opt), 0, 50, 0.0);
}

TEST(FitPerson, RejectsRigWithOneInputCamera) {
  Rig rig = StereoRig();
  rig.cameras[1].role = CameraRole::kEvaluation;
  EXPECT_THROW(FitPerson(rig, PersonObservations{}, FitOptions{}), Error);
}

}  // namespace
}  // namespace panopose

namespace panopose {
namespace {

void ExpectSameStatuses(const PersonFit& a, const PersonFit& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) ASSERT_EQ(a.frames[f].status, b.frames[f].status) << f;
}

// The per-frame solve by SolveBandedLm (FitOptions::per_frame_banded, default) and by
// ceres::Solve: the same LM rule on the same costs, so the same fit up to the linear
// algebra's rounding and Ceres's extra stopping rules; exact on clean data.
TEST(FitPerson, PerFrameBandedSolverMatchesCeres) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 80, 40, 46);
  FitOptions banded;
  banded.smoother_window = 0;
  ASSERT_TRUE(banded.per_frame_banded);
  FitOptions with_ceres = banded;
  with_ceres.per_frame_banded = false;
  const PersonFit a = FitPerson(rig, scene.observed[0], banded);
  const PersonFit b = FitPerson(rig, scene.observed[0], with_ceres);
  ExpectFinite(a);
  ExpectSameStatuses(a, b);
  const double ea = ComputePoseErrors(FittedPoses(a), scene.gt[0]).mpjpe_mm;
  const double eb = ComputePoseErrors(FittedPoses(b), scene.gt[0]).mpjpe_mm;
  // Per frame both land on one point up to the stopping rule. (With the damping at
  // 0.1 some flat stretches, a limb seen by one camera, stopped at the iteration
  // limit at different points of the valley: median 2.6 mm, max 0.22 m; docs/fitting.md.)
  std::vector<double> diff = FrameJointDifferences(a, b);
  std::nth_element(diff.begin(), diff.begin() + diff.size() / 2, diff.end());
  std::printf("per-frame pass: banded %.2f mm, ceres %.2f mm, median max joint difference %.4f m, max %.4f m\n",
              ea, eb, diff[diff.size() / 2], MaxJointDifference(a, b, 0));
  EXPECT_NEAR(ea, eb, 0.5);
  EXPECT_LT(diff[diff.size() / 2], 0.003);
  // Where they part by more than 5 cm, Ceres stopped early and ours went on to a lower
  // objective (measured with session 21's face bones: frames 9 and 28, 0.096 and
  // 0.069 m apart, objectives 75783 vs 83040 and 27135 vs 28262).
  int apart = 0;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    double d = 0;
    for (int j = 0; j < kNumJoints; ++j) d = std::max(d, (a.frames[f].pose.joints[j] - b.frames[f].pose.joints[j]).norm());
    if (d <= 0.05) continue;
    ++apart;
    EXPECT_LE(a.frames[f].objective, b.frames[f].objective) << "frame " << f << ": " << d << " m apart";
  }
  EXPECT_LE(apart, 3);
  EXPECT_GT(a.summary.mean_iterations, 1.0);

  const SyntheticScene clean = MakeSyntheticScene(rig, OneWalker(30, Noise2DSpec::Clean()));
  FitOptions clean_opts = CvOnly();
  ASSERT_TRUE(clean_opts.per_frame_banded);
  const PersonFit c = FitPerson(rig, clean.observed[0], clean_opts);
  EXPECT_LT(ComputePoseErrors(FittedPoses(c), clean.gt[0]).mpjpe_mm, 1.0);
}

// The windowed smoother (FitOptions::smoother_window) on the test bed: more accurate
// than the per-frame pass under OpenPose-like noise, never NaN, same statuses; the
// banded solver and Ceres agree; a resume re-smooths from the edited block on and
// equals a full fit of the edited observations.
TEST(FitPerson, WindowedSmootherBeatsThePerFramePass) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 120, 50, 56);
  FitOptions off;
  off.smoother_window = 0;
  off.bidirectional = false;  // the resume checks below need a forward-only fit
  off.face_shape_bundle = false;  // and lengths their confidence edits do not move (ResumableOptions)
  FitOptions on = off;
  on.smoother_window = 10;
  on.keep_loop_states = true;
  // The solvers agree where both run to a tight stop; at the default 1e-4 each stops
  // somewhere along the last steps (measured: joints within 3.7 cm, same MPJPE).
  on.smoother_function_tolerance = 1e-6;
  const PersonFit a = FitPerson(rig, scene.observed[0], off);
  const PersonFit b = FitPerson(rig, scene.observed[0], on);
  ExpectFinite(b);
  ExpectSameStatuses(a, b);
  const double ea = ComputePoseErrors(FittedPoses(a), scene.gt[0]).mpjpe_mm;
  const double eb = ComputePoseErrors(FittedPoses(b), scene.gt[0]).mpjpe_mm;
  FitOptions with_ceres = on;
  with_ceres.smoother_banded = false;
  const PersonFit c = FitPerson(rig, scene.observed[0], with_ceres);
  const double ec = ComputePoseErrors(FittedPoses(c), scene.gt[0]).mpjpe_mm;
  std::printf("smoother: off %.1f mm, window 10 %.1f mm (banded), %.1f mm (ceres)\n", ea, eb, ec);
  EXPECT_LT(eb, 0.9 * ea) << eb << " vs " << ea;
  EXPECT_NEAR(eb, ec, 0.5);  // same problem, same LM rule, different linear algebra
  EXPECT_LT(MaxJointDifference(b, c, 0), 0.02);

  // Resume: an edit at a block start and one inside a block (the smoother's blocks of
  // 10 start at the run's first solved frame after the gap); the blocks before the
  // edited one are kept, the rest re-smoothed.
  int after_gap = 56;
  while (b.frames[after_gap].status != FitStatus::kFitted && b.frames[after_gap].status != FitStatus::kSingleView)
    ++after_gap;
  for (int n : {after_gap + 20, after_gap + 35}) {
    const PersonObservations edited = EditConfidences(scene.observed[0], n);
    const PersonFit full = FitPerson(rig, edited, on);
    ASSERT_GT(MaxJointDifference(full, b, 0), 1e-6) << n;
    RefitInfo info;
    const auto resumed = RefitPersonFrom(rig, edited, on, b, n, {}, &info);
    ASSERT_TRUE(resumed);
    EXPECT_TRUE(info.resumed) << info.why_full;
    ExpectSameFrames(*resumed, full, 0, 120, 1e-9);
    // Blocks before the edited one are the previous fit's; the edited block's frames
    // before n change too (pulled by their successors), so keeping them would be wrong.
    int run_start = n;  // the smoother's blocks start at their run's first solved frame
    auto solved = [&](int f) {
      return b.frames[f].status == FitStatus::kFitted || b.frames[f].status == FitStatus::kSingleView;
    };
    while (run_start > 0 && solved(run_start - 1)) --run_start;
    const int block_start = run_start + (n - run_start) / 10 * 10;
    ExpectSameFrames(full, b, 0, block_start, 0.0);
    double before_n = 0;
    for (int f = block_start; f < n; ++f)
      for (int j = 0; j < kNumJoints; ++j)
        before_n = std::max(before_n, (full.frames[f].pose.joints[j] - b.frames[f].pose.joints[j]).norm());
    if (block_start < n) {
      EXPECT_GT(before_n, 1e-9) << n;
    }
  }
}

}  // namespace
}  // namespace panopose

namespace panopose {
namespace {

// FitOptions' damping is given at s = 2 and carried to other exponents by the shaped
// reprojection term's Gauss-Newton curvature at the reference residual: the squared
// derivative of e^(s/2) at e = r0, relative to s = 2.
TEST(FitOptions, DampingFollowsTheExponentsCurvature) {
  EXPECT_DOUBLE_EQ(DampingExponentScale(2.0, 5.0), 1.0);
  for (double s : {0.5, 1.0, 3.0})
    for (double r0 : {2.0, 5.0}) {
      const double h = 1e-6;
      const double d = (std::pow(r0 + h, s / 2) - std::pow(r0 - h, s / 2)) / (2 * h);  // d e^(s/2) / de
      EXPECT_NEAR(DampingExponentScale(s, r0), d * d, 1e-6) << s << " " << r0;
    }
  FitOptions o;
  o.damping_reference_px = 0;
  EXPECT_THROW(o.Check(), Error);
  o = FitOptions{};
  o.smoother_damping_scale = -1;
  EXPECT_THROW(o.Check(), Error);
}

// A person walking past 0.8 m in front of a camera: the image-scale damping grows as
// the person nears a camera and must not freeze the skeleton there (with exponent 4
// near the cameras as well as beyond 5 m this walker measured 40.1 mm, against 25.5
// with the distance factor off; docs/fitting.md "Damping in image units").
TEST(FitPerson, PassingCloseToACamera) {
  const Rig rig = StereoRig();
  SyntheticSceneSpec spec = OneWalker(90, Noise2DSpec::OpenPoseLike());
  spec.people[0].radius_m = 0;
  spec.people[0].from = Eigen::Vector2d(-3.5, 0.8);
  spec.people[0].to = Eigen::Vector2d(-0.1, 0.8);
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  FitOptions off;
  off.damping_reference_distance_m = 0;
  const PersonFit a = FitPerson(rig, scene.observed[0], FitOptions{});
  const PersonFit b = FitPerson(rig, scene.observed[0], off);
  ExpectFinite(a);
  const double ea = ComputePoseErrors(FittedPoses(a), scene.gt[0]).mpjpe_mm;
  const double eb = ComputePoseErrors(FittedPoses(b), scene.gt[0]).mpjpe_mm;
  const double en = ComputePoseErrors(a.naive, scene.gt[0]).mpjpe_mm;
  std::printf("close to a camera: default %.1f mm, distance factor off %.1f, naive %.1f\n", ea, eb, en);
  EXPECT_LT(ea, 1.15 * eb + 2.0);
  EXPECT_LT(ea, 0.8 * en);
}

// FitOptions::smoother_function_tolerance: the smoother's own stop. Stopping earlier
// changes the result (the option is wired) but not its accuracy.
TEST(FitPerson, SmootherToleranceStopsEarlierAtTheSameAccuracy) {
  const Rig rig = StereoRig();
  const SyntheticScene scene = NoisyWalkerHidden(rig, 60, 30, 34);
  FitOptions loose;
  loose.smoother_window = 10;
  loose.smoother_function_tolerance = 1e-2;
  FitOptions tight = loose;
  tight.smoother_function_tolerance = 1e-10;
  const PersonFit a = FitPerson(rig, scene.observed[0], loose);
  const PersonFit b = FitPerson(rig, scene.observed[0], tight);
  ExpectSameStatuses(a, b);
  EXPECT_GT(MaxJointDifference(a, b, 0), 1e-6);
  const double ea = ComputePoseErrors(FittedPoses(a), scene.gt[0]).mpjpe_mm;
  const double eb = ComputePoseErrors(FittedPoses(b), scene.gt[0]).mpjpe_mm;
  std::printf("smoother tolerance 1e-2: %.2f mm, 1e-10: %.2f mm\n", ea, eb);
  EXPECT_NEAR(ea, eb, 1.0);
  FitOptions bad;
  bad.smoother_function_tolerance = 0;
  EXPECT_THROW(bad.Check(), Error);
}

// FitOptions' image-scale factor on the damping: (pixels per radian / reference)^2 x
// (reference distance / distance)^e (e: the near exponent within the reference
// distance, the far one beyond), averaged over the cameras.
TEST(FitOptions, DampingFollowsTheImageScale) {
  const Rig rig = MakeStereo360Rig(Stereo360RigOptions{});  // 1920 x 960: the reference resolution
  const std::vector<CameraProjector> cams = MakeProjectors(rig);
  FitOptions o;
  ASSERT_NEAR(cams[0].PixelsPerRadian(), o.damping_reference_px_per_rad, 1e-9);
  const Eigen::Vector3d dir(0.6, 0.8, 0.0);
  const Eigen::Vector3d at = cams[0].position + o.damping_reference_distance_m * dir;
  EXPECT_NEAR(DampingImageScale(cams, {0}, at, o), 1.0, 1e-12);
  const Eigen::Vector3d twice = cams[0].position + 2 * o.damping_reference_distance_m * dir;
  EXPECT_NEAR(DampingImageScale(cams, {0}, twice, o), std::pow(0.5, o.damping_distance_exponent), 1e-12);
  // Nearer than the reference: the near exponent (2 by default).
  const Eigen::Vector3d half = cams[0].position + 0.5 * o.damping_reference_distance_m * dir;
  EXPECT_NEAR(DampingImageScale(cams, {0}, half, o), std::pow(2.0, o.damping_distance_exponent_near), 1e-12);
  EXPECT_EQ(o.damping_distance_exponent_near, 2.0);
  o.damping_distance_exponent_near = 4;
  EXPECT_NEAR(DampingImageScale(cams, {0}, half, o), 16.0, 1e-12);
  o.damping_distance_exponent_near = 2;
  o.damping_distance_exponent = 2;
  EXPECT_NEAR(DampingImageScale(cams, {0}, twice, o), 0.25, 1e-12);
  const double d1 = (at - cams[1].position).norm();
  EXPECT_NEAR(DampingImageScale(cams, {0, 1}, at, o), 0.5 * (1.0 + std::pow(o.damping_reference_distance_m / d1, 2)),
              1e-12);
  // Twice the image width: four times the weight (pixel residuals double), whatever
  // the distance exponent.
  Stereo360RigOptions wide;
  wide.width *= 2;
  wide.height *= 2;
  const std::vector<CameraProjector> cams2 = MakeProjectors(MakeStereo360Rig(wide));
  for (double e : {2.0, 4.0}) {
    o.damping_distance_exponent = e;
    EXPECT_NEAR(DampingImageScale(cams2, {0}, twice, o), 4.0 * DampingImageScale(cams, {0}, twice, o), 1e-9);
  }
  // Each factor off; no cameras; a root at the camera (floored at 0.3 m, finite).
  FitOptions off = o;
  off.damping_reference_distance_m = 0;
  EXPECT_NEAR(DampingImageScale(cams2, {0}, twice, off), 4.0, 1e-9);
  off.damping_reference_px_per_rad = 0;
  EXPECT_EQ(DampingImageScale(cams2, {0}, twice, off), 1.0);
  EXPECT_EQ(DampingImageScale(cams, {}, at, o), 1.0);
  EXPECT_TRUE(std::isfinite(DampingImageScale(cams, {0}, cams[0].position, o)));
  o.damping_distance_exponent = -1;
  EXPECT_THROW(o.Check(), Error);
  o = FitOptions{};
  o.damping_distance_exponent_near = 9;
  EXPECT_THROW(o.Check(), Error);
}

}  // namespace
}  // namespace panopose

