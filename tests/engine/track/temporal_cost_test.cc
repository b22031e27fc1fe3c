#include "engine/track/temporal_cost.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/angles.h"

namespace panopose {
namespace {

TEST(TemporalCost, PredictionsConstantVelocityAndLiteral) {
  // Heights 100 (n-2) then 110 (n-1): ours predicts 120, the paper's literal
  // reversed difference predicts 100.
  EXPECT_DOUBLE_EQ(PredictHeight(110, 100, 1, 1, false), 120);
  EXPECT_DOUBLE_EQ(PredictHeight(110, 100, 1, 1, true), 100);
  // Azimuth moving left across the seam: -179 deg (n-2) -> 179 deg (n-1): signed
  // velocity -2 deg, prediction 177 deg. Literal adds the unsigned 2 deg: -179.
  const double ours = PredictAzimuth(DegToRad(179), DegToRad(-179), 1, 1, false);
  EXPECT_NEAR(RadToDeg(ours), 177.0, 1e-9);
  const double lit = PredictAzimuth(DegToRad(179), DegToRad(-179), 1, 1, true);
  EXPECT_NEAR(CircularDistDeg(RadToDeg(lit), -179.0), 0.0, 1e-9);
  // Frame gaps scale the step.
  EXPECT_DOUBLE_EQ(PredictHeight(110, 100, 3, 2, false), 125);
}

TEST(TemporalCost, Eq6HandComputed) {
  TrackSettings st;  // Phi_P = Phi_O = 2, Phi_D = 1, Phi_A = 2
  SegmentFeatures s;
  s.stats.valid = true;
  s.stats.iota = 110;
  s.stats.theta = DegToRad(-179.0);
  s.app.pixels = 1;
  s.app.band_hue = {10, 10, 10, 10};
  s.app.band_sat = {100, 100, 100, 100};
  s.app.band_valid = {1, 1, 1, 1};
  BandModel prev{{10, 10, 10, 10}, {100, 100, 100, 100}, {1, 1, 1, 1}};
  BandModel first{{28, 28, 28, 28}, {100, 100, 100, 100}, {1, 1, 1, 1}};  // 18 deg away
  TemporalPrediction pred;
  pred.iota = 100;
  pred.theta = DegToRad(179.0);  // 2 deg away across the seam
  const int width = 3600;        // 10 px per degree: 20 px
  const TemporalCost c = TemporalAssociationCost(s, prev, first, pred, width, st);
  EXPECT_NEAR(c.app_prev, 0.0, 1e-9);
  EXPECT_NEAR(c.app_first, 2.0 * 18.0 / 180.0, 1e-6);
  EXPECT_NEAR(c.d, 0.1, 1e-9);         // |110 - 100| / 100
  EXPECT_NEAR(c.a, 20.0 / 100.0, 1e-6);  // 20 px / 100 px
  EXPECT_NEAR(c.total, 0.2 + 0.1 + 2 * 0.2, 1e-6);
  EXPECT_NEAR(TemporalRejectCost(st), -std::log(0.6), 1e-12);
  EXPECT_TRUE(c.rejected);  // 0.7 > 0.51
  // Widening (after missed frames) divides the position terms only.
  pred.widen = 2.0;
  const TemporalCost w = TemporalAssociationCost(s, prev, first, pred, width, st);
  EXPECT_NEAR(w.total, 0.2 + (0.1 + 0.4) / 2, 1e-6);
  EXPECT_FALSE(w.rejected);
}

TEST(TemporalCost, LiteralRejectRejectsPerfectMatches) {
  TrackSettings st;
  SegmentFeatures s;
  s.stats.valid = true;
  s.stats.iota = 100;
  s.stats.theta = 0.3;
  TemporalPrediction pred;
  pred.iota = 100;
  pred.theta = 0.3;
  TrackInterpretation lit;
  lit.literal_reject = true;
  EXPECT_TRUE(TemporalAssociationCost(s, {}, {}, pred, 1000, st, lit).rejected);  // D == 0
  EXPECT_FALSE(TemporalAssociationCost(s, {}, {}, pred, 1000, st).rejected);
}

TEST(TemporalCost, OcclusionAwareHeightVariantHandComputed) {
  TrackSettings st;
  TrackInterpretation oa;
  oa.occlusion_aware_height = true;  // short_bottom_weight 0.25
  TemporalPrediction pred;
  pred.iota = 100;
  pred.theta = 0.3;
  pred.has_top = true;
  pred.top = 200;        // predicted body: rows 200..299
  pred.full_iota = 100;
  SegmentFeatures s;
  s.stats.valid = true;
  s.stats.theta = 0.3;
  // Legs hidden: rows 202..261 (top 2 px off, bottom 38 px short).
  s.stats.top_y = 202;
  s.stats.bottom_y = 261;
  s.stats.iota = 60;
  const TemporalCost c = TemporalAssociationCost(s, {}, {}, pred, 1000, st, oa);
  EXPECT_NEAR(c.d, (2 + 0.25 * 38) / 100.0, 1e-12);
  // The paper's D on the same segment: |60 - 100| / 100.
  EXPECT_NEAR(TemporalAssociationCost(s, {}, {}, pred, 1000, st).d, 0.4, 1e-12);
  // A bottom beyond the predicted feet costs in full: rows 200..319.
  s.stats.top_y = 200;
  s.stats.bottom_y = 319;
  s.stats.iota = 120;
  EXPECT_NEAR(TemporalAssociationCost(s, {}, {}, pred, 1000, st, oa).d, 0.2, 1e-12);
  // Without a top-row prediction the variant falls back to the paper's D.
  pred.has_top = false;
  EXPECT_NEAR(TemporalAssociationCost(s, {}, {}, pred, 1000, st, oa).d, 0.2, 1e-12);
}

}  // namespace
}  // namespace panopose
