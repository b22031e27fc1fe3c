// settings.detect: round trip, defaults, and errors that name the file and pointer.
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/session/settings.h"

namespace panopose {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    const Json j = ParseJsonText(text, "p.json");
    SettingsFromJson(JsonCursor(j, "p.json", "/settings"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DetectSettings, RoundTripsEveryMember) {
  Settings s;
  DetectSettings& d = s.detect;
  d.proposers = {"darknet", "onnx", "maskrcnn"};
  d.pose_model = "openpose-caffe";
  d.crop_scale = 1.4;
  d.min_pose_score = 0.3;
  d.refine_passes = 2;
  d.darknet_cfg = "models/y.cfg";
  d.darknet_weights = "models/y.weights";
  d.onnx_detector = "models/det.onnx";
  d.onnx_detector_input_size = 416;
  d.maskrcnn_graph = "models/frozen_inference_graph.pb";
  d.maskrcnn_pbtxt = "models/mask_rcnn.pbtxt";
  d.maskrcnn_input_size = 600;
  d.maskrcnn_min_score = 0.6;
  d.views = 8;
  d.openpose_prototxt = "models/pose_deploy_linevec.prototxt";
  d.openpose_caffemodel = "models/pose_iter_440000.caffemodel";
  d.openpose_placement = "proposals";
  d.openpose_input_size = 256;
  d.openpose_min_joints = 5;
  d.onnx_pose_layout = "openpose";
  d.onnx_pose_mean = 128;
  d.blazepose_variant = "heavy";
  const Json j = SettingsToJson(s);
  const Settings back = SettingsFromJson(JsonCursor(j, "mem"));
  EXPECT_EQ(SettingsToJson(back), j);
  EXPECT_EQ(back.detect.proposers, d.proposers);
  EXPECT_EQ(back.detect.openpose_caffemodel, d.openpose_caffemodel);
  EXPECT_EQ(back.detect.openpose_min_joints, 5);
  EXPECT_EQ(back.detect.maskrcnn_pbtxt, d.maskrcnn_pbtxt);
  EXPECT_EQ(back.detect.maskrcnn_input_size, 600);
  EXPECT_DOUBLE_EQ(back.detect.maskrcnn_min_score, 0.6);
  EXPECT_DOUBLE_EQ(back.detect.crop_scale, 1.4);
  EXPECT_EQ(j["detect"]["pose_model"], "openpose-caffe");
}

TEST(DetectSettings, MissingMembersKeepDefaults) {
  const Json j = ParseJsonText(R"({"detect": {"pose_model": "onnx", "onnx_pose_model": "m.onnx"}})", "p.json");
  const Settings s = SettingsFromJson(JsonCursor(j, "p.json", "/settings"));
  EXPECT_EQ(s.detect.pose_model, "onnx");
  EXPECT_EQ(s.detect.onnx_pose_model, "m.onnx");
  EXPECT_EQ(s.detect.proposers, std::vector<std::string>{"background"});
  EXPECT_DOUBLE_EQ(s.detect.min_pose_score, 0.5);
  EXPECT_EQ(s.detect.openpose_input_size, 368);
}

TEST(DetectSettings, ErrorsNameFilePointerAndProblem) {
  EXPECT_EQ(ErrorOf(R"({"detect": {"pose_modle": "onnx"}})"), "p.json: /settings/detect/pose_modle: unknown setting");
  EXPECT_EQ(ErrorOf(R"({"detect": {"pose_model": "openpose"}})"),
            "p.json: /settings/detect/pose_model: unknown value \"openpose\" (expected one of blazepose, "
            "openpose-caffe, onnx)");
  EXPECT_EQ(ErrorOf(R"({"detect": {"proposers": ["background", "yolo"]}})"),
            "p.json: /settings/detect/proposers/1: unknown value \"yolo\" (expected one of background, darknet, "
            "onnx, maskrcnn)");
  EXPECT_EQ(ErrorOf(R"({"detect": {"proposers": ["darknet", "darknet"]}})"),
            "p.json: /settings/detect/proposers/1: \"darknet\" is listed twice");
  EXPECT_NE(ErrorOf(R"({"detect": {"proposers": "darknet"}})").find("p.json: /settings/detect/proposers: "),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"detect": {"crop_scale": "big"}})").find("p.json: /settings/detect/crop_scale: expected"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"detect": {"min_pose_score": 1.5}})"), "p.json: /settings/detect/min_pose_score: must be in [0, 1]");
  EXPECT_EQ(ErrorOf(R"({"detect": {"openpose_input_size": 8}})"),
            "p.json: /settings/detect/openpose_input_size: must be in 16..4096 pixels");
  EXPECT_EQ(ErrorOf(R"({"detect": {"maskrcnn_min_score": -0.1}})"),
            "p.json: /settings/detect/maskrcnn_min_score: must be in [0, 1]");
  EXPECT_EQ(ErrorOf(R"({"detect": {"maskrcnn_input_size": 5000}})"),
            "p.json: /settings/detect/maskrcnn_input_size: must be in 16..4096 pixels");
  EXPECT_EQ(ErrorOf(R"({"detect": {"openpose_placement": "tiles"}})"),
            "p.json: /settings/detect/openpose_placement: unknown value \"tiles\" (expected one of views, proposals)");
  EXPECT_NE(ErrorOf(R"({"detect": {"openpose_prototxt": 3}})").find("/settings/detect/openpose_prototxt"),
            std::string::npos);
}

}  // namespace
}  // namespace panopose
