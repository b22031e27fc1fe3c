#include "engine/io/import_openpose.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/io/import_keypoints.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

// A BODY_25 person standing upright: neck between the shoulders, mid-hip between
// the hips.
std::vector<double> Body25Person() {
  std::vector<double> v(75, 0.0);
  auto set = [&](int k, double x, double y, double c = 0.9) {
    v[3 * k] = x, v[3 * k + 1] = y, v[3 * k + 2] = c;
  };
  set(0, 100, 20);   // nose
  set(1, 100, 50);   // neck
  set(2, 80, 50);    // r shoulder
  set(3, 75, 80);    // r elbow
  set(4, 72, 110);   // r wrist
  set(5, 120, 50);   // l shoulder
  set(6, 125, 80);
  set(7, 128, 110);
  set(8, 100, 120);  // mid hip
  set(9, 90, 120);   // r hip
  set(10, 90, 160);
  set(11, 90, 200);
  set(12, 110, 120);  // l hip
  set(13, 110, 160);
  set(14, 110, 200);
  set(15, 95, 15);  // r eye
  set(16, 105, 15);
  set(17, 90, 18);  // r ear
  set(18, 110, 18);
  return v;
}

// The same person in BODY_25B order (COCO-17 first, then upper neck, head top, feet).
std::vector<double> Body25BPerson() {
  const std::vector<double> b = Body25Person();
  std::vector<double> v(75, 0.0);
  auto copy = [&](int to, int from) {
    for (int i = 0; i < 3; ++i) v[3 * to + i] = b[3 * from + i];
  };
  const int from[17] = {0, 16, 15, 18, 17, 5, 2, 6, 3, 7, 4, 12, 9, 13, 10, 14, 11};
  for (int k = 0; k < 17; ++k) copy(k, from[k]);
  v[3 * 17] = 100, v[3 * 17 + 1] = 40, v[3 * 17 + 2] = 0.8;  // upper neck
  v[3 * 18] = 100, v[3 * 18 + 1] = 0, v[3 * 18 + 2] = 0.8;   // head top
  return v;
}

Json Doc(const std::vector<std::vector<double>>& people, double version = 1.3) {
  Json j;
  j["version"] = version;
  j["people"] = Json::array();
  for (const auto& p : people) {
    Json person;
    person["person_id"] = {-1};
    person["pose_keypoints_2d"] = p;
    person["face_keypoints_2d"] = Json::array();
    person["hand_left_keypoints_2d"] = std::vector<double>(63, 1.0);
    j["people"].push_back(person);
  }
  return j;
}

std::vector<Pose2D> Parse(const Json& j, OpenPoseImportOptions opt = {},
                          OpenPoseBodyModel* detected = nullptr) {
  return OpenPoseFromJson(JsonCursor(j, "test.json"), opt, detected);
}

TEST(ImportOpenPose, Body25MapsToCoco18AndDropsMidHip) {
  OpenPoseBodyModel m;
  const auto poses = Parse(Doc({Body25Person()}, 1.2), {}, &m);
  EXPECT_EQ(m, OpenPoseBodyModel::kBody25);
  ASSERT_EQ(poses.size(), 1u);
  const Pose2D& p = poses[0];
  EXPECT_EQ(p.joints[kNeck].px, Eigen::Vector2d(100, 50));
  EXPECT_EQ(p.joints[kRHip].px, Eigen::Vector2d(90, 120));
  EXPECT_EQ(p.joints[kLAnkle].px, Eigen::Vector2d(110, 200));
  EXPECT_EQ(p.joints[kREye].px, Eigen::Vector2d(95, 15));
  EXPECT_EQ(p.joints[kLEar].px, Eigen::Vector2d(110, 18));
  EXPECT_EQ(p.NumPresent(), 18);
}

TEST(ImportOpenPose, Body25BIsDetectedAndGivesTheSameSkeleton) {
  OpenPoseBodyModel m;
  const auto a = Parse(Doc({Body25Person()}));
  const auto b = Parse(Doc({Body25BPerson()}), {}, &m);
  EXPECT_EQ(m, OpenPoseBodyModel::kBody25B);
  ASSERT_EQ(b.size(), 1u);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR((a[0].joints[j].px - b[0].joints[j].px).norm(), 0.0, 1e-9) << JointName(j);
    EXPECT_TRUE(b[0].joints[j].present()) << JointName(j);
  }
}

TEST(ImportOpenPose, ExplicitModelOverridesDetection) {
  OpenPoseImportOptions opt;
  opt.model = OpenPoseBodyModel::kBody25B;
  const auto p = Parse(Doc({Body25Person()}), opt);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].joints[kNose].px, Eigen::Vector2d(100, 20));
  EXPECT_EQ(p[0].joints[kLEye].px, Eigen::Vector2d(100, 50));  // BODY_25's neck read as LEye
}

TEST(ImportOpenPose, Coco18AndMissingJoints) {
  std::vector<double> v(54, 0.0);
  for (int k = 0; k < 18; ++k) v[3 * k] = 10 + k, v[3 * k + 1] = 20 + k, v[3 * k + 2] = 0.5;
  v[3 * kRWrist + 2] = 0.0;                              // not detected
  v[3 * kLWrist] = 0, v[3 * kLWrist + 1] = 0, v[3 * kLWrist + 2] = 0;  // OpenPose's (0,0,0)
  v[3 * kRAnkle] = -12.0;                               // outside (negative x)
  v[3 * kLAnkle] = 700.0;                               // outside a 640-wide image
  v[3 * kREar + 2] = 0.05;                              // below min_confidence
  OpenPoseImportOptions opt;
  opt.image_width = 640;
  opt.image_height = 480;
  opt.min_confidence = 0.1;
  OpenPoseBodyModel m;
  const auto p = Parse(Doc({v}), opt, &m);
  EXPECT_EQ(m, OpenPoseBodyModel::kCoco18);
  ASSERT_EQ(p.size(), 1u);
  for (int j : {kRWrist, kLWrist, kRAnkle, kLAnkle, kREar}) {
    EXPECT_FALSE(p[0].joints[j].present()) << JointName(j);
    EXPECT_EQ(p[0].joints[j].px, Eigen::Vector2d::Zero());
  }
  EXPECT_EQ(p[0].NumPresent(), 13);
  EXPECT_EQ(p[0].joints[kNose].px, Eigen::Vector2d(10, 20));
}

TEST(ImportOpenPose, PeopleWithoutBodyAreSkippedAndWrongCountsNameThePointer) {
  Json j = Doc({Body25Person()});
  j["people"].push_back(Json{{"pose_keypoints_2d", Json::array()}});
  EXPECT_EQ(Parse(j).size(), 1u);
  j["people"].push_back(Json{{"pose_keypoints_2d", std::vector<double>(30, 1.0)}});
  OpenPoseImportOptions opt;
  opt.model = OpenPoseBodyModel::kBody25;
  try {
    Parse(j, opt);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("/people/2/pose_keypoints_2d"), std::string::npos) << msg;
  }
}

TEST(ImportOpenPose, CorruptFileNamesFileAndPosition) {
  test::TempDir dir;
  test::WriteText(dir / "x_000000000003_keypoints.json", "{\"version\":1.3,\n\"people\":[{\"pose_");
  try {
    ImportOpenPoseFile(dir / "x_000000000003_keypoints.json", {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x_000000000003_keypoints.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  }
}

TEST(ImportOpenPose, FrameNumbersFromOpenPoseAndPose2SimNames) {
  EXPECT_EQ(FrameNumberInName("cam_a_000000000123_keypoints.json"), 123);
  EXPECT_EQ(FrameNumberInName("cam01.0042.json"), 42);
  EXPECT_EQ(FrameNumberInName("video_keypoints.json"), -1);
  EXPECT_EQ(FrameNumberInName("img12b_keypoints.json"), 12);
}

TEST(ImportOpenPose, SequenceDirectoryIsNumberedByFileName) {
  test::TempDir dir;
  test::WriteText(dir / "v_000000000002_keypoints.json", Doc({Body25Person()}).dump());
  test::WriteText(dir / "v_000000000000_keypoints.json", Doc({Body25Person(), Body25Person()}).dump());
  test::WriteText(dir / "notes.txt", "not json");
  const CameraDetections d = ImportOpenPose(dir.path(), "cam_a", {});
  EXPECT_EQ(d.camera, "cam_a");
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(d.frames[0].poses.size(), 2u);
  EXPECT_EQ(d.frames[1].poses.size(), 0u);
  EXPECT_EQ(d.frames[2].poses.size(), 1u);
  const CameraDetections shifted = ImportOpenPose(dir.path(), "cam_a", {}, -2);
  ASSERT_EQ(shifted.frames.size(), 1u);
  EXPECT_EQ(shifted.frames[0].poses.size(), 1u);
}

TEST(ImportOpenPose, EmptyOrMissingDirectoryIsAClearError) {
  test::TempDir dir;
  EXPECT_THROW(ImportOpenPose(dir.path(), "a", {}), Error);
  EXPECT_THROW(ImportOpenPose(dir / "nope", "a", {}), Error);
}

TEST(ImportOpenPose, BodyModelNames) {
  EXPECT_EQ(OpenPoseBodyModelFromString("BODY_25B"), OpenPoseBodyModel::kBody25B);
  EXPECT_EQ(OpenPoseBodyModelFromString("coco"), OpenPoseBodyModel::kCoco18);
  EXPECT_THROW(OpenPoseBodyModelFromString("mpi"), Error);
}

}  // namespace
}  // namespace panopose
