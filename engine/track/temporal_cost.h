// Temporal association cost of the paper's section 3.2 (eq. 6) and its predictions.
// All values are COSTS (lower is better); docs/tracking.md records the reading.
#pragma once

#include <vector>

#include "engine/match/segment_features.h"
#include "engine/session/settings.h"

namespace panopose {

// The paper's formulas taken literally, for the ablation table (default: ours).
struct TrackInterpretation {
  bool literal_height_prediction = false;  // D predicts iota_{n-2} (reversed difference)
  bool literal_azimuth_prediction = false;  // A adds the UNSIGNED sigma(theta_{n-2}, theta_{n-1})
  bool literal_reject = false;  // reject F < threshold, or D == 0, or A == 0
  // Tried, not the default (variant `occlusion-aware-height`; it lost 5-12 points on
  // seminar-room and outdoor-6, docs/tracking.md): D compares the segment's top row
  // and its bottom row with their predictions instead of the total height, and a
  // bottom that ends ABOVE the predicted full body (legs hidden by a table or another
  // person) costs only `short_bottom_weight` per pixel.
  bool occlusion_aware_height = false;
  double short_bottom_weight = 0.25;
};

// A band model kept per track and camera (col_reg needs only the bands).
struct BandModel {
  std::vector<float> hue, sat;
  std::vector<unsigned char> valid;
  bool empty() const { return hue.empty(); }
  static BandModel From(const Appearance& a) { return {a.band_hue, a.band_sat, a.band_valid}; }
};

// eq. 6, D's prediction: constant velocity iota_{n-1} + (iota_{n-1} - iota_{n-2}),
// scaled to the frame gap; literal: the paper's iota_{n-1} + (iota_{n-2} - iota_{n-1}).
// gap1 = n - (frame of iota_{n-1}), gap12 = (frame of iota_{n-1}) - (frame of iota_{n-2}).
double PredictHeight(double iota1, double iota2, int gap1, int gap12, bool literal);
// eq. 6, A's prediction (radians, wrapped): theta_{n-1} + signed circular velocity;
// literal: theta_{n-1} + sigma(theta_{n-2}, theta_{n-1}) (always adds a positive step).
double PredictAzimuth(double theta1, double theta2, int gap1, int gap12, bool literal);

struct TemporalCost {
  double app_prev = 0, app_first = 0;  // Phi_P col_reg(s_n, s_{n-1}), Phi_O col_reg(s_n, s_0)
  double d = 0, a = 0;                 // unweighted D and A (fractions of the person's height)
  double total = 0;                    // F of eq. 6
  bool rejected = false;
};

struct TemporalPrediction {
  double theta = 0;     // radians
  double iota = 0;      // pixels
  double widen = 1.0;   // position terms are divided by this (uncertainty after misses)
  // Occlusion-aware D: predicted top row and unoccluded ("full") height, pixels.
  bool has_top = false;
  double top = 0;
  double full_iota = 0;
};

// Constant-velocity prediction of a row (no clamp), scaled to the frame gaps.
double PredictRow(double row1, double row2, int gap1, int gap12);

// eq. 6: F = Phi_P col_reg(s_n, s_{n-1}) + Phi_O col_reg(s_n, s_0) + Phi_D D + Phi_A A with
//   D = |iota_n - iota_pred| / iota_pred (the paper's, the default), or, occlusion-aware
//       (variant, when the prediction has a top row): (|top - top_pred| + b) / full_pred with
//       b = bottom - bottom_pred below the predicted full body and
//       short_bottom_weight * (bottom_pred - bottom) above it,
//   A = sigma(theta_n, theta_pred) (eq. 4) in pixels / iota_pred.
// Rejected (ours): exp(-F) < reject_threshold, i.e. F > -ln(reject_threshold).
TemporalCost TemporalAssociationCost(const SegmentFeatures& s, const BandModel& prev,
                                     const BandModel& first, const TemporalPrediction& pred,
                                     int image_width, const TrackSettings& settings,
                                     const TrackInterpretation& interp = {});

// The cost gate of the rejection rule (ours): -ln(reject_threshold).
double TemporalRejectCost(const TrackSettings& settings);

}  // namespace panopose
