#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/match/assignment.h"
#include "engine/match/stereo_match.h"

namespace panopose {
namespace {

TEST(Assignment, OptimalNotGreedy) {
  // Greedy takes (0,0)=1 and then (1,1)=10: 11. Optimal: (0,1)+(1,0) = 2+2 = 4.
  CostMatrix c(2, 2);
  c(0, 0) = 1;
  c(0, 1) = 2;
  c(1, 0) = 2;
  c(1, 1) = 10;
  const auto a = SolveAssignment(c, 100);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(a[1], 0);
}

TEST(Assignment, RejectCostLeavesPairsOpen) {
  CostMatrix c(2, 3);
  c(0, 0) = 5;
  c(1, 2) = 0.5;
  const auto a = SolveAssignment(c, 4.0);
  EXPECT_EQ(a[0], -1);  // 5 >= reject
  EXPECT_EQ(a[1], 2);
  EXPECT_EQ(InvertAssignment(a, 3), (std::vector<int>{-1, -1, 1}));
}

TEST(Assignment, EmptyAndForbidden) {
  EXPECT_TRUE(SolveAssignment(CostMatrix(0, 3), 1).empty());
  EXPECT_EQ(SolveAssignment(CostMatrix(2, 0), 1), (std::vector<int>{-1, -1}));
  EXPECT_EQ(SolveAssignment(CostMatrix(2, 2), 1), (std::vector<int>{-1, -1}));  // all forbidden
}

TEST(Assignment, NegativeCostsForceAPair) {
  CostMatrix c(2, 2);
  c(0, 0) = 0.1;
  c(1, 0) = -1e6;  // forced
  c(0, 1) = 3;
  const auto a = SolveAssignment(c, 1e6);
  EXPECT_EQ(a[1], 0);
  EXPECT_EQ(a[0], 1);
}

TEST(ScaleCost, Eq5HandComputed) {
  // rho = 4: T = 2 -> similarity 0.5 -> cost 0.5; T = 8 -> 0.5; T = 4 -> 0.
  EXPECT_NEAR(ScaleCost(2, 4, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(ScaleCost(8, 4, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(ScaleCost(4, 4, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(ScaleCost(1, 4, 2.0), 2.0 * 0.75, 1e-12);
  // Literal: the paper's similarity value itself.
  EXPECT_NEAR(ScaleCost(2, 4, 1.0, true), 0.5, 1e-12);
  EXPECT_NEAR(ScaleCost(4, 4, 1.0, true), 1.0, 1e-12);
  EXPECT_NEAR(ScaleCost(0, 4, 1.0), 1.0, 1e-12);  // degenerate: worst
}

SegmentFeatures At(double theta_deg) {
  SegmentFeatures f;
  f.stats.valid = true;
  f.stats.theta = DegToRad(theta_deg);
  f.stats.iota = 100;
  return f;
}

TEST(StereoMatch, PairsByGeometryAndForbidsImpossibleRays) {
  const Rig rig = MakeStereo360Rig({});  // cameras at x = -1.8 and 1.8 facing +Y
  const RigCamera &a = rig.cameras[0], &b = rig.cameras[1];
  // A person at (0, 3.6): camera a sees it at azimuth +26.57 deg (to its right),
  // camera b at -26.57 deg.
  const double th = RadToDeg(std::atan2(1.8, 3.6));
  const PairCost good = StereoPairCost(At(th), At(-th), a, b, {}, {});
  ASSERT_TRUE(std::isfinite(good.total));
  EXPECT_NEAR(good.tri.point.x(), 0.0, 1e-6);
  EXPECT_NEAR(good.tri.point.y(), 3.6, 1e-6);
  // tau = hypot(1.8, 3.6) = 4.025 -> scale = 1 - 3.6 / 4.025.
  EXPECT_NEAR(good.scale, 1.0 - 3.6 / std::hypot(1.8, 3.6), 1e-6);
  // Rays diverging (a looks left, b looks right): they meet behind the cameras.
  const PairCost bad = StereoPairCost(At(-th), At(th), a, b, {}, {});
  EXPECT_FALSE(std::isfinite(bad.total));
  // Optimal assignment over two people picks the geometrically consistent pairs.
  const double th2 = RadToDeg(std::atan2(3.8, 2.0)), th2b = RadToDeg(std::atan2(0.2, 2.0));
  std::vector<SegmentFeatures> sa = {At(th2), At(th)}, sb = {At(-th), At(th2b)};
  const StereoMatching m = MatchStereo(sa, sb, a, b, {}, {});
  EXPECT_EQ(m.a_to_b[1], 0);
  EXPECT_EQ(m.a_to_b[0], 1);
}

}  // namespace
}  // namespace panopose
