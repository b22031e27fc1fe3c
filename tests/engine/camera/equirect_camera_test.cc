#include "engine/camera/equirect_camera.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace panopose {
namespace {

TEST(EquirectCamera, Eq1Eq2KnownPixels) {
  const EquirectCamera cam(360, 180);
  // Pixel x = 179.5 is the exact image centre: theta = 0.
  EXPECT_NEAR(RadToDeg(cam.XToAzimuth(179.5)), 0.0, 1e-12);
  // The left edge of pixel 0 (x = -0.5) is theta = -180 (eq. 1 with x_paper = 0).
  EXPECT_NEAR(RadToDeg(cam.XToAzimuth(-0.5)), -180.0, 1e-12);
  EXPECT_NEAR(RadToDeg(cam.XToAzimuth(0)), -179.5, 1e-12);
  EXPECT_NEAR(RadToDeg(cam.YToElevation(-0.5)), 90.0, 1e-12);
  EXPECT_NEAR(RadToDeg(cam.YToElevation(89.5)), 0.0, 1e-12);
  EXPECT_NEAR(RadToDeg(cam.YToElevation(179.5)), -90.0, 1e-12);
}

TEST(EquirectCamera, AxesConvention) {
  const EquirectCamera cam(1920, 960);
  const auto fwd = cam.Project(Eigen::Vector3d(5, 0, 0));
  ASSERT_TRUE(fwd);
  EXPECT_NEAR(fwd->x(), 959.5, 1e-9);  // centre column
  EXPECT_NEAR(fwd->y(), 479.5, 1e-9);  // horizon
  const auto right = cam.Project(Eigen::Vector3d(0, -1, 0));  // -Y is the right
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->x(), 1439.5, 1e-9);  // theta = +90
  const auto up = cam.Project(Eigen::Vector3d(1, 0, 1));
  EXPECT_LT(up->y(), 479.5);
}

TEST(EquirectCamera, RoundTripWholeImageWithin1e6Pixels) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1920, 960}, {640, 322}, {37, 19}}) {
    const EquirectCamera cam(w, h);
    std::vector<double> xs = {-0.5, -0.4999, 0.0, 0.25, w / 2.0 - 0.5, w - 1.0, w - 0.5 - 1e-7};
    std::vector<double> ys = {-0.5 + 1e-7, 0.0, 0.3, h / 2.0 - 0.5, h - 1.0, h - 0.5 - 1e-7};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-0.5, w - 0.5), uy(-0.5, h - 0.5);
    for (int i = 0; i < 2000; ++i) {
      xs.push_back(ux(rng));
      ys.push_back(uy(rng));
    }
    for (int j = 0; j < h; j += std::max(1, h / 13)) ys.push_back(j);
    for (double x : xs)
      for (size_t k = 0; k < ys.size(); k += 97) {
        const double y = ys[k];
        const auto b = cam.PixelToBearing({x, y});
        ASSERT_TRUE(b) << x << "," << y;
        EXPECT_NEAR(b->norm(), 1.0, 1e-12);
        const auto px = cam.Project(*b);
        ASSERT_TRUE(px);
        EXPECT_NEAR(cam.WrapDx(px->x(), x), 0.0, 1e-6) << "x=" << x << " y=" << y;
        EXPECT_NEAR(px->y(), y, 1e-6) << "x=" << x << " y=" << y;
        EXPECT_GE(px->x(), -0.5);
        EXPECT_LT(px->x(), w - 0.5);
      }
  }
}

TEST(EquirectCamera, SeamAndPoles) {
  const EquirectCamera cam(1920, 960);
  // Columns 0 and w-1 are neighbours across the seam.
  const auto b0 = *cam.PixelToBearing({0, 479.5});  // the equator
  const auto b1 = *cam.PixelToBearing({1919, 479.5});
  EXPECT_NEAR(std::atan2(b0.cross(b1).norm(), b0.dot(b1)), DegToRad(360.0 / 1920), 1e-12);
  EXPECT_NEAR(cam.PixelDifference({1, 10}, {1918, 10}).x(), 3.0, 1e-9);
  EXPECT_NEAR(cam.PixelDifference({1918, 10}, {1, 10}).x(), -3.0, 1e-9);
  EXPECT_NEAR(cam.WrapX(1920.0), 0.0, 1e-12);
  EXPECT_NEAR(cam.WrapX(-1.0), 1919.0, 1e-12);
  // Exact poles project without NaN.
  const auto n = cam.Project(Eigen::Vector3d(0, 0, 2));
  ASSERT_TRUE(n);
  EXPECT_TRUE(n->allFinite());
  EXPECT_NEAR(n->y(), -0.5, 1e-9);
  const auto s = cam.Project(Eigen::Vector3d(0, 0, -2));
  EXPECT_NEAR(s->y(), 959.5, 1e-9);
  // The centre of the sphere and NaNs cannot be imaged.
  EXPECT_FALSE(cam.Project(Eigen::Vector3d::Zero()));
  EXPECT_FALSE(cam.Project(Eigen::Vector3d(NAN, 0, 0)));
  EXPECT_FALSE(cam.PixelToBearing({10, -1}));
  EXPECT_FALSE(cam.PixelToBearing({10, 960}));
  // x outside [0, w) wraps instead of failing.
  EXPECT_TRUE(cam.PixelToBearing({-100, 10}));
}

TEST(EquirectCamera, TemplatedProjectionMatches) {
  const EquirectCamera cam(1920, 960);
  const double p[3] = {1.0, -2.0, 0.5};
  double theta, phi;
  BearingToAzimuthElevation(p, &theta, &phi);
  const auto px = *cam.Project(Eigen::Vector3d(p[0], p[1], p[2]));
  EXPECT_NEAR(cam.AzimuthToX(theta), px.x(), 1e-9);
  EXPECT_NEAR(cam.ElevationToY(phi), px.y(), 1e-9);
}

}  // namespace
}  // namespace panopose
