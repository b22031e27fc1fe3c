#include "engine/camera/pinhole_camera.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

namespace panopose {
namespace {

PinholeIntrinsics Lens() {
  PinholeIntrinsics in;
  in.fx = 1100;
  in.fy = 1090;
  in.cx = 955;
  in.cy = 541;
  in.dist = {-0.21, 0.07, 0.0009, -0.0006, -0.01};
  return in;
}

TEST(PinholeCamera, AgreesWithCvProjectPoints) {
  const PinholeCamera cam(1920, 1080, Lens());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5), z(1.0, 8.0);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng) * 0.8, z(rng));
  const PinholeIntrinsics in = Lens();
  const cv::Matx33d k(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  const std::vector<double> d(in.dist.begin(), in.dist.end());
  std::vector<cv::Point2d> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, cv_px);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto px = cam.Project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), cv_px[i].x, 1e-6);
    EXPECT_NEAR(px->y(), cv_px[i].y, 1e-6);
  }
}

TEST(PinholeCamera, RoundTripAndBehindCamera) {
  const PinholeCamera cam(1920, 1080, Lens());
  for (double x = 0; x < 1920; x += 97.3)
    for (double y = 0; y < 1080; y += 71.1) {
      const auto b = cam.PixelToBearing({x, y});
      ASSERT_TRUE(b);
      const auto px = cam.Project(*b * 3.0);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), x, 1e-6);
      EXPECT_NEAR(px->y(), y, 1e-6);
    }
  EXPECT_FALSE(cam.Project(Eigen::Vector3d(0, 0, -1)));
  EXPECT_FALSE(cam.Project(Eigen::Vector3d(1, 0, 0)));
}

}  // namespace
}  // namespace panopose
