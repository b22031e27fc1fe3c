// Loading a project's segments, including imperfect input (docs/tracking.md, "Bad input").
#include "engine/io/segments_project.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/import_instance_png.h"
#include "engine/io/openpose_json.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

Project TwoCameraProject(const test::TempDir& tmp) {
  Project p;
  p.file = tmp / "p.panopose.json";
  Stereo360RigOptions ro;
  ro.width = 200;
  ro.height = 100;
  p.rig = MakeStereo360Rig(ro);
  return p;
}

void WritePngFrame(const std::filesystem::path& dir, int frame, std::vector<cv::Rect> boxes) {
  std::filesystem::create_directories(dir);
  cv::Mat1w ids(100, 200, ushort(0));
  for (size_t k = 0; k < boxes.size(); ++k) ids(boxes[k]).setTo(ushort(k + 1));
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", frame);
  cv::imwrite((dir / name).string(), ids);
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(ProjectSegments, MissingFramesAndDifferentFrameCountsArePaddedWithWarnings) {
  test::TempDir tmp;
  Project p = TwoCameraProject(tmp);
  const std::string a = p.rig.cameras[0].name, b = p.rig.cameras[1].name;
  for (int f : {0, 1, 3, 4}) WritePngFrame(tmp / "a", f, {{10, 20, 10, 30}});  // frame 2 missing
  for (int f : {0, 1, 2}) WritePngFrame(tmp / "b", f, {{190, 20, 10, 30}, {50, 20, 8, 30}});
  p.detections = {{a, DetectionFormat::kInstancePng, tmp / "a"}, {b, DetectionFormat::kInstancePng, tmp / "b"}};
  const ProjectSegments s = LoadProjectSegments(p);
  ASSERT_EQ(s.frame_count(), 5);
  EXPECT_EQ(s.detections[0].frames[2].segments.size(), 0u);
  EXPECT_EQ(s.detections[0].frames[3].segments.size(), 1u);
  EXPECT_EQ(s.detections[1].frames[4].segments.size(), 0u);
  EXPECT_THAT(Joined(s.warnings), HasSubstr("has detections for 3 of 5 frames"));
  // The project's frame count wins: extra frames are dropped with a warning.
  p.frame_count = 2;
  const ProjectSegments s2 = LoadProjectSegments(p);
  EXPECT_EQ(s2.frame_count(), 2);
  EXPECT_THAT(Joined(s2.warnings), HasSubstr("only the project's 2 are used"));
}

TEST(ProjectSegments, ACameraWithoutDetectionsIsAnError) {
  test::TempDir tmp;
  Project p = TwoCameraProject(tmp);
  WritePngFrame(tmp / "a", 0, {{10, 20, 10, 30}});
  p.detections = {{p.rig.cameras[0].name, DetectionFormat::kInstancePng, tmp / "a"}};
  try {
    LoadProjectSegments(p);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no detections"));
  }
  p.detections.push_back({p.rig.cameras[1].name, DetectionFormat::kSynth, tmp / "x"});
  EXPECT_THROW(LoadProjectSegments(p), std::exception);
}

TEST(ProjectSegments, OpenPoseOnlyBuildsSegmentsFromSkeletons) {
  test::TempDir tmp;
  Project p = TwoCameraProject(tmp);
  for (int c = 0; c < 2; ++c) {
    const std::string cam = p.rig.cameras[c].name;
    std::filesystem::create_directories(tmp / cam);
    OpenPosePerson person;
    const double x0 = c == 0 ? 1.0 : 100.0;  // camera a's person straddles the seam
    auto set = [&](int j, double dx, double dy) {
      double x = x0 + dx;
      if (x < 0) x += 200;
      person.body[j] = {x, 20 + dy, 0.9};
    };
    set(kNose, 0, 2);
    set(kNeck, 0, 8);
    set(kRShoulder, -4, 8);
    set(kLShoulder, 4, 8);
    set(kRHip, -3, 25);
    set(kLHip, 3, 25);
    set(kRKnee, -3, 38);
    set(kLKnee, 3, 38);
    set(kRAnkle, -3, 50);
    set(kLAnkle, 3, 50);
    WriteOpenPoseFrame(tmp / cam / OpenPoseFileName(cam, 0), {person});
    p.detections.push_back({cam, DetectionFormat::kOpenPoseJson, tmp / cam});
  }
  const ProjectSegments s = LoadProjectSegments(p);
  ASSERT_EQ(s.frame_count(), 1);
  ASSERT_EQ(s.detections[0].frames[0].segments.size(), 1u);
  const WrappedMask& m = s.detections[0].frames[0].segments[0].mask;
  EXPECT_TRUE(m.wraps());
  EXPECT_TRUE(m.Contains(1, 30));
  EXPECT_TRUE(s.detections[0].frames[0].segments[0].pose.has_value());
  EXPECT_THAT(Joined(s.warnings), HasSubstr("built from OpenPose skeletons"));
}

}  // namespace
}  // namespace panopose
