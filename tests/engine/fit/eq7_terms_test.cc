#include "engine/fit/eq7_terms.h"

#include <gtest/gtest.h>

namespace panopose {
namespace {

CameraProjector Equirect(int w, int h) {
  CameraProjector c;
  c.kind = CameraModelKind::kEquirect;
  c.width = w, c.height = h;
  return c;
}

TEST(Eq7, ObjectiveIsSumOfPoweredTerms) {
  // eq. 7 by hand: 1^2 + 2^2 + 3^2 = 14; s = 0.5: 1 + sqrt 2 + sqrt 3.
  EXPECT_DOUBLE_EQ(Eq7Objective({1, 2, 3}, 2.0), 14.0);
  EXPECT_NEAR(Eq7Objective({1, 2, 3}, 0.5), 1 + std::sqrt(2.0) + std::sqrt(3.0), 1e-12);
}

TEST(Eq7, MotionTargetAddsMeanMotion) {
  const Eigen::Vector2d t = MotionTarget({100, 50}, {3, -1});
  EXPECT_DOUBLE_EQ(t.x(), 103);
  EXPECT_DOUBLE_EQ(t.y(), 49);
}

TEST(Eq7, AccelerationTargetContinuesVelocityAcrossTheSeam) {
  const CameraProjector cam = Equirect(1920, 960);
  // r'' = 1910 and r' = 5: moved +15 px across the seam (eq. 4), so r = 20.
  const Eigen::Vector2d t = AccelerationTarget(cam, {1910, 100}, {5, 104});
  EXPECT_DOUBLE_EQ(t.x(), 20);
  EXPECT_DOUBLE_EQ(t.y(), 108);
  // The residual of a prediction at 1915 against a target at 20 is 25 px, not -1895.
  const Eigen::Vector2d r = cam.Difference({20, 0}, {1915, 0});
  EXPECT_DOUBLE_EQ(r.x(), 25);
}

TEST(Eq7, MeanJointMotionWrapsAndSkipsGaps) {
  const CameraProjector cam = Equirect(1000, 500);
  Pose2D a, b, c;
  a.joints[kNeck] = {{990, 10}, 1};
  b.joints[kNeck] = {{4, 12}, 1};  // +14 across the seam
  c.joints[kNeck] = {{10, 12}, 1};  // +6
  a.joints[kNose] = {{5, 5}, 1};
  c.joints[kNose] = {{500, 5}, 1};  // never in consecutive frames
  const auto psi = MeanJointMotion(cam, {&a, &b, nullptr, &c}, 0.1);
  EXPECT_NEAR(psi[kNeck].x(), 14, 1e-12);  // only a->b counts (b->null, null->c skipped)
  EXPECT_NEAR(psi[kNeck].y(), 2, 1e-12);
  EXPECT_EQ(psi[kNose], Eigen::Vector2d::Zero());
  const auto psi2 = MeanJointMotion(cam, {&a, &b, &c}, 0.1);
  EXPECT_NEAR(psi2[kNeck].x(), 10, 1e-12);
  EXPECT_NEAR(psi2[kNeck].y(), 1, 1e-12);
}

TEST(ResidualShaping, HandComputedCosts) {
  ResidualShaping sq;  // s = 2, no robust loss: plain least squares
  EXPECT_DOUBLE_EQ(sq.Cost(25, 2.0), 50);
  ResidualShaping cauchy;
  cauchy.robust_px = 10;  // b = 100
  EXPECT_NEAR(cauchy.Cost(25, 1.0), 100 * std::log(1.25), 1e-9);
  ResidualShaping half;
  half.s = 0.5;  // (z + 1)^0.25 - 1
  EXPECT_NEAR(half.Cost(80, 1.0), std::pow(81.0, 0.25) - 1, 1e-12);
  EXPECT_NEAR(half.Cost(0, 1.0), 0, 1e-12);
  // Near zero the shaped residual is smooth: cost ~ (s/2) eps^(s-2) z.
  EXPECT_NEAR(half.Cost(1e-8, 1.0) / 1e-8, 0.25, 1e-6);
}

}  // namespace
}  // namespace panopose
