#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "engine/core/angles.h"
#include "engine/match/assignment.h"
#include "engine/match/stereo_match.h"
#include "engine/segment/segment_stats.h"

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
  // The camera-indexed views of the same assignment and pairs.
  EXPECT_EQ(m.partner(0, 1), 0);
  EXPECT_EQ(m.partner(1, 0), 1);
  EXPECT_EQ(m.partner(1, 1), 0);
  EXPECT_EQ(&m.pair_of(0, 1, 0), &m.pair(1, 0));
  EXPECT_EQ(&m.pair_of(1, 0, 1), &m.pair(1, 0));
  EXPECT_EQ(&m.pair_of(1, 1, 0), &m.pair(0, 1));
}

// A segment whose top row is at the image of `head` (a point on a person's crown).
SegmentFeatures TopAt(const RigCamera& cam, const Eigen::Vector3d& head) {
  const auto px = cam.ProjectWorld(head);
  EXPECT_TRUE(px.has_value());
  SegmentFeatures f;
  f.stats.valid = true;
  f.stats.x = px->x();
  f.stats.top_y = px->y();
  f.stats.theta = ColumnToAzimuth(px->x(), cam.model->width());
  f.stats.iota = 100;
  return f;
}

// MatchSettings::phi_height (ours): each camera's segment top implies the
// person's standing height at the pair's floor point; a pair of two people (one
// near, one far) implies two different heights.
TEST(StereoMatch, HeightAgreementTellsANearFromAFarPerson) {
  const Rig rig = MakeStereo360Rig({});
  const RigCamera &a = rig.cameras[0], &b = rig.cameras[1];
  const Eigen::Vector3d near(0.0, 3.6, 1.7), far(3.0, 9.0, 1.8);
  const SegmentFeatures na = TopAt(a, near), nb = TopAt(b, near), fa = TopAt(a, far), fb = TopAt(b, far);
  EXPECT_NEAR(ImpliedHeight(na, a, near.head<2>()), 1.7, 1e-6);
  EXPECT_NEAR(ImpliedHeight(fb, b, far.head<2>()), 1.8, 1e-6);
  EXPECT_NEAR(HeightAgreementCost(na, a, nb, b, near.head<2>(), 3.0), 0.0, 1e-6);
  // The near person's top in camera a with the far person's in camera b: the rays
  // meet somewhere, and the two heights there disagree.
  MatchSettings with;
  with.phi_height = 3.0;
  const PairCost right = StereoPairCost(na, nb, a, b, {}, with);
  const PairCost wrong = StereoPairCost(na, fb, a, b, {}, with);
  ASSERT_TRUE(std::isfinite(right.total));
  ASSERT_TRUE(std::isfinite(wrong.total));
  EXPECT_NEAR(right.height, 0.0, 1e-6);
  const double ha = ImpliedHeight(na, a, wrong.tri.point), hb = ImpliedHeight(fb, b, wrong.tri.point);
  EXPECT_GT(std::fabs(std::log(ha / hb)), std::log(1.15));
  EXPECT_GT(wrong.height, 0.8);
  EXPECT_LE(wrong.height, 3.0);
  // The tolerance widens with the top row's angular pixel size: the same pair in a
  // quarter-resolution rig costs less.
  Stereo360RigOptions low;
  low.width = 480;
  low.height = 240;
  const Rig small = MakeStereo360Rig(low);
  const PairCost wrong_small = StereoPairCost(TopAt(small.cameras[0], near), TopAt(small.cameras[1], far),
                                              small.cameras[0], small.cameras[1], {}, with);
  EXPECT_LT(wrong_small.height, wrong.height);
  // Off (variant no-height-agreement): eq. 3 as the paper has it.
  MatchSettings off;
  off.phi_height = 0;
  EXPECT_EQ(StereoPairCost(na, fb, a, b, {}, off).height, 0.0);
}

// A segment from the image of `head` (a crown) down to the image of `foot` (the same
// person's lowest visible point), in pixel rows whose edges are those points.
SegmentFeatures SpanAt(const RigCamera& cam, const Eigen::Vector3d& head, const Eigen::Vector3d& foot) {
  const auto top = cam.ProjectWorld(head), bottom = cam.ProjectWorld(foot);
  EXPECT_TRUE(top.has_value() && bottom.has_value());
  SegmentFeatures f;
  f.stats.valid = true;
  f.stats.x = top->x();
  f.stats.top_y = top->y() + 0.5;
  f.stats.bottom_y = bottom->y() - 0.5;
  f.stats.theta = ColumnToAzimuth(top->x(), cam.model->width());
  f.stats.iota = f.stats.bottom_y - f.stats.top_y + 1;
  return f;
}

// MatchSettings::phi_extent (ours): at the pair's floor point each segment spans a
// person's height. Two far people paired across the cameras meet much nearer than
// either, where their spans are a few decimetres; the top rows of far people are near
// the horizon, so the height agreement does not see it.
TEST(StereoMatch, VisibleExtentRejectsAPairOfFarPeopleThatMeetsNearTheCameras) {
  const Rig rig = MakeStereo360Rig({});
  const RigCamera &a = rig.cameras[0], &b = rig.cameras[1];
  // Person 0 at (-9, 9), person 1 at (9, 9): 1.7 m tall, 12-13 m from either camera.
  const Eigen::Vector2d p0(-9.0, 9.0), p1(9.0, 9.0);
  auto person = [&](const RigCamera& cam, const Eigen::Vector2d& p, double foot_z = 0.0) {
    return SpanAt(cam, Eigen::Vector3d(p.x(), p.y(), 1.7), Eigen::Vector3d(p.x(), p.y(), foot_z));
  };
  const SegmentFeatures a0 = person(a, p0), a1 = person(a, p1), b0 = person(b, p0), b1 = person(b, p1);
  EXPECT_NEAR(VisibleExtent(a0, a, p0), 1.7, 1e-6);
  EXPECT_NEAR(VisibleExtent(b1, b, p1), 1.7, 1e-6);
  const MatchSettings with;  // phi_extent 3, [0.5, 2.5] m
  const PairCost right = StereoPairCost(a0, b0, a, b, {}, with);
  ASSERT_TRUE(std::isfinite(right.total));
  EXPECT_NEAR(right.extent, 0.0, 1e-9);
  // Camera a's ray to person 1 and camera b's ray to person 0 cross at (0, 1.5), 2.3 m
  // from each camera, where each segment spans 0.28 m.
  const PairCost crossed = StereoPairCost(a1, b0, a, b, {}, with);
  ASSERT_TRUE(std::isfinite(crossed.total));
  ASSERT_EQ(crossed.tri.status, TriangulationStatus::kOk);
  const double ea = VisibleExtent(a1, a, crossed.tri.point), eb = VisibleExtent(b0, b, crossed.tri.point);
  std::printf("crossed pair at (%.2f, %.2f): spans %.3f / %.3f m, height term %.3f\n", crossed.tri.point.x(),
              crossed.tri.point.y(), ea, eb, crossed.height);
  EXPECT_LT(std::max(ea, eb), 0.5 / 1.5);
  EXPECT_NEAR(crossed.extent, 3.0, 1e-9);
  // The height agreement alone: the two crowns imply about one height there.
  EXPECT_LT(crossed.height, 0.5);
  EXPECT_GT(crossed.total, right.total + 2.5);
  // Both spans too tall is as wrong: the same segments placed 3 times as far.
  EXPECT_NEAR(ExtentPlausibilityCost(a0, a, b0, b, 3.0 * p0, with), 3.0, 1e-9);
  // One camera sees only the head and shoulders (0.4 m: an occluder hides the rest),
  // the other the whole person: a person, no cost.
  const SegmentFeatures a0_occluded = person(a, p0, 1.3);
  EXPECT_NEAR(VisibleExtent(a0_occluded, a, p0), 0.4, 1e-6);
  EXPECT_EQ(ExtentPlausibilityCost(a0_occluded, a, b0, b, p0, with), 0.0);
  // Between free and full: 0.4 m seen by both costs phi x ln(0.5 / 0.4) / ln 1.5.
  const SegmentFeatures b0_occluded = person(b, p0, 1.3);
  EXPECT_NEAR(ExtentPlausibilityCost(a0_occluded, a, b0_occluded, b, p0, with),
              3.0 * std::log(0.5 / 0.4) / std::log(1.5), 1e-6);
  // A segment row without a ray (no span) adds nothing.
  SegmentFeatures nowhere = a0;
  nowhere.stats.top_y = std::nan("");
  EXPECT_EQ(ExtentPlausibilityCost(nowhere, a, b0, b, p0, with), 0.0);
  // Off (variant no-extent): eq. 3 as the paper has it.
  MatchSettings off;
  off.phi_extent = 0;
  EXPECT_EQ(StereoPairCost(a1, b0, a, b, {}, off).extent, 0.0);
  EXPECT_NEAR(StereoPairCost(a1, b0, a, b, {}, off).total, crossed.total - crossed.extent, 1e-9);
}

}  // namespace
}  // namespace panopose
