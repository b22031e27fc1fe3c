#include "engine/appearance/appearance.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace panopose {
namespace {

cv::Vec3b Hsv(int h_cv, int s, int v) {
  cv::Mat3b px(1, 1, cv::Vec3b(h_cv, s, v)), bgr;
  cv::cvtColor(px, bgr, cv::COLOR_HSV2BGR);
  return bgr(0, 0);
}

// A kappa-high segment whose 4 bands have the given OpenCV hues (0..179).
Appearance Banded(const std::array<int, 4>& hues, int sat, const AppearanceSettings& s, int cols = 8) {
  const int k = s.normalised_height;
  cv::Mat3b bgr(k, cols);
  for (int v = 0; v < k; ++v) bgr.row(v).setTo(Hsv(hues[v * 4 / k], sat, 200));
  return ComputeAppearance(bgr, cv::Mat1b(k, cols, uchar(255)), s);
}

TEST(Appearance, CircularHistogramMedianAcrossZero) {
  int hist[180] = {};
  hist[178] = 3;  // 356 deg
  hist[1] = 2;    // 2 deg
  hist[2] = 2;    // 4 deg
  // Sorted round the circle from the cut: 356, 356, 356, 2, 2, 4, 4 -> median 2 deg.
  EXPECT_DOUBLE_EQ(CircularHistogramMedianDeg(hist, 7), 2.0);
  int h2[180] = {};
  h2[90] = 1;
  EXPECT_DOUBLE_EQ(CircularHistogramMedianDeg(h2, 1), 180.0);
}

TEST(Appearance, ModelsOfAUniformSegment) {
  AppearanceSettings s;
  s.normalised_height = 16;
  const Appearance a = Banded({30, 30, 30, 30}, 255, s);  // hue 60 deg, full saturation
  ASSERT_EQ(a.pixels, 16 * 8);
  double eta = 0, delta = 0;
  for (int k = 0; k < 20; ++k) eta += a.eta[k], delta += a.delta[k];
  EXPECT_NEAR(eta, 1.0, 1e-6);
  EXPECT_NEAR(delta, 1.0, 1e-6);
  for (int b = 0; b < 4; ++b) {
    EXPECT_TRUE(a.band_valid[b]);
    EXPECT_NEAR(a.band_hue[b], 60.0, 2.0);
    EXPECT_NEAR(a.band_sat[b], 255, 1.0);
  }
}

TEST(Appearance, ColGloHandComputed) {
  // Two segments entirely in different, non-adjacent hue bins: every eta and delta
  // differs by its full mass: (1 + 1) + (1 + 1) = 4, times Phi_glo = 2 -> 8.
  AppearanceSettings s;
  s.normalised_height = 16;
  Appearance i, j;
  i.pixels = j.pixels = 1;
  i.eta.assign(20, 0.f);
  i.delta.assign(20, 0.f);
  j.eta = i.eta;
  j.delta = i.delta;
  i.eta[2] = 1;
  i.delta[2] = 1;
  j.eta[10] = 1;
  j.delta[10] = 0.5;
  EXPECT_NEAR(ColGlo(i, j, s), 2.0 * (2.0 + 1.5), 1e-6);
  EXPECT_NEAR(ColGlo(i, i, s), 0.0, 1e-9);
}

TEST(Appearance, ColRegHandComputedWithCircularHue) {
  // Band hues 350 vs 10 degrees: eq. 4 distance 20 (not 340) -> 20/180 per band;
  // saturations 200 vs 149 -> 51/255 = 0.2. Mean over bands: 20/180 + 0.2.
  std::vector<float> hi = {350, 350, 350, 350}, hj = {10, 10, 10, 10};
  std::vector<float> si = {200, 200, 200, 200}, sj = {149, 149, 149, 149};
  std::vector<unsigned char> v(4, 1);
  EXPECT_NEAR(ColRegCost(hi, si, v, hj, sj, v), 20.0 / 180.0 + 0.2, 1e-6);
  // An empty band costs 1 (the midpoint).
  std::vector<unsigned char> v2 = {1, 1, 1, 0};
  EXPECT_NEAR(ColRegCost(hi, si, v, hi, si, v2), 0.25, 1e-6);
}

TEST(Appearance, ColLocIsACostOfDissimilarRows) {
  AppearanceSettings s;
  s.normalised_height = 16;
  const Appearance a = Banded({0, 60, 120, 30}, 200, s);
  const Appearance b = Banded({0, 60, 120, 90}, 200, s);  // last band differs
  EXPECT_NEAR(SimilarRowShare(a, a, s), 1.0, 1e-9);
  EXPECT_NEAR(ColLoc(a, a, s), 0.0, 1e-9);
  EXPECT_NEAR(SimilarRowShare(a, b, s), 0.75, 1e-9);
  EXPECT_NEAR(ColLoc(a, b, s), 3.0 * 0.25, 1e-9);  // Phi_loc = 3
}

TEST(Appearance, SameSegmentCheaperThanDifferentColours) {
  AppearanceSettings s;
  const Appearance a = Banded({0, 60, 120, 30}, 200, s);
  const Appearance a2 = Banded({1, 61, 119, 30}, 190, s, 12);  // slightly off, wider
  const Appearance b = Banded({100, 20, 160, 30}, 200, s);
  EXPECT_LT(Col(a, a2, s).total(), Col(a, b, s).total());
  EXPECT_LT(Col(a, a2, s).total(), 1.0);
}

TEST(Appearance, EmptySegmentHasNeutralCosts) {
  AppearanceSettings s;
  const Appearance e = ComputeAppearance(cv::Mat3b(), cv::Mat1b(), s);
  EXPECT_TRUE(e.empty());
  const Appearance a = Banded({0, 60, 120, 30}, 200, s);
  EXPECT_EQ(Col(a, e, s).total(), 0.0);  // no colour: no evidence
}

}  // namespace
}  // namespace panopose
