#include "engine/synth/motion.h"

#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/synth/body.h"

namespace panopose::synth {
namespace {

SceneSpec OneWalker(const std::string& kind) {
  SceneSpec s;
  s.frames = 240;
  PersonSpec p;
  p.height_m = 1.8;
  p.motion.kind = kind;
  p.motion.from = {-3, 3};
  p.motion.to = {3, 3};
  s.people.push_back(p);
  return s;
}

TEST(Motion, ProceduralBoneLengthsAreConstantAndPlausible) {
  for (const char* kind : {"line", "figure8", "random_walk", "stand"}) {
    const SceneSpec s = OneWalker(kind);
    const auto poses = ComputeSceneMotion(s);
    for (const Bone& b : kBones) {
      const double l0 = (poses[0][0].joints[b.child] - poses[0][0].joints[b.parent]).norm();
      for (int f = 1; f < s.frames; f += 7) {
        const double l = (poses[f][0].joints[b.child] - poses[f][0].joints[b.parent]).norm();
        EXPECT_NEAR(l, l0, 1e-3 + 0.01 * l0) << kind << " bone " << JointName(b.child);
      }
    }
    const auto& j = poses[0][0].joints;
    EXPECT_NEAR((j[kRHip] - j[kRKnee]).norm(), 0.245 * 1.8, 1e-9);
    EXPECT_NEAR((j[kLShoulder] - j[kRShoulder]).norm(), 0.21 * 1.8, 0.02);
  }
}

TEST(Motion, FeetStayOnTheFloorAndTheHeadNearTheHeight) {
  const SceneSpec s = OneWalker("line");
  const auto poses = ComputeSceneMotion(s);
  for (int f = 0; f < s.frames; ++f) {
    const BodyPose& p = poses[f][0];
    const double lowest = std::min(p.joints[kRAnkle].z(), p.joints[kLAnkle].z());
    EXPECT_NEAR(lowest, 0.039 * 1.8, 0.01) << f;  // the stance ankle
    // Crown 2 cm below stature when standing, the pelvis bobs about 5 cm.
    EXPECT_NEAR(p.head_centre.z() + HeadSemiAxes(MakeBodyShape(s.people[0])).z(), 1.8, 0.08) << f;
  }
}

TEST(Motion, TheStanceFootDoesNotSlide) {
  const SceneSpec s = OneWalker("line");  // 1.2 m/s: 4 cm per frame
  const auto poses = ComputeSceneMotion(s);
  int checked = 0;
  for (int f = 0; f + 1 < 60; ++f) {  // the first straight 3 m
    for (int ankle : {kRAnkle, kLAnkle}) {
      const int other = ankle == kRAnkle ? kLAnkle : kRAnkle;
      const auto& a = poses[f][0].joints;
      const auto& b = poses[f + 1][0].joints;
      const bool stance = a[ankle].z() < a[other].z() - 0.01 && b[ankle].z() < b[other].z() - 0.01;
      if (!stance) continue;
      EXPECT_LT((b[ankle] - a[ankle]).head<2>().norm(), 0.012) << "frame " << f;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Motion, WalkersFaceWhereTheyGo) {
  const SceneSpec s = OneWalker("figure8");
  const auto poses = ComputeSceneMotion(s);
  for (int f = 1; f + 1 < s.frames; f += 3) {
    Eigen::Vector3d v = poses[f + 1][0].pelvis - poses[f - 1][0].pelvis;
    v.z() = 0;
    ASSERT_GT(v.norm(), 0.02);
    EXPECT_GT(v.normalized().dot(poses[f][0].body_forward), 0.9) << f;
    // The nose is in front of the neck.
    const Eigen::Vector3d n = poses[f][0].joints[kNose] - poses[f][0].joints[kNeck];
    EXPECT_GT(n.dot(poses[f][0].body_forward), 0.0);
  }
  // Speed matches the spec (1.2 m/s).
  const double d = (poses[31][0].pelvis - poses[1][0].pelvis).head<2>().norm();
  EXPECT_NEAR(d, 1.2, 0.25);
}

TEST(Motion, RightJointsAreOnTheRight) {
  const BodyPose p = ProceduralPose(MakeBodyShape(PersonSpec{}), {0, 0}, 0.0, 0.3, 1.0);
  // Facing +X: the person's right is -Y.
  EXPECT_LT(p.joints[kRShoulder].y(), p.joints[kLShoulder].y());
  EXPECT_LT(p.joints[kRHip].y(), p.joints[kLHip].y());
  EXPECT_LT(p.joints[kREye].y(), p.joints[kLEye].y());
  EXPECT_LT(p.joints[kREar].y(), p.joints[kLEar].y());
}

}  // namespace
}  // namespace panopose::synth
