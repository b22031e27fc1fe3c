// Mask R-CNN through cv::dnn's TensorFlow importer, for real, on a tiny graph the test
// writes (tests/engine/detect/tiny_models.h: a TF GraphDef in protobuf wire format with
// the real model's two outputs, detection_out_final and detection_masks, whose mask
// is the input's brightness over the box). So loading, input scaling, output parsing,
// class and score filters, pasting the mask into its box, the gnomonic views, mapping
// masks back to (wrapped) equirect segments and attaching them to people all run.
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/detect/detect_job.h"
#include "engine/detect/mask_rcnn.h"
#include "tests/engine/detect/tiny_models.h"

namespace panopose {
namespace {

using namespace tiny;

std::filesystem::path TempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("panopose_maskrcnn_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

MaskRcnnOptions Options(const std::filesystem::path& graph) {
  MaskRcnnOptions o;
  o.graph = graph;
  o.input.size = kMaskRcnnInput;
  return o;
}

double Iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  cv::Mat1b i, u;
  cv::bitwise_and(a, b, i);
  cv::bitwise_or(a, b, u);
  return static_cast<double>(cv::countNonZero(i)) / std::max(1, cv::countNonZero(u));
}

TEST(MaskRcnnDetector, BoxesAndMasksInImagePixelsFilteredByClassAndScore) {
  const auto dir = TempDir("image");
  WriteTinyMaskRcnn(dir / "g.pb");
  MaskRcnnDetector det(Options(dir / "g.pb"));
  // A 128 x 128 image (twice the network input): a white block inside the box, which
  // covers pixels [32, 96) x [16, 112).
  cv::Mat3b img(128, 128, cv::Vec3b(0, 0, 0));
  const cv::Rect block(40, 24, 32, 56);
  img(block) = cv::Vec3b(255, 255, 255);
  const auto found = det.DetectWithMasks(img);
  ASSERT_EQ(found.size(), 1u);  // the class-1 row is dropped
  EXPECT_NEAR(found[0].box.x, 32, 1e-3);
  EXPECT_NEAR(found[0].box.y, 16, 1e-3);
  EXPECT_NEAR(found[0].box.w, 64, 1e-3);
  EXPECT_NEAR(found[0].box.h, 96, 1e-3);
  EXPECT_NEAR(found[0].box.score, 0.9, 1e-4);
  ASSERT_EQ(found[0].mask.size(), img.size());
  cv::Mat1b want(img.size(), uchar(0));
  want(block) = 255;
  const cv::Mat1b got = found[0].mask > 0.5f;
  EXPECT_GT(Iou(got, want), 0.75);
  // Nothing outside the box.
  EXPECT_EQ(cv::countNonZero(got(cv::Rect(0, 0, 32, 128))), 0);
  EXPECT_EQ(det.Detect(img).size(), 1u);
  // Black: the person's score is below 0.5.
  EXPECT_TRUE(det.DetectWithMasks(cv::Mat3b(128, 128, cv::Vec3b(0, 0, 0))).empty());
  // Another class: the class-1 row (whole image, score 0.9) with its own mask plane.
  MaskRcnnOptions o1 = Options(dir / "g.pb");
  o1.person_class = 1;
  MaskRcnnDetector other(o1);
  const auto rows = other.DetectWithMasks(img);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].box.w, 128, 1e-3);
  std::filesystem::remove_all(dir);
}

TEST(MaskRcnnDetector, MissingJunkOrWrongGraphsAreNamed) {
  const auto dir = TempDir("errors");
  try {
    MaskRcnnDetector det(Options(dir / "absent.pb"));
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("absent.pb is missing"), std::string::npos) << m;
    EXPECT_NE(m.find("tf_text_graph_mask_rcnn.py"), std::string::npos) << m;
  }
  WriteFile((dir / "junk.pb").string(), "this is not a graph");
  try {
    MaskRcnnDetector det(Options(dir / "junk.pb"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.pb: OpenCV cannot read this TensorFlow graph"), std::string::npos)
        << e.what();
  }
  TinyMaskRcnnOptions no_outputs;
  no_outputs.with_outputs = false;
  WriteTinyMaskRcnn(dir / "other.pb", no_outputs);
  MaskRcnnDetector det(Options(dir / "other.pb"));
  try {
    det.DetectWithMasks(cv::Mat3b(64, 64, cv::Vec3b(255, 255, 255)));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other.pb: the network failed; a Mask R-CNN graph must have the outputs "
                                         "detection_out_final and detection_masks"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A person standing on the seam: the view at azimuth 180 degrees sees it, and its mask
// comes back as one equirect segment wrapped across the seam.
TEST(DetectMasksInEquirectViews, PersonOnTheSeamIsOneWrappedSegment) {
  const auto dir = TempDir("seam");
  WriteTinyMaskRcnn(dir / "g.pb");
  MaskRcnnDetector det(Options(dir / "g.pb"));
  const int w = 1024, h = 512;
  const EquirectCamera cam(w, h);
  EquirectViewsOptions v;
  v.views = 2;  // azimuths 0 and 180 degrees, not overlapping
  v.view_size = 128;
  const GnomonicCrop view(cam, WrapSymmetric(kPi, 2 * kPi), DegToRad(v.elevation_deg), DegToRad(v.half_fov_deg),
                          v.view_size);
  // White where the view shows its block [48, 72) x [24, 96) (view pixels), which
  // straddles the seam (the view's centre column).
  cv::Mat3b frame(h, w, cv::Vec3b(0, 0, 0));
  cv::Mat1b painted(h, w, uchar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto c = view.FromSource({x, y});
      if (c && c->x() >= 48 && c->x() < 72 && c->y() >= 24 && c->y() < 96) {
        frame(y, x) = cv::Vec3b(255, 255, 255);
        painted(y, x) = 255;
      }
    }
  ASSERT_GT(cv::countNonZero(painted.colRange(0, 8)), 0);
  ASSERT_GT(cv::countNonZero(painted.colRange(w - 8, w)), 0);
  const auto found = DetectMasksInEquirectViews(det, frame, v);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].box.source, "maskrcnn");
  EXPECT_NEAR(std::abs(found[0].box.azimuth), kPi, DegToRad(2));
  EXPECT_TRUE(found[0].mask.wraps());
  EXPECT_GT(Iou(found[0].mask.ToFullImage(), painted), 0.7);
  std::filesystem::remove_all(dir);
}

TEST(AttachMasks, MasksGoToThePersonWhoseJointsTheyHoldAndTheRestStandAlone) {
  const int w = 400, h = 200;
  auto block = [&](int x0, int x1) {  // columns [x0, x1) mod w, rows 20..180
    cv::Mat1b m(h, w, uchar(0));
    for (int x = x0; x < x1; ++x) m.col(((x % w) + w) % w).rowRange(20, 180).setTo(255);
    EquirectMaskedBox e;
    e.mask = WrappedMask::FromFullImage(m, true);
    e.box.source = "maskrcnn";
    return e;
  };
  auto person = [&](double x) {
    DetectedPerson p;
    for (int j = 0; j < 6; ++j) p.pose.joints[j] = {{std::fmod(x + j + w, w), 40.0 + 20 * j}, 0.9};
    return p;
  };
  std::vector<DetectedPerson> people = {person(100), person(396)};  // the second across the seam
  std::vector<EquirectMaskedBox> masks = {block(390, 410), block(90, 110), block(250, 260)};
  masks[0].box.score = 0.9, masks[1].box.score = 0.8, masks[2].box.score = 0.7;
  AttachMasks(&people, masks);
  ASSERT_EQ(people.size(), 3u);
  EXPECT_EQ(people[0].mask.Area(), masks[1].mask.Area());
  EXPECT_TRUE(people[1].mask.wraps());
  EXPECT_EQ(people[2].pose.NumPresent(), 0);  // nobody's joints in it: a segment alone
  EXPECT_EQ(people[2].source, "maskrcnn");
  EXPECT_NEAR(people[2].score, 0.7, 1e-12);
  // Fewer than half of a person's joints inside: not theirs.
  std::vector<DetectedPerson> one = {person(100)};
  AttachMasks(&one, {block(90, 102)});  // holds joints at x 100, 101 only
  ASSERT_EQ(one.size(), 2u);
  EXPECT_TRUE(one[0].mask.empty());
}

// settings.detect with OpenPose on views and Mask R-CNN: the paper's two detectors.
// The painted person on the seam gets OpenPose's joints and Mask R-CNN's segment.
TEST(EquirectFrameDetector, OpenPoseOnViewsWithMaskRcnnSegments) {
  const auto dir = TempDir("paper");
  std::filesystem::create_directories(dir / "models");
  WriteOpenPoseCaffe(dir / "models");
  TinyMaskRcnnOptions m;
  m.mask_gain = 0.0f;  // the mask is the whole box
  m.mask_logit = 10.0f;
  WriteTinyMaskRcnn(dir / "models" / "frozen_inference_graph.pb", m);
  DetectSettings s;
  s.proposers = {"maskrcnn"};
  s.pose_model = "openpose-caffe";
  s.openpose_prototxt = "models/pose_deploy_linevec.prototxt";
  s.openpose_caffemodel = "models/pose_iter_440000.caffemodel";
  s.openpose_input_size = kInput;
  s.maskrcnn_graph = "models/frozen_inference_graph.pb";
  s.maskrcnn_input_size = kMaskRcnnInput;
  const FrameDetectorOptions o =
      DetectorOptionsFromSettings(s, [&](const std::filesystem::path& p) { return dir / p; }, "p.json");
  ASSERT_TRUE(o.maskrcnn.has_value());
  RequireDetectorModels(o);
  const int w = 1024, h = 512;
  const EquirectCamera cam(w, h);
  const GnomonicCrop view(cam, WrapSymmetric(kPi, 2 * kPi), DegToRad(o.views.elevation_deg),
                          DegToRad(o.views.half_fov_deg), kInput);
  const cv::Point cell(11, 11);
  cv::Mat3b frame(h, w, cv::Vec3b(128, 128, 128));
  PaintSpotThroughView(view, cell.x, cell.y, &frame);
  EquirectFrameDetector det(o, {});
  const auto people = det.Detect(frame);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].pose.NumPresent(), kNumJoints);
  ASSERT_FALSE(people[0].mask.empty());
  EXPECT_TRUE(people[0].mask.wraps());
  for (const auto& k : people[0].pose.joints) EXPECT_TRUE(people[0].mask.Contains(k.px.x(), k.px.y()));
  // Without a graph set: what to set and where to get it.
  s.maskrcnn_graph.clear();
  try {
    DetectorOptionsFromSettings(s, [&](const std::filesystem::path& p) { return dir / p; }, "p.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("p.json: settings.detect.maskrcnn_graph is not set"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tf_text_graph_mask_rcnn.py"), std::string::npos) << msg;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panopose
