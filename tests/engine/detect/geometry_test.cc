// Crops, angular boxes, proposals and PCK: pure geometry, no model files needed.
#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/detect/background_proposer.h"
#include "engine/detect/blazepose.h"
#include "engine/detect/crop_view.h"
#include "engine/detect/pck.h"
#include "engine/detect/proposals.h"

namespace panopose {
namespace {

TEST(GnomonicCrop, CentreMapsToTheBearingAndRoundTrips) {
  const EquirectCamera cam(1920, 960);
  const GnomonicCrop crop(cam, DegToRad(170.0), DegToRad(-20.0), DegToRad(30.0), 256);
  const Eigen::Vector2d centre(127.5, 127.5);
  const Eigen::Vector2d src = *crop.ToSource(centre);
  EXPECT_NEAR(cam.XToAzimuth(src.x()), DegToRad(170.0), 1e-9);
  EXPECT_NEAR(cam.YToElevation(src.y()), DegToRad(-20.0), 1e-9);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(3, 250), Eigen::Vector2d(200, 10), Eigen::Vector2d(255, 255)}) {
    const Eigen::Vector2d back = *crop.FromSource(*crop.ToSource(p));
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-6);
  }
  // The middle of the right edge lies half_fov to the right (larger azimuth).
  const Eigen::Vector3d b = crop.CropToBearing({255.5, 127.5});
  EXPECT_NEAR(std::acos(b.dot(AzimuthElevationToBearing(DegToRad(170.0), DegToRad(-20.0)))), DegToRad(30.0), 1e-9);
}

TEST(GnomonicCrop, ViewAcrossTheSeamRendersBothSidesAndMasksWrap) {
  const EquirectCamera cam(400, 200);
  cv::Mat3b img(200, 400, cv::Vec3b(0, 0, 0));
  img(cv::Rect(0, 0, 200, 200)) = cv::Vec3b(0, 0, 255);    // left half red
  img(cv::Rect(200, 0, 200, 200)) = cv::Vec3b(255, 0, 0);  // right half blue
  const GnomonicCrop crop(cam, -kPi, 0.0, DegToRad(20.0), 64);  // looking at the seam
  const cv::Mat3b view = crop.Render(img);
  EXPECT_EQ(view(32, 5), cv::Vec3b(255, 0, 0));   // left of the view: right edge of the image
  EXPECT_EQ(view(32, 58), cv::Vec3b(0, 0, 255));  // right of the view: left edge
  cv::Mat1f full(64, 64, 1.0f);
  const WrappedMask m = crop.MaskToSource(full, 0.5);
  EXPECT_TRUE(m.wraps());
  EXPECT_TRUE(m.Contains(0, 100));
  EXPECT_TRUE(m.Contains(399, 100));
  EXPECT_FALSE(m.Contains(200, 100));
}

TEST(AffineCrop, MapsAndMasks) {
  const AffineCrop crop({100, 50}, 64, 256, 320, 240);
  EXPECT_NEAR((*crop.ToSource({127.5, 127.5}) - Eigen::Vector2d(100, 50)).norm(), 0, 1e-9);
  EXPECT_NEAR((*crop.FromSource({116, 50}) - Eigen::Vector2d(127.5 + 64, 127.5)).norm(), 0, 1e-9);
  cv::Mat1f m(256, 256, 0.0f);
  m(cv::Rect(0, 0, 128, 256)) = 1.0f;
  const WrappedMask w = crop.MaskToSource(m, 0.5);
  EXPECT_NEAR(w.Area(), 32 * 64, 2 * 64 + 2);  // up to one edge row and column
}

TEST(AngularBox, PixelRoundTripAndSeamIou) {
  const EquirectCamera cam(1000, 500);
  const PixelBox p{980, 100, 40, 150, 0.9};  // crosses the seam
  const AngularBox a = AngularBoxFromPixels(cam, p);
  EXPECT_NEAR(a.azimuth, -kPi, 1e-9);
  const PixelBox q = PixelsFromAngularBox(cam, a);
  EXPECT_NEAR(q.x, 980, 1e-6);
  EXPECT_NEAR(q.w, 40, 1e-6);
  EXPECT_NEAR(q.h, 150, 1e-6);
  AngularBox b = a;
  b.azimuth = WrapRad(a.azimuth + a.half_width);  // half overlapping, other side of the seam
  EXPECT_NEAR(AngularIou(a, b), 1.0 / 3.0, 1e-9);
  b.score = 0.5;
  EXPECT_EQ(SuppressOverlaps({a, b}, 0.3).size(), 1u);
  EXPECT_EQ(SuppressOverlaps({a, b}, 0.4).size(), 2u);
}

TEST(WrappedComponents, BlobOnTheSeamIsOne) {
  cv::Mat1b m(50, 100, uchar(0));
  m(cv::Rect(0, 10, 5, 20)) = 255;
  m(cv::Rect(96, 12, 4, 20)) = 255;
  m(cv::Rect(40, 10, 5, 5)) = 255;
  const auto c = WrappedComponents(m);
  ASSERT_EQ(c.size(), 2u);
  int wrapped = 0;
  for (const auto& w : c) wrapped += w.wraps();
  EXPECT_EQ(wrapped, 1);
}

TEST(BackgroundProposer, FindsAWalkerAcrossTheSeam) {
  std::vector<cv::Mat> samples;
  for (int i = 0; i < 5; ++i) {
    cv::Mat3b f(240, 480, cv::Vec3b(90, 100, 110));
    if (i < 2) f(cv::Rect(100 + 50 * i, 100, 12, 60)) = cv::Vec3b(20, 20, 200);  // moving: not background
    samples.push_back(f);
  }
  BackgroundProposer bg(samples);
  cv::Mat3b frame(240, 480, cv::Vec3b(90, 100, 110));
  frame(cv::Rect(0, 110, 10, 70)) = cv::Vec3b(20, 200, 20);
  frame(cv::Rect(474, 110, 6, 70)) = cv::Vec3b(20, 200, 20);
  const auto boxes = bg.Process(frame);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_LT(std::abs(WrapRad(boxes[0].azimuth + kPi)), DegToRad(5.0));
  EXPECT_LT(boxes[0].elevation_bottom, 0.0);
}

TEST(BlazePoseMapping, LandmarksToCoco18) {
  BlazePoseResult r;
  for (int i = 0; i < kBlazePoseLandmarks; ++i) r.landmarks[i] = {Eigen::Vector2d(i, 2 * i), 0.9, 0.9};
  r.landmarks[16].presence = 0.1;  // right wrist outside the crop
  r.pose_score = 0.8;
  const Pose2D p = BlazePoseToCoco18(r, {});
  EXPECT_EQ(p.joints[kRShoulder].px, Eigen::Vector2d(12, 24));
  EXPECT_EQ(p.joints[kLAnkle].px, Eigen::Vector2d(27, 54));
  EXPECT_EQ(p.joints[kREye].px, Eigen::Vector2d(5, 10));
  EXPECT_EQ(p.joints[kNeck].px, Eigen::Vector2d(11.5, 23));
  EXPECT_FALSE(p.joints[kRWrist].present());
  EXPECT_EQ(p.NumPresent(), 17);
}

TEST(Pck, MatchedAndUnmatched) {
  PckPerson t;
  t.box = {0, 0, 50, 100};
  for (int j = 0; j < kNumJoints; ++j) t.truth.joints[j] = {Eigen::Vector2d(j, j), 1.0};
  Pose2D good = t.truth, bad = t.truth;
  for (int j = 0; j < 8; ++j) bad.joints[j].px += Eigen::Vector2d(30, 0);  // 30 > 0.2 x 100
  EXPECT_DOUBLE_EQ(PckMatched({t}, {good}, 0.2, PckReference::kBoxSize).Value(), 1.0);
  const PckResult r = PckMatched({t}, {bad}, 0.2, PckReference::kBoxSize);
  EXPECT_EQ(r.counted, 17);  // the neck is not counted
  EXPECT_EQ(r.correct, 17 - 7);
  EXPECT_DOUBLE_EQ(PckMatched({t}, {std::nullopt}, 0.2, PckReference::kBoxSize).Value(), 0.0);
  EXPECT_DOUBLE_EQ(PckUnmatched({t, t}, {bad, good}, 0.2, PckReference::kBoxSize).Value(), (17.0 + 10.0) / 34.0);
}

}  // namespace
}  // namespace panopose
