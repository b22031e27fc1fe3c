#include "engine/camera/rig.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

const char* kRig = R"({
  "schema": "panopose.rig", "version": 1,
  "cameras": [
    {"name": "a", "model": "equirect", "width": 1920, "height": 960,
     "position": [-1.8, 0, 1.4], "yaw_pitch_roll_deg": [90, 0, 0]},
    {"name": "b", "model": "equirect", "width": 1920, "height": 960,
     "position": [1.8, 0, 1.4], "yaw_pitch_roll_deg": [90, 0, 0]},
    {"name": "eval", "role": "evaluation", "model": "pinhole", "width": 1280, "height": 720,
     "K": {"fx": 800, "fy": 800, "cx": 640, "cy": 360}, "distortion": [0.01, 0, 0, 0],
     "position": [0, -3, 1.6], "yaw_pitch_roll_deg": [90, -5, 0]}
  ]})";

Rig Parse(const std::string& text) {
  const Json j = Json::parse(text);
  return RigFromJson(JsonCursor(j, "rig.json"));
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Rig, LoadsRolesAndBaseline) {
  const Rig rig = Parse(kRig);
  ASSERT_EQ(rig.cameras.size(), 3u);
  EXPECT_EQ(rig.InputCameras(), (std::vector<int>{0, 1}));
  EXPECT_EQ(rig.EvaluationCameras(), (std::vector<int>{2}));
  EXPECT_NEAR(rig.Baseline(0, 1), 3.6, 1e-12);
  EXPECT_EQ(rig.Find("eval"), 2);
  EXPECT_EQ(rig.Find("nope"), -1);
}

TEST(Rig, YawConventionBothModels) {
  const Rig rig = Parse(kRig);
  // A point straight ahead (+Y) of camera a is at its image centre.
  const auto px = rig.cameras[0].ProjectWorld(Eigen::Vector3d(-1.8, 4.0, 1.4));
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 959.5, 1e-9);
  EXPECT_NEAR(px->y(), 479.5, 1e-9);
  // Camera b is to the right of camera a (theta = +90 deg).
  const auto pb = rig.cameras[0].ProjectWorld(rig.cameras[1].position);
  EXPECT_NEAR(pb->x(), 1439.5, 1e-9);
  // The pinhole camera faces +Y too: a point ahead of it, slightly below (pitch -5), is
  // near its principal point.
  const Eigen::Vector3d ahead =
      rig.cameras[2].position + Eigen::Vector3d(0, std::cos(DegToRad(5)), -std::sin(DegToRad(5)));
  const auto pe = rig.cameras[2].ProjectWorld(ahead);
  ASSERT_TRUE(pe);
  EXPECT_NEAR(pe->x(), 640, 1e-6);
  EXPECT_NEAR(pe->y(), 360, 1e-6);
  // Right in the world (+X) is right in the pinhole image.
  EXPECT_GT(rig.cameras[2].ProjectWorld(ahead + Eigen::Vector3d(0.1, 0, 0))->x(), 640);
}

TEST(Rig, PixelRayRoundTrip) {
  const Rig rig = Parse(kRig);
  const Eigen::Vector3d p(0.3, 2.5, 1.1);
  for (const auto& cam : rig.cameras) {
    const auto px = cam.ProjectWorld(p);
    ASSERT_TRUE(px) << cam.name;
    const auto ray = cam.PixelRay(*px);
    ASSERT_TRUE(ray);
    EXPECT_NEAR((ray->direction - (p - cam.position).normalized()).norm(), 0, 1e-9) << cam.name;
  }
}

TEST(Rig, JsonRoundTripAndCamFromWorld) {
  const Rig rig = Parse(kRig);
  const Json j = RigToJson(rig);
  const Rig again = RigFromJson(JsonCursor(j, "mem"));
  EXPECT_EQ(RigToJson(again), j);
  // cam_from_world form (OpenCV convention) gives the same geometry.
  Rig copy = rig;
  copy.cameras[2].yaw_pitch_roll_deg.reset();
  const Json j2 = RigToJson(copy);
  ASSERT_TRUE(j2["cameras"][2].contains("cam_from_world"));
  const Rig r2 = RigFromJson(JsonCursor(j2, "mem"));
  EXPECT_NEAR((r2.cameras[2].position - rig.cameras[2].position).norm(), 0, 1e-12);
  EXPECT_NEAR((r2.cameras[2].world_from_model - rig.cameras[2].world_from_model).norm(), 0, 1e-12);
}

TEST(Rig, SaveAndLoadFile) {
  test::TempDir tmp;
  const Rig rig = Parse(kRig);
  SaveRig(rig, tmp / "rig.json");
  EXPECT_EQ(RigToJson(LoadRig(tmp / "rig.json")), RigToJson(rig));
}

TEST(Rig, ValidationErrorsNameTheField) {
  const std::string two = R"("position": [1, 0, 1], "yaw_pitch_roll_deg": [0, 0, 0]})";
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "equirect", "height": 9,)" + two + "]}"),
              HasSubstr("rig.json: /cameras/0: missing required member \"width\""));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "fisheye", "width": 8, "height": 4,)" +
                      two + "]}"),
              HasSubstr("/cameras/0/model: unknown camera model \"fisheye\""));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "role": "judge", "model": "equirect", "width": 8, "height": 4,)" +
                      two + "]}"),
              HasSubstr("/cameras/0/role: unknown role \"judge\""));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "equirect", "width": -8, "height": 4,)" +
                      two + "]}"),
              HasSubstr("/cameras/0/width: must be a positive"));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "equirect", "width": 8, "height": 4,)" +
                      two + "]}"),
              HasSubstr("at least two cameras with role \"input\", found 1"));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "equirect", "width": 8, "height": 4,
                "cam_from_world": {"R": [[1,0,0],[0,2,0],[0,0,1]], "t": [0,0,0]}}]})"),
              HasSubstr("/cameras/0/cam_from_world/R: not a rotation matrix"));
  EXPECT_THAT(ErrorOf(R"({"cameras": [{"name": "a", "model": "equirect", "width": 8, "height": 4, "fov": 3,)" +
                      two + "]}"),
              HasSubstr("/cameras/0: unknown member \"fov\""));
  const std::string dup = R"({"name": "a", "model": "equirect", "width": 8, "height": 4,)" + two;
  EXPECT_THAT(ErrorOf("{\"cameras\": [" + dup + "," + dup + "]}"),
              HasSubstr("/cameras/1/name: duplicate camera name \"a\""));
  EXPECT_THAT(ErrorOf(R"({"version": 9, "cameras": []})"), HasSubstr("/version: rig format version 9"));
}

TEST(Rig, Stereo360Factory) {
  Stereo360RigOptions o;
  o.baseline_m = 2.4;
  o.evaluation_position = Eigen::Vector3d(0, -2, 1.4);
  const Rig rig = MakeStereo360Rig(o);
  EXPECT_EQ(rig.InputCameras().size(), 2u);
  EXPECT_EQ(rig.EvaluationCameras().size(), 1u);
  EXPECT_NEAR(rig.Baseline(0, 1), 2.4, 1e-12);
}

}  // namespace
}  // namespace panopose
