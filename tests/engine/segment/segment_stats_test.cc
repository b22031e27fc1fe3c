#include "engine/segment/segment_stats.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/segment/skeleton_segment.h"

namespace panopose {
namespace {

WrappedMask Box(int w, int h, int x0, int y0, int cols, int rows) {
  WrappedMask m;
  m.image_width = w;
  m.image_height = h;
  m.x0 = x0;
  m.y0 = y0;
  m.crop = cv::Mat1b(rows, cols, uchar(255));
  return m;
}

TEST(SegmentStats, EmptyMaskIsInvalid) {
  EXPECT_FALSE(ComputeSegmentStats(WrappedMask{}).valid);
  WrappedMask m = Box(360, 180, 10, 10, 4, 4);
  m.crop.setTo(0);
  EXPECT_FALSE(ComputeSegmentStats(m).valid);
}

TEST(SegmentStats, CentroidAndHeight) {
  // 360 px wide: 1 px per degree; columns 100..109 -> centre column 104.5,
  // theta = (104.5 + 0.5) - 180 = -75 deg (eq. 1).
  const SegmentStats s = ComputeSegmentStats(Box(360, 180, 100, 20, 10, 30));
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(RadToDeg(s.theta), -75.0, 1e-9);
  EXPECT_NEAR(s.x, 104.5, 1e-9);
  EXPECT_EQ(s.iota, 30);
  EXPECT_EQ(s.top_y, 20);
  EXPECT_EQ(s.bottom_y, 49);
  EXPECT_EQ(s.area, 300);
}

TEST(SegmentStats, StraddlingTheSeamIsOneSegmentCentredOnTheSeam) {
  // Columns 355..359 and 0..4: the circular mean is the seam (theta = -180 deg),
  // where a linear mean would say column 179.5 (the opposite side).
  const SegmentStats s = ComputeSegmentStats(Box(360, 180, 355, 0, 10, 5));
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(CircularDistDeg(RadToDeg(s.theta), 180.0), 0.0, 1e-9);
  EXPECT_NEAR(CircularDist(s.x, -0.5, 360), 0.0, 1e-9);
}

TEST(SegmentStats, NormalisedToKappaWithProportionalWidth) {
  cv::Mat3b image(180, 360, cv::Vec3b(10, 20, 30));
  const NormalisedSegment n = NormaliseSegment(image, Box(360, 180, 355, 10, 20, 64), 32);
  EXPECT_EQ(n.bgr.rows, 32);
  EXPECT_EQ(n.bgr.cols, 10);  // 20 * 32 / 64
  EXPECT_EQ(n.mask.rows, 32);
  EXPECT_EQ(cv::countNonZero(n.mask), 320);
  EXPECT_EQ(n.bgr(5, 5), cv::Vec3b(10, 20, 30));
}

TEST(SegmentStats, NormaliseRejectsMismatchedImage) {
  cv::Mat3b image(100, 200);
  EXPECT_THROW(NormaliseSegment(image, Box(360, 180, 0, 0, 4, 4), 32), std::exception);
}

Pose2D StandingPose(double x, double y_top, double scale) {
  Pose2D p;
  auto set = [&](int j, double dx, double dy) {
    p.joints[j].px = Eigen::Vector2d(x + dx * scale, y_top + dy * scale);
    p.joints[j].confidence = 0.9;
  };
  set(kNose, 0, 0.1);
  set(kNeck, 0, 0.3);
  set(kRShoulder, -0.2, 0.3);
  set(kLShoulder, 0.2, 0.3);
  set(kRElbow, -0.25, 0.55);
  set(kLElbow, 0.25, 0.55);
  set(kRWrist, -0.25, 0.8);
  set(kLWrist, 0.25, 0.8);
  set(kRHip, -0.12, 0.9);
  set(kLHip, 0.12, 0.9);
  set(kRKnee, -0.12, 1.3);
  set(kLKnee, 0.12, 1.3);
  set(kRAnkle, -0.12, 1.7);
  set(kLAnkle, 0.12, 1.7);
  return p;
}

TEST(SkeletonSegment, BodyShapedRegionAroundTheLimbs) {
  const Pose2D pose = StandingPose(400, 100, 100);
  const auto m = SegmentFromPose(pose, 960, 480);
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->wraps());
  for (int j : {kNeck, kRHip, kLKnee, kRAnkle, kLWrist}) EXPECT_TRUE(m->Contains(pose.joints[j].px.x(), pose.joints[j].px.y())) << j;
  EXPECT_FALSE(m->Contains(400, 400));  // well below the feet
  EXPECT_FALSE(m->Contains(300, 150));  // beside the person
  const SegmentStats s = ComputeSegmentStats(*m);
  EXPECT_NEAR(s.x, 400, 3);
  EXPECT_GT(s.iota, 170);  // covers head to feet
}

TEST(SkeletonSegment, WrapsAtTheSeam) {
  Pose2D pose = StandingPose(0, 100, 100);
  for (auto& k : pose.joints)
    if (k.present() && k.px.x() < 0) k.px.x() += 960;  // the left half sits at the right edge
  const auto m = SegmentFromPose(pose, 960, 480);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->wraps());
  EXPECT_TRUE(m->Contains(2, 150));
  EXPECT_TRUE(m->Contains(957, 150));
  const SegmentStats s = ComputeSegmentStats(*m);
  EXPECT_LT(CircularDist(s.x, 0.0, 960), 3.0);
}

TEST(SkeletonSegment, TooFewJointsGiveNothing) {
  Pose2D pose;
  pose.joints[kNeck] = {Eigen::Vector2d(10, 10), 0.9};
  EXPECT_FALSE(SegmentFromPose(pose, 960, 480).has_value());
}

}  // namespace
}  // namespace panopose
