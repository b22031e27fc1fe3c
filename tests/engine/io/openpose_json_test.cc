#include "engine/io/openpose_json.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace panopose {
namespace {

TEST(OpenPoseJson, FileNameLikeOpenPose) {
  EXPECT_EQ(OpenPoseFileName("cam_a", 123), "cam_a_000000000123_keypoints.json");
}

TEST(OpenPoseJson, WritesValidVersion13Files) {
  test::TempDir dir;
  OpenPosePerson p;
  p.body[kNose] = {10.25, 20.5, 0.9};
  p.body[kLAnkle] = {1919.4, 959.0, 0.3};
  const auto file = dir / OpenPoseFileName("cam_b", 7);
  WriteOpenPoseFrame(file, {p, OpenPosePerson{}});
  const Json j = ReadJsonFile(file);
  EXPECT_DOUBLE_EQ(j["version"].get<double>(), 1.3);
  ASSERT_EQ(j["people"].size(), 2u);
  ASSERT_EQ(j["people"][0]["pose_keypoints_2d"].size(), 54u);
  EXPECT_DOUBLE_EQ(j["people"][0]["pose_keypoints_2d"][0].get<double>(), 10.25);
  EXPECT_DOUBLE_EQ(j["people"][1]["pose_keypoints_2d"][5].get<double>(), 0.0);
  const auto back = ReadOpenPoseFrame(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].body[kLAnkle].x, 1919.4);
  EXPECT_DOUBLE_EQ(back[0].body[kLAnkle].confidence, 0.3);
}

}  // namespace
}  // namespace panopose
