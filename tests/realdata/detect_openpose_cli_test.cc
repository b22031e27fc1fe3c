// `panopose detect` with the OpenPose COCO path configured in the project's
// settings.detect, end to end through the CLI: a synthetic project whose camera video
// holds a "person" the tiny painter model (tests/engine/detect/tiny_models.h) turns
// into known joints on the seam; command-line flags override the settings. Needs no
// shared data (it lives here beside the other detect CLI checks).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/angles.h"
#include "engine/core/json_file.h"
#include "engine/io/video_writer.h"
#include "tests/engine/detect/tiny_models.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

TEST(DetectCli, OpenPoseFromProjectSettingsAndFlagOverrides) {
  test::TempDir tmp;
  std::string out;
  ASSERT_EQ(test::RunPanopose("synth --preset occluded-crate --out " + tmp.path().string() +
                                  " --width 512 --frames 2 --no-detections --quiet",
                              &out),
            0)
      << out;
  const auto project_file = tmp / "scene.panopose.json";
  // cam_a's video: grey frames with one spot filling map cell (11, 11) of the view
  // that looks at the seam (azimuth 180 degrees, 10 degrees below the horizon).
  const int w = 512, h = 256;
  const EquirectCamera cam(w, h);
  const GnomonicCrop view(cam, WrapSymmetric(kPi, 2 * kPi), DegToRad(-10.0), DegToRad(50.0), tiny::kInput);
  cv::Mat3b frame(h, w, cv::Vec3b(128, 128, 128));
  tiny::PaintSpotThroughView(view, 11, 11, &frame);
  {
    VideoFileWriter video(tmp / "videos" / "cam_a.mp4", cv::Size(w, h), 30);
    video.Write(frame);
    video.Write(frame);
  }
  std::filesystem::create_directories(tmp / "models");
  tiny::WriteOpenPoseCaffe(tmp / "models");
  Json project = ReadJsonFile(project_file);
  project["settings"]["detect"] = {{"pose_model", "openpose-caffe"},
                                   {"proposers", Json::array()},
                                   {"openpose_prototxt", "models/pose_deploy_linevec.prototxt"},
                                   {"openpose_caffemodel", "models/pose_iter_440000.caffemodel"},
                                   {"openpose_input_size", tiny::kInput}};
  test::WriteText(project_file, project.dump(1));

  ASSERT_EQ(test::RunPanopose("detect " + project_file.string() + " --camera cam_a --quiet", &out), 0) << out;
  const Json keypoints = ReadJsonFile(tmp / "detections" / "cam_a" / "openpose" / "cam_a_000000000000_keypoints.json");
  ASSERT_EQ(keypoints["people"].size(), 1u) << keypoints.dump();
  const auto& k = keypoints["people"][0]["pose_keypoints_2d"];
  ASSERT_EQ(k.size(), 54u);
  for (int j = 0; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    const Eigen::Vector2d want = *view.ToSource(tiny::PaintedJointCropPx(11, 11, j));
    EXPECT_GT(k[3 * j + 2].get<double>(), 0.3);
    EXPECT_NEAR(WrapSymmetric(k[3 * j].get<double>() - want.x(), w), 0.0, 4.0);
    EXPECT_NEAR(k[3 * j + 1].get<double>() - want.y(), 0.0, 4.0);
  }
  // The project now lists the written detections, and kept its detector settings.
  const Json saved = ReadJsonFile(project_file);
  EXPECT_EQ(saved["settings"]["detect"]["pose_model"], "openpose-caffe");
  EXPECT_THAT(saved["detections"].dump(), HasSubstr("detections/cam_a/openpose"));

  // Without --camera: a pinhole evaluation camera is skipped, not run as equirect.
  for (auto& c : project["rig"]["cameras"])
    if (c["name"] == "cam_eval") {
      c["model"] = "pinhole";
      c["K"] = {{"fx", 300.0}, {"fy", 300.0}, {"cx", 255.5}, {"cy", 127.5}};
      c["distortion"] = {0, 0, 0, 0, 0};
    }
  test::WriteText(project_file, project.dump(1));
  ASSERT_EQ(test::RunPanopose("detect " + project_file.string() + " --quiet", &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("cam_eval skipped: not an equirect camera"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "detections" / "cam_eval"));
  EXPECT_NE(test::RunPanopose("detect " + project_file.string() + " --camera cam_eval --quiet", &out), 0);
  EXPECT_THAT(out, HasSubstr("camera cam_eval is not an equirect camera"));

  // Flags override the settings: another pose model, with a file that is not there.
  EXPECT_NE(test::RunPanopose("detect " + project_file.string() + " --camera cam_a --restart --quiet "
                              "--pose-model blazepose --landmark-model " + (tmp / "absent.onnx").string(),
                              &out),
            0);
  EXPECT_THAT(out, HasSubstr("absent.onnx is missing"));
  EXPECT_NE(test::RunPanopose("detect " + project_file.string() + " --camera cam_a --restart --quiet "
                              "--openpose-caffemodel " + (tmp / "nothere.caffemodel").string(),
                              &out),
            0);
  EXPECT_THAT(out, HasSubstr("nothere.caffemodel is missing"));
  EXPECT_THAT(out, HasSubstr("models/getModels.sh"));
  // A bad setting names the file and the pointer.
  project["settings"]["detect"]["openpose_placement"] = "tiles";
  test::WriteText(project_file, project.dump(1));
  EXPECT_NE(test::RunPanopose("detect " + project_file.string() + " --quiet", &out), 0);
  EXPECT_THAT(out, HasSubstr("/settings/detect/openpose_placement: unknown value \"tiles\""));
}

// --maskrcnn-graph adds Mask R-CNN (the tiny TF graph of tiny_models.h, whose mask is
// its whole box): the instance PNG holds one segment across the seam, with the OpenPose
// person's joints inside it.
TEST(DetectCli, MaskRcnnGraphGivesTheSegmentOfTheOpenPosePerson) {
  test::TempDir tmp;
  std::string out;
  ASSERT_EQ(test::RunPanopose("synth --preset occluded-crate --out " + tmp.path().string() +
                                  " --width 512 --frames 2 --no-detections --quiet",
                              &out),
            0)
      << out;
  const auto project_file = tmp / "scene.panopose.json";
  const int w = 512, h = 256;
  const EquirectCamera cam(w, h);
  const GnomonicCrop view(cam, WrapSymmetric(kPi, 2 * kPi), DegToRad(-10.0), DegToRad(50.0), tiny::kInput);
  cv::Mat3b frame(h, w, cv::Vec3b(128, 128, 128));
  tiny::PaintSpotThroughView(view, 11, 11, &frame);
  {
    VideoFileWriter video(tmp / "videos" / "cam_a.mp4", cv::Size(w, h), 30);
    video.Write(frame);
    video.Write(frame);
  }
  std::filesystem::create_directories(tmp / "models");
  tiny::WriteOpenPoseCaffe(tmp / "models");
  tiny::TinyMaskRcnnOptions m;
  m.mask_gain = 0.0f;
  m.mask_logit = 10.0f;
  tiny::WriteTinyMaskRcnn(tmp / "models" / "mask_rcnn.pb", m);
  Json project = ReadJsonFile(project_file);
  project["settings"]["detect"] = {{"pose_model", "openpose-caffe"},
                                   {"proposers", Json::array()},
                                   {"openpose_prototxt", "models/pose_deploy_linevec.prototxt"},
                                   {"openpose_caffemodel", "models/pose_iter_440000.caffemodel"},
                                   {"openpose_input_size", tiny::kInput},
                                   {"maskrcnn_input_size", tiny::kMaskRcnnInput}};
  test::WriteText(project_file, project.dump(1));
  ASSERT_EQ(test::RunPanopose("detect " + project_file.string() + " --camera cam_a --quiet --maskrcnn-graph " +
                                  (tmp / "models" / "mask_rcnn.pb").string(),
                              &out),
            0)
      << out;
  const Json keypoints = ReadJsonFile(tmp / "detections" / "cam_a" / "openpose" / "cam_a_000000000000_keypoints.json");
  ASSERT_EQ(keypoints["people"].size(), 1u) << keypoints.dump();
  const cv::Mat ids = cv::imread((tmp / "detections" / "cam_a" / "masks" / "cam_a_000000000000.png").string(),
                                 cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_16UC1);
  double lo = 0, hi = 0;
  cv::minMaxLoc(ids, &lo, &hi);
  EXPECT_EQ(hi, 1.0);  // one segment
  EXPECT_GT(cv::countNonZero(ids.colRange(0, 4)), 0);      // on both edges: across the seam
  EXPECT_GT(cv::countNonZero(ids.colRange(w - 4, w)), 0);
  const auto& k = keypoints["people"][0]["pose_keypoints_2d"];
  for (int j = 0; j < kNumJoints; ++j) {
    const int x = static_cast<int>(std::lround(k[3 * j].get<double>())) % w;
    const int y = static_cast<int>(std::lround(k[3 * j + 1].get<double>()));
    EXPECT_EQ(ids.at<uint16_t>(y, x), 1) << "joint " << j;
  }
  // Flags are for this run: the project's settings are unchanged.
  EXPECT_EQ(ReadJsonFile(project_file)["settings"]["detect"]["proposers"], Json::array());
}

}  // namespace
}  // namespace panopose
