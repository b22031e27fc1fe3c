#include "engine/skeleton/skeleton_def.h"

#include <set>

#include <gtest/gtest.h>

namespace panopose {
namespace {

TEST(SkeletonDef, OpenPoseOrderAndTree) {
  EXPECT_STREQ(JointName(kNose), "Nose");
  EXPECT_STREQ(JointName(kLEar), "LEar");
  EXPECT_EQ(JointFromName("RWrist"), 4);
  EXPECT_EQ(JointFromName("Tail"), -1);
  // Every joint except the neck has exactly one bone; parents come first.
  std::set<int> seen;
  EXPECT_EQ(kJointTopologicalOrder[0], kNeck);
  for (int j : kJointTopologicalOrder) {
    if (kJointParent[j] >= 0) {
      EXPECT_TRUE(seen.count(kJointParent[j])) << JointName(j);
    }
    seen.insert(j);
  }
  EXPECT_EQ(seen.size(), size_t(kNumJoints));
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kNeck) EXPECT_EQ(BoneOfJoint(j), -1);
    else EXPECT_EQ(kBones[BoneOfJoint(j)].child, j);
    EXPECT_EQ(kJointMirror[kJointMirror[j]], j);
  }
  EXPECT_EQ(kJointMirror[kRWrist], kLWrist);
}

}  // namespace
}  // namespace panopose
