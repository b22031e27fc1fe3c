#include "engine/io/bvh.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace panopose {
namespace {

constexpr const char* kTiny = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Spine
  {
    OFFSET 0 2 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 0 3 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3 0 0 0 0 0 0
0 0 0 0 0 0 90 0 0
)";

TEST(Bvh, ParsesHierarchyAndMotion) {
  const BvhClip clip = ParseBvh(kTiny, "tiny.bvh");
  ASSERT_EQ(clip.joints.size(), 3u);
  EXPECT_EQ(clip.joints[2].name, "Spine_End");
  EXPECT_TRUE(clip.joints[2].end_site);
  EXPECT_EQ(clip.joints[1].parent, 0);
  EXPECT_EQ(clip.channel_count, 9);
  EXPECT_EQ(clip.frame_count, 2);
  EXPECT_DOUBLE_EQ(clip.frame_time_s, 0.5);
  EXPECT_DOUBLE_EQ(clip.DurationSeconds(), 1.0);
}

TEST(Bvh, ForwardKinematics) {
  const BvhClip clip = ParseBvh(kTiny, "tiny.bvh");
  std::vector<Eigen::Vector3d> p;
  clip.ForwardKinematics(0, &p);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(1, 7, 3)));
  // Frame 1: the spine turns 90 degrees about Z, so its end site (0, 3, 0) maps
  // to (-3, 0, 0) relative to the spine joint at (0, 2, 0).
  clip.ForwardKinematics(1, &p);
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_NEAR((p[2] - Eigen::Vector3d(-3, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_THROW(clip.ForwardKinematics(2, &p), Error);
}

TEST(Bvh, ErrorsNameTheSourceAndLine) {
  std::string bad = kTiny;
  bad.replace(bad.find("Frames: 2"), 9, "Frames: 3");
  try {
    ParseBvh(bad, "bad.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.bvh: line"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 of 3 frames"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseBvh("HIERARCHY\nROOT a\n{ OFFSET 0 0 x }", "x.bvh"), Error);
}

}  // namespace
}  // namespace panopose
