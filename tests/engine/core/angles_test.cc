#include "engine/core/angles.h"

#include <gtest/gtest.h>

namespace panopose {
namespace {

TEST(Angles, Eq4HandComputedCasesAroundTheSeam) {
  // eq. 4 with the signed fix: the candidate of smallest magnitude.
  EXPECT_DOUBLE_EQ(CircularDiffDeg(170, -170), -20);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(-170, 170), 20);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(10, 0), 10);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(0, 10), -10);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(179.5, -179.5), -1);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(-180, 180), 0);
  EXPECT_DOUBLE_EQ(CircularDiffDeg(90, -90), -180);  // the antipode maps into [-180, 180)
  EXPECT_DOUBLE_EQ(CircularDistDeg(90, -90), 180);
  EXPECT_DOUBLE_EQ(CircularDistDeg(-135, 135), 90);
  EXPECT_DOUBLE_EQ(CircularDistDeg(725, 5), 0);
}

TEST(Angles, PapersLiteralMinWouldBeWrong) {
  // The paper's |min(sigma_1, sigma_2)|: sigma_1 = 10, sigma_2 = -350 -> 350.
  const double s1 = 10 - 0, s2 = s1 > 0 ? s1 - 360 : s1 + 360;
  EXPECT_DOUBLE_EQ(std::fabs(std::min(s1, s2)), 350);
  EXPECT_DOUBLE_EQ(CircularDistDeg(10, 0), 10);  // ours
}

TEST(Angles, WrapRanges) {
  EXPECT_DOUBLE_EQ(WrapDeg(180), -180);
  EXPECT_DOUBLE_EQ(WrapDeg(-180), -180);
  EXPECT_DOUBLE_EQ(WrapDeg(540), -180);
  EXPECT_DOUBLE_EQ(WrapDeg(-190), 170);
  EXPECT_NEAR(WrapRad(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(WrapPositive(-1, 180), 179);
  EXPECT_DOUBLE_EQ(WrapPositive(0, 180), 0);
  for (double a = -1000; a < 1000; a += 0.37) {
    const double w = WrapDeg(a);
    EXPECT_GE(w, -180);
    EXPECT_LT(w, 180);
  }
  EXPECT_EQ(WrapDeg(NAN), 0);  // never NaN out
}

TEST(Angles, HueDistanceUsesItsOwnPeriod) {
  // OpenCV 8-bit hue has period 180.
  EXPECT_DOUBLE_EQ(CircularDist(175, 5, 180), 10);
  EXPECT_DOUBLE_EQ(CircularDiff(5, 175, 180), 10);
}

TEST(Angles, CircularMeanAcrossTheSeam) {
  EXPECT_NEAR(std::fabs(CircularMean({179, -179}, 360)), 180, 1e-9);
  EXPECT_NEAR(CircularMean({170, -150}, 360), -170, 1e-9);
  EXPECT_NEAR(CircularMean({10, 20, 30}, 360), 20, 1e-9);
  EXPECT_NEAR(CircularMean({0, 90}, 360, {3, 1}), RadToDeg(std::atan2(1, 3)), 1e-9);
  EXPECT_EQ(CircularMean({}, 360, {}, 42), 42);
  EXPECT_EQ(CircularMean({0, 180}, 360, {}, 7), 7);  // no resultant
}

TEST(Angles, CircularMedian) {
  EXPECT_DOUBLE_EQ(CircularMedian({178, -179, -175, 176, 0.5}, 360), 178);
  EXPECT_DOUBLE_EQ(CircularMedian({}, 360, -1), -1);
}

}  // namespace
}  // namespace panopose
