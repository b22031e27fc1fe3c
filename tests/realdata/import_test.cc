// The importers on real files from ../shared/data (skipped when absent).
#include <gtest/gtest.h>

#include "engine/io/coco_rle.h"
#include "engine/io/import_coco.h"
#include "engine/io/import_openpose.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

TEST(RealImportOpenPose, Body25WithHandsAndFaceVersion12) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  OpenPoseBodyModel m;
  const auto poses = ImportOpenPoseFile(data / "openpose/im1010_openpose.json", {}, &m);
  EXPECT_EQ(m, OpenPoseBodyModel::kBody25);
  ASSERT_EQ(poses.size(), 1u);
  const Pose2D& p = poses[0];
  EXPECT_NEAR(p.joints[kNeck].px.x(), 78.5691, 1e-6);
  EXPECT_NEAR(p.joints[kRHip].px.x(), 71.5884, 1e-6);  // BODY_25 index 9, after MidHip
  EXPECT_NEAR(p.joints[kLEar].px.y(), 42.636, 1e-6);
  // (0, 0, 0) entries are missing joints, not joints at the origin.
  for (int j : {kRElbow, kRWrist, kREar}) EXPECT_FALSE(p.joints[j].present()) << JointName(j);
  EXPECT_EQ(p.NumPresent(), 15);
}

TEST(RealImportOpenPose, Coco18Version13) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  OpenPoseBodyModel m;
  const auto poses = ImportOpenPoseFile(
      data / "openpose/fashionMENDenimid0000056501_7additional_keypoints.json", {}, &m);
  EXPECT_EQ(m, OpenPoseBodyModel::kCoco18);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].NumPresent(), 18);
  EXPECT_NEAR(poses[0].joints[kNose].px.x(), 134.597, 1e-6);
  EXPECT_NEAR(poses[0].joints[kLEar].px.y(), 24.8442, 1e-6);
}

TEST(RealImportOpenPose, Pose2SimBody25BSequences) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "openpose/pose2sim-two-participants";
  int negative = 0, zero_conf = 0, origin = 0;
  for (const char* cam : {"cam01", "cam02", "cam03", "cam04"}) {
    const auto seq = ListOpenPoseSequence(dir / (std::string(cam) + "_json"));
    ASSERT_EQ(seq.files.size(), 100u) << cam;
    EXPECT_EQ(seq.frame_numbers.front(), 0);
    EXPECT_EQ(seq.frame_numbers.back(), 99);
    OpenPoseBodyModel m;
    ImportOpenPoseFile(seq.files[0], {}, &m);
    EXPECT_EQ(m, OpenPoseBodyModel::kBody25B) << cam;
    const CameraDetections d = ImportOpenPose(dir / (std::string(cam) + "_json"), cam, {});
    ASSERT_EQ(d.frames.size(), 100u);
    for (const auto& f : d.frames) {
      EXPECT_GE(f.poses.size(), 1u);
      for (const auto& p : f.poses) {
        for (const auto& k : p.joints) {
          if (!k.present()) {
            ++zero_conf;
            EXPECT_EQ(k.px, Eigen::Vector2d::Zero());
            continue;
          }
          negative += k.px.x() < -0.5 || k.px.y() < -0.5;
          origin += k.px == Eigen::Vector2d::Zero();
          EXPECT_GT(k.confidence, 0.0);
        }
      }
    }
  }
  EXPECT_EQ(negative, 0) << "keypoints outside the image must be missing";
  EXPECT_EQ(origin, 0);
  EXPECT_GT(zero_conf, 0);
  // cam01 frame 0 has a person with a negative-x left shoulder: missing, and so is
  // the neck computed from it.
  const auto first = ImportOpenPoseFile(dir / "cam01_json/cam01.0000.json", {});
  ASSERT_GE(first.size(), 1u);
  EXPECT_FALSE(first[0].joints[kLShoulder].present());
  EXPECT_FALSE(first[0].joints[kNeck].present());
  EXPECT_TRUE(first[0].joints[kRShoulder].present());
}

// The shoulder span (BoneLengthOptions::shoulder_span) rests on the detector's neck
// being the shoulders' midpoint. Real OpenPose output, both body models with a neck:
// the neck is 1.0 % (COCO-18) and 1.5 % (BODY_25) of the span from the midpoint.
TEST(RealImportOpenPose, TheNeckIsTheShouldersMidpoint) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  for (const char* f : {"openpose/im1010_openpose.json", "openpose/fashionMENDenimid0000056501_7additional_keypoints.json"}) {
    const auto poses = ImportOpenPoseFile(data / f, {});
    ASSERT_EQ(poses.size(), 1u) << f;
    const Pose2D& p = poses[0];
    ASSERT_TRUE(p.joints[kNeck].present() && p.joints[kRShoulder].present() && p.joints[kLShoulder].present()) << f;
    const Eigen::Vector2d mid = 0.5 * (p.joints[kRShoulder].px + p.joints[kLShoulder].px);
    const double span = (p.joints[kRShoulder].px - p.joints[kLShoulder].px).norm();
    EXPECT_LT((p.joints[kNeck].px - mid).norm(), 0.03 * span) << f;
  }
}

TEST(RealImportCoco, FourteenPeopleWithPolygonsAndKeypoints) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  const CocoDataset d = ImportCocoFile(data / "coco/test_coco.json", {});
  ASSERT_EQ(d.images.size(), 4u);
  int segments = 0, with_pose = 0, joints = 0;
  for (const auto& img : d.images) {
    EXPECT_GT(img.width, 0);
    for (const auto& s : img.detections.segments) {
      ++segments;
      EXPECT_GT(s.mask.Area(), 100);
      if (s.pose) {
        ++with_pose;
        joints += s.pose->NumPresent();
      }
    }
  }
  EXPECT_EQ(segments, 14);
  EXPECT_EQ(with_pose, 12);  // two annotations have num_keypoints = 0
  // Sum of num_keypoints in the file (181) plus one neck per person with both shoulders.
  EXPECT_GT(joints, 181);
  // First person of 000000000785.jpg: nose at (367, 81), mask area close to COCO's 27789.
  const CocoImage* im = d.Find(785);
  ASSERT_NE(im, nullptr);
  ASSERT_EQ(im->detections.segments.size(), 1u);
  EXPECT_EQ(im->detections.segments[0].pose->joints[kNose].px, Eigen::Vector2d(367, 81));
  EXPECT_NEAR(im->detections.segments[0].mask.Area(), 27789.0, 27789.0 * 0.02);
}

TEST(RealImportCoco, RleRoundTripOfTheRealMasks) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  const CocoDataset d = ImportCocoFile(data / "coco/test_coco.json", {});
  // Re-encode each polygon mask as a results file with compressed and plain RLE.
  Json compressed = Json::array(), plain = Json::array();
  std::vector<int> areas;
  for (const auto& img : d.images)
    for (const auto& s : img.detections.segments) {
      const CocoRle rle = EncodeRle(s.mask.ToFullImage());
      compressed.push_back({{"image_id", img.id}, {"category_id", 1}, {"score", 1.0}, {"segmentation", RleToJson(rle)}});
      plain.push_back({{"image_id", img.id}, {"category_id", 1}, {"score", 1.0},
                       {"segmentation", {{"size", {rle.height, rle.width}}, {"counts", rle.counts}}}});
      areas.push_back(s.mask.Area());
    }
  for (const Json* j : {&compressed, &plain}) {
    const CocoDataset r = CocoFromJson(JsonCursor(*j, "results.json"), {});
    std::vector<int> got;
    for (const auto& img : r.images)
      for (const auto& s : img.detections.segments) got.push_back(s.mask.Area());
    std::sort(got.begin(), got.end());
    std::vector<int> want = areas;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
  }
}

}  // namespace
}  // namespace panopose
