#include "engine/track/floor_filter.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "engine/geometry/triangulation.h"

namespace panopose {
namespace {

FloorFilterSettings Settings() {
  FloorFilterSettings s;  // 30 fps defaults
  return s;
}

// A walker at constant velocity, triangulated with noise every frame: the filter's
// velocity converges on the truth, far closer than one frame-to-frame difference.
TEST(FloorFilter, ConstantVelocityWalkerFromNoisyPoints) {
  const FloorFilterSettings s = Settings();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.15);
  const Eigen::Vector2d v_true(0.8 / 30.0, 0.0);  // 0.8 m/s along x
  const Eigen::Matrix2d R = 0.15 * 0.15 * Eigen::Matrix2d::Identity();
  FloorFilter f;
  double worst_last_diff = 0;
  Eigen::Vector2d prev;
  for (int n = 0; n < 60; ++n) {
    const Eigen::Vector2d truth = Eigen::Vector2d(-2.0, 4.3) + v_true * n;
    const Eigen::Vector2d z = truth + Eigen::Vector2d(noise(rng), noise(rng));
    if (n > 0) f.Predict(1, s);
    f.UpdatePoint(z, R, s);
    if (n > 0) worst_last_diff = std::max(worst_last_diff, (z - prev - v_true).norm());
    prev = z;
  }
  ASSERT_TRUE(f.initialised);
  // One frame difference is off by ~0.2 m/frame; the filter by < 0.2 m/s.
  EXPECT_GT(worst_last_diff, 0.2);
  EXPECT_LT((f.velocity() - v_true).norm() * 30.0, 0.2);
  EXPECT_LT((f.position() - (Eigen::Vector2d(-2.0, 4.3) + v_true * 59)).norm(), 0.15);
  // Its covariance shrank below the measurement's.
  EXPECT_LT(f.P(0, 0), R(0, 0));
}

// The first point starts the filter at rest with the measurement's covariance.
TEST(FloorFilter, FirstPointStartsTheFilter) {
  const FloorFilterSettings s = Settings();
  FloorFilter f;
  Eigen::Matrix2d R;
  R << 0.04, 0.01, 0.01, 0.09;
  f.UpdatePoint(Eigen::Vector2d(1, 2), R, s);
  EXPECT_TRUE(f.initialised);
  EXPECT_EQ(f.position(), Eigen::Vector2d(1, 2));
  EXPECT_EQ(f.velocity(), Eigen::Vector2d::Zero());
  EXPECT_TRUE((f.P.topLeftCorner<2, 2>().isApprox(R)));
  EXPECT_DOUBLE_EQ(f.P(2, 2), s.initial_speed_sd * s.initial_speed_sd);
  // Prediction grows the uncertainty and moves by the velocity only.
  FloorFilter g = f;
  g.x.tail<2>() = Eigen::Vector2d(0.02, -0.01);
  g.Predict(5, s);
  EXPECT_TRUE(g.position().isApprox(Eigen::Vector2d(1.1, 1.95)));
  const double t5 = g.P.topLeftCorner<2, 2>().trace();
  g.Predict(5, s);
  EXPECT_GT((g.P.topLeftCorner<2, 2>().trace()), t5);
  EXPECT_GT(t5, R.trace());
}

// A ray fixes the point across the ray and leaves it (almost) free along it.
TEST(FloorFilter, RayUpdateMovesThePointOntoTheRayOnly) {
  const FloorFilterSettings s = Settings();
  FloorFilter f;
  f.UpdatePoint(Eigen::Vector2d(0.5, 4.0), 0.3 * 0.3 * Eigen::Matrix2d::Identity(), s);
  const Eigen::Vector2d origin(0, 0), dir(0, 1);  // the ray is the y axis
  f.UpdateRay(origin, dir, 0.01);
  EXPECT_NEAR(f.position().x(), 0.0, 0.01);  // across: onto the ray
  EXPECT_NEAR(f.position().y(), 4.0, 1e-9);  // along: unchanged (no correlation)
  EXPECT_LT(f.P(0, 0), 0.01 * 0.01 * 1.01);
  EXPECT_NEAR(f.P(1, 1), 0.09, 1e-9);
  // Never behind the camera.
  f.x.head<2>() = Eigen::Vector2d(0, -2);
  f.UpdateRay(origin, dir, 0.01);
  EXPECT_GE(f.position().y(), 0.3 - 1e-9);
}

// The speed is clipped to max_speed.
TEST(FloorFilter, SpeedIsClipped) {
  FloorFilterSettings s = Settings();
  s.max_speed = 0.05;
  FloorFilter f;
  const Eigen::Matrix2d R = 1e-6 * Eigen::Matrix2d::Identity();
  f.UpdatePoint(Eigen::Vector2d(0, 0), R, s);
  for (int n = 1; n < 10; ++n) {
    f.Predict(1, s);
    f.UpdatePoint(Eigen::Vector2d(0.5 * n, 0), R, s);  // 15 m/s
  }
  EXPECT_LE(f.velocity().norm(), 0.05 + 1e-12);
}

// The closed-form covariance matches the spread of TriangulateFloorRays under
// azimuth noise (Monte Carlo), and is larger along the depth direction.
TEST(FloorFilter, PointCovarianceMatchesMonteCarlo) {
  const Eigen::Vector2d a(-1.2, 0), b(1.2, 0), p(0.4, 5.0);
  const double sd = 0.01;
  const Eigen::Matrix2d C = FloorPointCovariance(a, b, p, sd);
  std::mt19937 rng(3);
  std::normal_distribution<double> e(0.0, sd);
  const auto rot = [](const Eigen::Vector2d& d, double t) {
    return Eigen::Vector2d(std::cos(t) * d.x() - std::sin(t) * d.y(), std::sin(t) * d.x() + std::cos(t) * d.y());
  };
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  const int N = 20000;
  for (int k = 0; k < N; ++k) {
    const AzimuthTriangulation t = TriangulateFloorRays(a, rot(p - a, e(rng)), b, rot(p - b, e(rng)));
    ASSERT_TRUE(t.ok());
    M += (t.point - p) * (t.point - p).transpose();
  }
  M /= N;
  EXPECT_NEAR(M(0, 0), C(0, 0), 0.05 * C(0, 0));
  EXPECT_NEAR(M(1, 1), C(1, 1), 0.05 * C(1, 1));
  EXPECT_NEAR(M(0, 1), C(0, 1), 0.05 * std::sqrt(C(0, 0) * C(1, 1)));
  EXPECT_GT(C(1, 1), 4 * C(0, 0));  // depth is the weak direction
  // On the baseline the rays are parallel: the fallback.
  EXPECT_TRUE(FloorPointCovariance(a, b, Eigen::Vector2d(0, 0), sd, 2.0).isApprox(4.0 * Eigen::Matrix2d::Identity()));
}

}  // namespace
}  // namespace panopose
