// The CMU clips in ../shared/data/mocap: import, frame counts, bone lengths in metres.
#include <cstdio>

#include <gtest/gtest.h>

#include "engine/io/bvh.h"
#include "engine/synth/body.h"
#include "engine/synth/bvh_motion.h"
#include "tests/test_util.h"

namespace panopose::synth {
namespace {

TEST(BvhCmu, ReadsAllThreeClips) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  const std::pair<const char*, int> clips[] = {{"131_01.bvh", 994}, {"131_02.bvh", 1247}, {"131_03.bvh", 1102}};
  for (const auto& [name, frames] : clips) {
    const BvhClip clip = LoadBvh(data / "mocap" / name);
    EXPECT_EQ(clip.frame_count, frames) << name;
    EXPECT_NEAR(clip.frame_time_s, 1.0 / 120.0, 1e-5) << name;
    int with_channels = 0;
    for (const BvhJoint& j : clip.joints) with_channels += !j.end_site;
    EXPECT_EQ(with_channels, 31) << name;
    EXPECT_EQ(clip.motion.size(), static_cast<size_t>(frames) * clip.channel_count);
  }
}

TEST(BvhCmu, BoneLengthsAreConstantAndPlausibleInMetres) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  struct Range {
    int parent, child;
    double lo, hi;  // metres
    bool rigid;     // a CMU bone (neck-hip spans the flexing spine)
  };
  const Range ranges[] = {
      {kRShoulder, kRElbow, 0.2, 0.36, true},  {kRElbow, kRWrist, 0.15, 0.32, true},
      {kLShoulder, kLElbow, 0.2, 0.36, true},  {kLElbow, kLWrist, 0.15, 0.32, true},
      {kRHip, kRKnee, 0.33, 0.52, true},       {kRKnee, kRAnkle, 0.33, 0.52, true},
      {kLHip, kLKnee, 0.33, 0.52, true},       {kLKnee, kLAnkle, 0.33, 0.52, true},
      {kNeck, kRShoulder, 0.12, 0.25, false},  {kNeck, kRHip, 0.4, 0.65, false}};
  for (const char* name : {"131_01.bvh", "131_02.bvh", "131_03.bvh"}) {
    const BvhClip clip = LoadBvh(data / "mocap" / name);
    const auto poses = CmuClipToPoses(clip, 0.0254 / 0.45, MakeBodyShape(PersonSpec{}));
    ASSERT_EQ(static_cast<int>(poses.size()), clip.frame_count);
    for (const Range& r : ranges) {
      const double l0 = (poses[0].joints[r.child] - poses[0].joints[r.parent]).norm();
      std::printf("%s %s-%s %.4f m\n", name, JointName(r.parent), JointName(r.child), l0);
      EXPECT_GT(l0, r.lo) << name << " " << JointName(r.parent) << "-" << JointName(r.child);
      EXPECT_LT(l0, r.hi) << name << " " << JointName(r.parent) << "-" << JointName(r.child);
      for (size_t f = 0; r.rigid && f < poses.size(); f += 50) {
        const double l = (poses[f].joints[r.child] - poses[f].joints[r.parent]).norm();
        EXPECT_NEAR(l, l0, 1e-6) << name << " frame " << f;  // rigid bones
      }
    }
    // Z up, feet on the floor, head about a standing height above it.
    double min_ankle = 1e9, max_nose = -1e9;
    for (const BodyPose& p : poses) {
      min_ankle = std::min({min_ankle, p.joints[kRAnkle].z(), p.joints[kLAnkle].z()});
      max_nose = std::max(max_nose, p.joints[kNose].z());
      // The subject looks down for long stretches (head pitched 60-75 deg in the
      // data), so only require the face to stay on the head, above the pelvis.
      EXPECT_LT((p.joints[kNose] - p.joints[kNeck]).norm(), 0.3) << name;
      EXPECT_GT(p.joints[kNose].z(), p.pelvis.z() + 0.2) << name;
    }
    EXPECT_GT(poses.front().joints[kNose].z(), poses.front().joints[kNeck].z()) << name;  // starts upright
    EXPECT_GT(min_ankle, 0.02) << name;
    EXPECT_LT(min_ankle, 0.2) << name;
    EXPECT_GT(max_nose, 1.35) << name;
    EXPECT_LT(max_nose, 1.95) << name;
    // The nose points the way the body faces.
    const BodyPose& p = poses[poses.size() / 2];
    EXPECT_GT((p.joints[kNose] - p.head_centre).dot(p.body_forward), 0.0) << name;
    // Right is on the right: (left - right) x up points forward.
    const Eigen::Vector3d across = p.joints[kLHip] - p.joints[kRHip];
    EXPECT_GT(across.cross(Eigen::Vector3d::UnitZ()).dot(p.body_forward), 0.0) << name;
  }
}

}  // namespace
}  // namespace panopose::synth
