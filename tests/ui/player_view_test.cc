// ViewMapping (ui/player_view.h): roll, zoom and the wrap-aware shifts of overlays (no GL).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ui/app_state.h"
#include "ui/player_view.h"

namespace panopose::ui {
namespace {

constexpr int kW = 960, kH = 480;
const ScreenRect kRect{100.f, 50.f, 800.f, 400.f};

TEST(ViewMapping, UnrolledViewShowsTheWholeImage) {
  const ViewMapping m(kW, kH, kRect, PlayerViewState{});
  EXPECT_FLOAT_EQ(m.ScreenX(0), 100.f);
  EXPECT_FLOAT_EQ(m.ScreenX(kW), 900.f);
  EXPECT_FLOAT_EQ(m.ScreenY(kH), 450.f);
  EXPECT_NEAR(m.ImageX(500.f), 480.0, 1e-3);
  EXPECT_NEAR(m.ImageY(250.f), 240.0, 1e-3);
  EXPECT_FLOAT_EQ(m.scale(), 800.f / kW);
}

TEST(ViewMapping, RollMovesTheSeamAndWrapsImageX) {
  PlayerViewState v;
  v.roll = 0.25f;
  const ViewMapping m(kW, kH, kRect, v);
  EXPECT_FLOAT_EQ(m.u0(), 0.25f);
  EXPECT_FLOAT_EQ(m.u1(), 1.25f);
  EXPECT_NEAR(m.ScreenX(240), 100.f, 1e-3);          // column 240 is now at the left edge
  EXPECT_NEAR(m.ScreenX(0, 1), 100.f + 600.f, 1e-3);  // column 0 follows the seam, 3/4 across
  EXPECT_NEAR(m.ImageX(100.f + 700.f), 120.0, 1e-3);  // wrapped back into [0, W)
}

TEST(ViewMapping, ShapeOnTheSeamIsDrawnOnBothEdges) {
  const ViewMapping m(kW, kH, kRect, PlayerViewState{});
  // A mask box from column 950 to 970 (crosses the seam): the copy at shift 0 shows
  // its left part at the right edge, the copy at shift -1 its right part at the left.
  EXPECT_EQ(m.Shifts(950, 970), (std::vector<int>{-1, 0}));
  EXPECT_EQ(m.Shifts(100, 200), (std::vector<int>{0}));
  PlayerViewState v;
  v.roll = 0.5f;  // now the seam is in the middle; the same box is drawn once
  const ViewMapping r(kW, kH, kRect, v);
  EXPECT_EQ(r.Shifts(950, 970), (std::vector<int>{0}));
  EXPECT_EQ(r.Shifts(100, 200), (std::vector<int>{1}));
}

TEST(ViewMapping, ZoomShowsAWindowClampedVertically) {
  PlayerViewState v;
  v.zoom = 2.f;
  v.pan_y = 0.4f;  // beyond the bottom: clamped so the window stays inside the image
  const ViewMapping m(kW, kH, kRect, v);
  EXPECT_FLOAT_EQ(m.u1() - m.u0(), 0.5f);
  EXPECT_FLOAT_EQ(m.v1(), 1.f);
  EXPECT_FLOAT_EQ(m.v0(), 0.5f);
  EXPECT_FLOAT_EQ(m.scale(), 800.f / (0.5f * kW));
}

TEST(UnwrapNear, ShortestCircularDifference) {
  EXPECT_DOUBLE_EQ(UnwrapNear(5, 955, kW), 965);
  EXPECT_DOUBLE_EQ(UnwrapNear(955, 5, kW), -5);
  EXPECT_DOUBLE_EQ(UnwrapNear(300, 320, kW), 300);
}

TEST(StackLabels, SeparateLabelsStayWhereTheyAre) {
  const std::vector<float> tops = StackLabels({{10, 100, 30, 16}, {60, 90, 30, 16}});
  ASSERT_EQ(tops.size(), 2u);
  EXPECT_FLOAT_EQ(tops[0], 100.f);
  EXPECT_FLOAT_EQ(tops[1], 90.f);
}

TEST(StackLabels, OverlappingLabelsStackUpwardsInOrderOfTheirTops) {
  // Three people side by side: the lowest label keeps its place, the others go
  // above it one by one, 2 px apart; a fourth far to the right is untouched.
  const std::vector<ScreenRect> boxes = {{100, 95, 30, 16}, {110, 100, 30, 16}, {105, 98, 30, 16}, {300, 95, 30, 16}};
  const std::vector<float> tops = StackLabels(boxes, 2.f);
  ASSERT_EQ(tops.size(), 4u);
  EXPECT_FLOAT_EQ(tops[1], 100.f);            // lowest: stays
  EXPECT_FLOAT_EQ(tops[2], 100.f - 18.f);     // next: above it
  EXPECT_FLOAT_EQ(tops[0], 100.f - 36.f);     // then above both
  EXPECT_FLOAT_EQ(tops[3], 95.f);
  for (size_t i = 0; i < 3; ++i)
    for (size_t j = i + 1; j < 3; ++j) EXPECT_GE(std::fabs(tops[i] - tops[j]), 18.f - 1e-4f) << i << " " << j;
}

TEST(StackLabels, ALabelGoesAboveEveryBoxItWouldHit) {
  // The third box moves above the first; the second then has to clear the third's
  // new place, not only its own.
  const std::vector<float> tops = StackLabels({{0, 100, 40, 10}, {0, 85, 40, 10}, {0, 95, 40, 10}}, 2.f);
  EXPECT_FLOAT_EQ(tops[0], 100.f);
  EXPECT_FLOAT_EQ(tops[2], 88.f);
  EXPECT_FLOAT_EQ(tops[1], 76.f);
}

TEST(FitRect, KeepsTheAspectCentred) {
  const ScreenRect r = FitRect(kW, kH, {0, 0, 1000, 300});
  EXPECT_FLOAT_EQ(r.h, 300.f);
  EXPECT_FLOAT_EQ(r.w, 600.f);
  EXPECT_FLOAT_EQ(r.x, 200.f);
}

}  // namespace
}  // namespace panopose::ui
