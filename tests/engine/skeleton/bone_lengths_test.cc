#include "engine/skeleton/bone_lengths.h"

#include <gtest/gtest.h>

#include "engine/camera/rig.h"
#include "engine/skeleton/kinematics.h"
#include "engine/skeleton/naive_triangulation.h"

namespace panopose {
namespace {

TEST(TrimmedMean, HandComputed) {
  // Section 3.3: drop floor(n * 0.1) at each end. n = 10 drops 1 and 100.
  EXPECT_DOUBLE_EQ(TrimmedMean({100, 2, 3, 4, 5, 6, 7, 8, 9, 1}, 0.1), 5.5);
  EXPECT_DOUBLE_EQ(TrimmedMean({1, 2, 3, 4, 100}, 0.2), 3.0);
  // n = 5 with 0.1: nothing dropped.
  EXPECT_DOUBLE_EQ(TrimmedMean({1, 2, 3, 4, 100}, 0.1), 22.0);
  EXPECT_DOUBLE_EQ(TrimmedMean({}, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(TrimmedMean({7}, 0.4), 7.0);
}

Pose3D PoseWithLengths(const std::array<double, kNumBones>& l, double scale_noise, int f) {
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
  SkeletonState s = StateFromDirections(Eigen::Vector3d(0, 3, 1.4), Eigen::Matrix3d::Identity(), dirs);
  auto ll = l;
  for (auto& x : ll) x *= 1.0 + scale_noise * ((f % 7) - 3) / 3.0;
  return StatePose(s, ll);
}

TEST(EstimateBoneLengths, TrimmedMeanRejectsOutliersAndReportsSpread) {
  const auto gt = DefaultBoneLengths(1.8);
  std::vector<Pose3D> frames;
  for (int f = 0; f < 50; ++f) frames.push_back(PoseWithLengths(gt, 0.02, f));
  // Five wild frames (e.g. joints on the baseline between the cameras).
  for (int f = 0; f < 5; ++f) frames.push_back(PoseWithLengths(gt, 0.0, 0)), frames.back().joints[kRWrist] *= 3;
  const BoneLengths bl = EstimateBoneLengths(frames);
  for (int b = 0; b < kNumBones; ++b) {
    EXPECT_TRUE(bl.bones[b].estimated);
    EXPECT_EQ(bl.bones[b].count, 55);
    EXPECT_NEAR(bl.Length(b), gt[b], 0.01 * gt[b]) << "bone " << b;
    EXPECT_GT(bl.bones[b].std_m, 0);
    EXPECT_GT(bl.bones[b].iqr_m, 0);
  }
}

TEST(EstimateBoneLengths, FallsBackToMirrorThenScaledDefault) {
  const auto gt = DefaultBoneLengths(1.6);
  std::vector<Pose3D> frames;
  for (int f = 0; f < 10; ++f) {
    Pose3D p = PoseWithLengths(gt, 0, f);
    p.valid[kRWrist] = false;  // right forearm never seen: mirror
    p.valid[kLEar] = p.valid[kREar] = false;  // ears never seen: scaled default
    frames.push_back(p);
  }
  const BoneLengths bl = EstimateBoneLengths(frames);
  const int rfore = BoneOfJoint(kRWrist), lfore = BoneOfJoint(kLWrist), rear = BoneOfJoint(kREar);
  EXPECT_FALSE(bl.bones[rfore].estimated);
  EXPECT_DOUBLE_EQ(bl.Length(rfore), bl.Length(lfore));
  EXPECT_FALSE(bl.bones[rear].estimated);
  EXPECT_NEAR(bl.Length(rear), gt[rear], 1e-9);  // default scaled by 1.6 / 1.75
}

TEST(EstimateBoneLengths, SymmetricAveragesPairs) {
  auto gt = DefaultBoneLengths(1.75);
  const int r = BoneOfJoint(kRKnee), l = BoneOfJoint(kLKnee);
  gt[r] = 0.40, gt[l] = 0.44;
  std::vector<Pose3D> frames(5, PoseWithLengths(gt, 0, 0));
  BoneLengthOptions o;
  o.symmetric = true;
  const BoneLengths bl = EstimateBoneLengths(frames, o);
  EXPECT_NEAR(bl.Length(r), 0.42, 1e-9);
  EXPECT_NEAR(bl.Length(l), 0.42, 1e-9);
}

TEST(TriangulatePose, NeedsTwoConfidentInputViews) {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6, 1.4);
  const Rig rig = MakeStereo360Rig(ro);
  const Eigen::Vector3d p(0.3, 3, 1.2);
  MultiViewPose2D views(rig.cameras.size());
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    Pose2D pose;
    pose.joints[kNeck] = {*rig.cameras[c].ProjectWorld(p), 1.0};
    pose.joints[kNose] = {*rig.cameras[c].ProjectWorld(p), c == 0 ? 0.05 : 1.0};  // low in cam 0
    views[c] = pose;
  }
  const auto r = TriangulatePose(rig, views);
  EXPECT_TRUE(r.pose.valid[kNeck]);
  EXPECT_NEAR((r.pose.joints[kNeck] - p).norm(), 0, 1e-6);
  EXPECT_EQ(r.num_views[kNeck], 2);  // the evaluation camera is not used
  EXPECT_FALSE(r.pose.valid[kNose]);
  EXPECT_EQ(r.num_views[kNose], 1);
  EXPECT_FALSE(r.pose.valid[kRWrist]);
}

TEST(Kinematics, TemplatedForwardKinematicsMatchesApplyIncrement) {
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = RestDirection(b);
  const SkeletonState base =
      StateFromDirections(Eigen::Vector3d(1, 2, 1.5), Eigen::Matrix3d::Identity(), dirs);
  const auto lengths = DefaultBoneLengths();
  const Pose3D p0 = StatePose(base, lengths);
  for (int b = 0; b < kNumBones; ++b)
    EXPECT_NEAR((p0.joints[kBones[b].child] - p0.joints[kBones[b].parent]).normalized().dot(dirs[b]), 1,
                1e-12);
  std::array<double, kNumPoseParams> x;
  for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.05 * std::sin(1.7 * i + 0.3);
  std::array<std::array<double, 3>, kNumJoints> fk;
  ForwardKinematics(base.root, base.root_rotation, LocalRotations(base), lengths.data(), x.data(), &fk);
  const Pose3D p1 = StatePose(ApplyIncrement(base, x.data()), lengths);
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_NEAR((p1.joints[j] - Eigen::Vector3d(fk[j][0], fk[j][1], fk[j][2])).norm(), 0, 1e-12);
  for (int b = 0; b < kNumBones; ++b)  // bone lengths are fixed
    EXPECT_NEAR((p1.joints[kBones[b].child] - p1.joints[kBones[b].parent]).norm(), lengths[b], 1e-12);
}

}  // namespace
}  // namespace panopose
