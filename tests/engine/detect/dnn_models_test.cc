// The cv::dnn paths (OpenPose Caffe / ONNX, ONNX heatmap keypoints, ONNX boxes) run
// for real on tiny model files the test writes: an average pool (stride 4) and a
// convolution whose kernel "paints" a known skeleton around every bright spot (its
// heatmaps as Gaussians, its PAFs as unit vectors along the limbs). So the loading,
// input scaling, blob layout, upsampling, decoding and crop mapping are all exercised.
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/detect/detect_job.h"
#include "engine/detect/dnn_models.h"
#include "engine/io/import_keypoints.h"
#include "tests/engine/detect/tiny_models.h"

namespace panopose {
namespace {

using namespace tiny;  // the painter model and its constants

std::filesystem::path TempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("panopose_dnn_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// Pool + painter conv as ONNX with `out_channels` outputs.
void WritePainterOnnx(const std::filesystem::path& file, int out_channels, const std::vector<int>& heat_joint,
                      bool pafs) {
  using tiny::OnnxNode;
  std::vector<OnnxNode> nodes = {
      {"AveragePool", {"input"}, {"pooled"}, {{"kernel_shape", {4, 4}}, {"strides", {4, 4}}}, {}},
      {"Conv", {"pooled", "W", "B"}, {"maps"},
       {{"kernel_shape", {kKernel, kKernel}}, {"pads", {kPad, kPad, kPad, kPad}}, {"strides", {1, 1}}}, {}}};
  std::vector<tiny::OnnxTensor> init = {
      {"W", {out_channels, 3, kKernel, kKernel}, PainterWeights(out_channels, heat_joint, pafs)},
      {"B", {out_channels}, std::vector<float>(out_channels, 0.0f)}};
  tiny::WriteFile(file.string(), tiny::OnnxModel(nodes, init, "input", {1, 3, kInput, kInput}, "maps",
                                                 {1, out_channels, kMap, kMap}));
}

// Grey crop with white 4x4 spots at map cells.
cv::Mat3b SpotCrop(const std::vector<cv::Point>& cells) {
  cv::Mat3b img(kInput, kInput, cv::Vec3b(128, 128, 128));
  for (const cv::Point& c : cells) img(cv::Rect(c.x * kStride, c.y * kStride, kStride, kStride)) = cv::Vec3b(255, 255, 255);
  return img;
}

Eigen::Vector2d ExpectedCropPx(cv::Point cell, int joint) { return PaintedJointCropPx(cell.x, cell.y, joint); }

void ExpectPeople(const std::vector<Pose2D>& got, const std::vector<cv::Point>& cells, double tol) {
  ASSERT_EQ(got.size(), cells.size());
  for (const cv::Point& c : cells) {
    const Eigen::Vector2d neck = ExpectedCropPx(c, kNeck);
    const Pose2D* match = nullptr;
    for (const Pose2D& p : got)
      if (p.joints[kNeck].present() && (p.joints[kNeck].px - neck).norm() < 3) match = &p;
    ASSERT_NE(match, nullptr) << "no person with its neck at " << neck.transpose();
    for (int j = 0; j < kNumJoints; ++j) {
      SCOPED_TRACE("joint " + std::to_string(j));
      ASSERT_TRUE(match->joints[j].present());
      EXPECT_NEAR((match->joints[j].px - ExpectedCropPx(c, j)).norm(), 0.0, tol);
    }
  }
}

bool AllRecovered(const std::vector<Pose2D>& got, const std::vector<cv::Point>& cells, double tol) {
  if (got.size() != cells.size()) return false;
  for (const cv::Point& c : cells) {
    bool found = false;
    for (const Pose2D& p : got) {
      bool all = true;
      for (int j = 0; j < kNumJoints; ++j)
        all = all && p.joints[j].present() && (p.joints[j].px - ExpectedCropPx(c, j)).norm() <= tol;
      found = found || all;
    }
    if (!found) return false;
  }
  return true;
}

TEST(OpenPoseNet, CaffeModelDecodesPaintedPeopleAtTheirPixels) {
  const auto dir = TempDir("caffe");
  WriteOpenPoseCaffe(dir);
  OpenPoseNetOptions o;
  o.prototxt = dir / "pose_deploy_linevec.prototxt";
  o.caffemodel = dir / "pose_iter_440000.caffemodel";
  o.input.size = kInput;
  OpenPoseNet net(o);
  const std::vector<cv::Point> cells = {{6, 10}, {15, 12}};
  const auto people = net.Run(SpotCrop(cells));
  ExpectPeople(people, cells, 0.25);
  ASSERT_EQ(net.heatmaps().size(), 19u);
  EXPECT_EQ(net.heatmaps()[0].size(), cv::Size(kInput, kInput));  // upsampled to the crop
  // The wrong input scaling (1/255, no mean) turns the grey background into signal.
  OpenPoseNetOptions wrong = o;
  wrong.input.mean = 0;
  wrong.input.scale = 1.0 / 255;
  OpenPoseNet bad(wrong);
  EXPECT_TRUE(AllRecovered(people, cells, 0.25));
  EXPECT_FALSE(AllRecovered(bad.Run(SpotCrop(cells)), cells, 0.25));
  std::filesystem::remove_all(dir);
}

TEST(OpenPoseNet, OnnxModelWithTheSameLayoutGivesTheSamePeople) {
  const auto dir = TempDir("onnx");
  WritePainterOnnx(dir / "openpose.onnx", kOpenPoseChannels, OpenPoseHeatJoints(), true);
  OpenPoseNetOptions o;
  o.onnx = dir / "openpose.onnx";
  o.input.size = kInput;
  OpenPoseNet net(o);
  const std::vector<cv::Point> cells = {{5, 8}, {12, 16}, {19, 9}};
  ExpectPeople(net.Run(SpotCrop(cells)), cells, 0.25);
  std::filesystem::remove_all(dir);
}

TEST(OpenPoseNet, MissingFilesSayWhereToGetThemAndWrongLayoutsAreNamed) {
  const auto dir = TempDir("missing");
  OpenPoseNetOptions o;
  o.prototxt = dir / "pose_deploy_linevec.prototxt";
  o.caffemodel = dir / "pose_iter_440000.caffemodel";
  try {
    OpenPoseNet net(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "pose_deploy_linevec.prototxt").string()), std::string::npos) << m;
    EXPECT_NE(m.find("models/getModels.sh"), std::string::npos) << m;
    EXPECT_NE(m.find("settings.detect.openpose_caffemodel"), std::string::npos) << m;
  }
  // A 17-channel heatmap model is not the OpenPose layout.
  std::vector<int> heat17(17);
  for (int c = 0; c < 17; ++c)
    for (int j = 0; j < kNumJoints; ++j)
      if (kCoco18FromCoco17[j] == c) heat17[c] = j;
  WritePainterOnnx(dir / "k17.onnx", 17, heat17, false);
  OpenPoseNetOptions w;
  w.onnx = dir / "k17.onnx";
  w.input.size = kInput;
  OpenPoseNet net(w);
  try {
    net.Run(SpotCrop({{10, 10}}));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("k17.onnx: output is 1 x 17 x 24 x 24; the OpenPose COCO layout"),
              std::string::npos)
        << e.what();
  }
  // A file that is not a model names the file.
  tiny::WriteFile((dir / "junk.onnx").string(), "not a model");
  w.onnx = dir / "junk.onnx";
  try {
    OpenPoseNet junk(w);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.onnx: OpenCV cannot read"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(HeatmapPoseNet, Coco17HeatmapsGiveOnePersonWithADerivedNeck) {
  const auto dir = TempDir("k17");
  std::vector<int> heat17(17);
  for (int c = 0; c < 17; ++c)
    for (int j = 0; j < kNumJoints; ++j)
      if (kCoco18FromCoco17[j] == c) heat17[c] = j;
  WritePainterOnnx(dir / "k17.onnx", 17, heat17, false);
  HeatmapPoseOptions o;
  o.onnx = dir / "k17.onnx";
  o.input = {kInput, 1.0 / 256, 128, false};
  HeatmapPoseNet net(o);
  const cv::Point cell(11, 12);
  const auto people = net.Run(SpotCrop({cell}));
  ASSERT_EQ(people.size(), 1u);
  for (int j = 0; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    ASSERT_TRUE(people[0].joints[j].present());
    // The neck is the shoulders' midpoint; the template's neck lies there too.
    EXPECT_NEAR((people[0].joints[j].px - ExpectedCropPx(cell, j)).norm(), 0.0, 0.01);
  }
  EXPECT_GT(people[0].score, 0.9);
  // Nothing bright: no person.
  EXPECT_TRUE(net.Run(SpotCrop({})).empty());
  std::filesystem::remove_all(dir);
}

TEST(OnnxBoxDetector, RowsAreScaledToTheImageAndFilteredByScore) {
  const auto dir = TempDir("boxes");
  using tiny::OnnxNode;
  // GlobalAveragePool -> Flatten -> Gemm: one row (x1, y1, x2, y2, score, class) whose
  // score is the mean of the first blob channel (red after swap_rb).
  std::vector<float> b(6 * 3, 0.0f), c = {100, 40, 180, 300, 0, 0};
  b[4 * 3 + 0] = 1.0f;  // B is stored transposed (6 x 3, transB = 1), as OpenCV 4.6 wants
  std::vector<OnnxNode> nodes = {{"GlobalAveragePool", {"input"}, {"g"}, {}, {}},
                                 {"Flatten", {"g"}, {"f"}, {}, {{"axis", 1}}},
                                 {"Gemm", {"f", "B", "C"}, {"boxes"}, {}, {{"transB", 1}}}};
  tiny::WriteFile((dir / "det.onnx").string(),
                  tiny::OnnxModel(nodes, {{"B", {6, 3}, b}, {"C", {6}, c}}, "input", {1, 3, 320, 320}, "boxes", {1, 6}));
  OnnxBoxDetectorOptions o;
  o.onnx = dir / "det.onnx";
  o.min_score = 0.5;
  OnnxBoxDetector det(o);
  const cv::Mat3b red(640, 480, cv::Vec3b(0, 0, 255)), blue(640, 480, cv::Vec3b(255, 0, 0));
  const auto boxes = det.Detect(red);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].x, 100 * 1.5, 1e-3);  // 480 / 320
  EXPECT_NEAR(boxes[0].y, 40 * 2.0, 1e-3);   // 640 / 320
  EXPECT_NEAR(boxes[0].w, 80 * 1.5, 1e-3);
  EXPECT_NEAR(boxes[0].h, 260 * 2.0, 1e-3);
  EXPECT_NEAR(boxes[0].score, 1.0, 1e-4);
  EXPECT_TRUE(det.Detect(blue).empty());  // score 0
  o.person_class = 1;
  OnnxBoxDetector other_class(o);
  EXPECT_TRUE(other_class.Detect(red).empty());
  // On an equirect frame: gnomonic views, boxes back as angular proposals.
  const cv::Mat3b equirect(256, 512, cv::Vec3b(0, 0, 255));
  EquirectViewsOptions v;
  v.view_size = 320;
  const auto proposals = DetectInEquirectViews(det, equirect, v);
  ASSERT_FALSE(proposals.empty());
  EXPECT_EQ(proposals[0].source, "onnx");
  std::filesystem::remove_all(dir);
}

// The paper's configuration end to end: settings.detect -> OpenPose (Caffe) on views
// around the horizon of an equirect frame -> joints in equirect pixels. The painted
// person stands on the seam, so its joints land on both edges of the image.
TEST(EquirectFrameDetector, OpenPoseOnViewsFindsAPersonOnTheSeam) {
  const auto dir = TempDir("equirect");
  std::filesystem::create_directories(dir / "models");
  WriteOpenPoseCaffe(dir / "models");
  DetectSettings s;
  s.proposers.clear();
  s.pose_model = "openpose-caffe";
  s.openpose_prototxt = "models/pose_deploy_linevec.prototxt";
  s.openpose_caffemodel = "models/pose_iter_440000.caffemodel";
  s.openpose_input_size = kInput;
  const FrameDetectorOptions o =
      DetectorOptionsFromSettings(s, [&](const std::filesystem::path& p) { return dir / p; }, "p.json");
  ASSERT_EQ(o.pose_model, PoseModelKind::kOpenPose);
  RequireDetectorModels(o);
  // The view the detector uses for azimuth 180 degrees; a spot filling one map cell of it.
  const int w = 1024, h = 512;
  const EquirectCamera cam(w, h);
  const GnomonicCrop view(cam, WrapSymmetric(kPi, 2 * kPi), DegToRad(o.views.elevation_deg),
                          DegToRad(o.views.half_fov_deg), kInput);
  const cv::Point cell(11, 11);
  cv::Mat3b frame(h, w, cv::Vec3b(128, 128, 128));
  PaintSpotThroughView(view, cell.x, cell.y, &frame);
  EquirectFrameDetector det(o, {});
  StageTimings t;
  const auto people = det.Detect(frame, &t);
  EXPECT_EQ(t.crops, o.views.views);
  ASSERT_EQ(people.size(), 1u);
  int left = 0, right = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    ASSERT_TRUE(people[0].pose.joints[j].present());
    const Eigen::Vector2d want = *view.ToSource(ExpectedCropPx(cell, j));
    const Eigen::Vector2d got = people[0].pose.joints[j].px;
    EXPECT_NEAR(WrapSymmetric(got.x() - want.x(), w), 0.0, 3.0);
    EXPECT_NEAR(got.y() - want.y(), 0.0, 3.0);
    left += got.x() < w / 2, right += got.x() >= w / 2;
  }
  EXPECT_GT(left, 0);
  EXPECT_GT(right, 0);
  EXPECT_EQ(people[0].source, "view");
  std::filesystem::remove_all(dir);
}

TEST(DetectorOptionsFromSettings, UnsetOrMissingModelsSayWhatToDo) {
  DetectSettings s;
  s.pose_model = "openpose-caffe";
  auto id = [](const std::filesystem::path& p) { return std::filesystem::path("/nowhere") / p; };
  try {
    DetectorOptionsFromSettings(s, id, "studio.panopose.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("studio.panopose.json: settings.detect.openpose_prototxt is not set"), std::string::npos) << m;
    EXPECT_NE(m.find("getModels.sh"), std::string::npos) << m;
  }
  s.openpose_prototxt = "models/pose_deploy_linevec.prototxt";
  s.openpose_caffemodel = "models/pose_iter_440000.caffemodel";
  const FrameDetectorOptions o = DetectorOptionsFromSettings(s, id, "studio.panopose.json");
  EXPECT_EQ(o.openpose.caffemodel, std::filesystem::path("/nowhere/models/pose_iter_440000.caffemodel"));
  EXPECT_TRUE(o.use_background);
  try {
    RequireDetectorModels(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nowhere/models/pose_deploy_linevec.prototxt is missing"),
              std::string::npos)
        << e.what();
  }
  DetectSettings d;
  d.proposers = {"darknet"};
  EXPECT_THROW(DetectorOptionsFromSettings(d, id, "p.json"), Error);
  d.proposers = {"onnx"};
  d.onnx_detector = "det.onnx";
  d.pose_model = "onnx";
  d.onnx_pose_model = "k17.onnx";
  const FrameDetectorOptions h = DetectorOptionsFromSettings(d, id, "p.json");
  EXPECT_EQ(h.pose_model, PoseModelKind::kOnnxHeatmaps);
  EXPECT_FALSE(h.use_background);
  ASSERT_TRUE(h.onnx_detector.has_value());
  EXPECT_EQ(h.onnx_detector->onnx, std::filesystem::path("/nowhere/det.onnx"));
}

// A top-down heatmap model on the gnomonic crop of an angular proposal.
TEST(DetectWithCropModel, HeatmapModelOnAProposalCropMapsBackToEquirect) {
  const auto dir = TempDir("topdown");
  std::vector<int> heat18(18);
  for (int j = 0; j < kNumJoints; ++j) heat18[j] = j;
  WritePainterOnnx(dir / "k18.onnx", 18, heat18, false);
  HeatmapPoseOptions o;
  o.onnx = dir / "k18.onnx";
  o.input = {kInput, 1.0 / 256, 128, false};
  HeatmapPoseNet net(o);
  const EquirectCamera cam(1024, 512);
  AngularBox box;
  box.azimuth = DegToRad(40);
  box.half_width = DegToRad(12);
  box.elevation_top = DegToRad(10);
  box.elevation_bottom = DegToRad(-30);
  box.source = "background";
  const GnomonicCrop crop = CropForAngularBox(cam, box, 1.25, DegToRad(70), kInput);
  const cv::Point cell(12, 13);
  cv::Mat3b frame(512, 1024, cv::Vec3b(128, 128, 128));
  PaintSpotThroughView(crop, cell.x, cell.y, &frame);
  const auto people = DetectWithCropModel(net, frame, {crop}, {box.source}, 0.5, 0.15);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].source, "background");
  for (int j = 0; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    ASSERT_TRUE(people[0].pose.joints[j].present());
    EXPECT_NEAR((people[0].pose.joints[j].px - *crop.ToSource(ExpectedCropPx(cell, j))).norm(), 0.0, 3.0);
  }
  // A higher score bar drops it.
  EXPECT_TRUE(DetectWithCropModel(net, frame, {crop}, {box.source}, 1.01, 0.15).empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panopose
