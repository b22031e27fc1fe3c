#include "engine/track/temporal_cost.h"

#include <algorithm>
#include <cmath>

#include "engine/core/angles.h"

namespace panopose {

double PredictHeight(double iota1, double iota2, int gap1, int gap12, bool literal) {
  // eq. 6 (D)
  if (gap12 <= 0) return iota1;
  const double step = (literal ? (iota2 - iota1) : (iota1 - iota2)) / gap12;
  const double pred = iota1 + step * std::min(gap1, 30);
  return std::max(1.0, pred);
}

double PredictRow(double row1, double row2, int gap1, int gap12) {
  if (gap12 <= 0) return row1;
  return row1 + (row1 - row2) / gap12 * std::min(gap1, 30);
}

double PredictAzimuth(double theta1, double theta2, int gap1, int gap12, bool literal) {
  // eq. 6 (A), with eq. 4 for the velocity
  if (gap12 <= 0) return theta1;
  const double v = (literal ? CircularDistRad(theta2, theta1) : CircularDiffRad(theta1, theta2)) / gap12;
  return WrapRad(theta1 + v * std::min(gap1, 30));
}

double TemporalRejectCost(const TrackSettings& settings) {
  const double t = std::clamp(settings.reject_threshold, 1e-9, 1.0);
  return -std::log(t);
}

TemporalCost TemporalAssociationCost(const SegmentFeatures& s, const BandModel& prev,
                                     const BandModel& first, const TemporalPrediction& pred,
                                     int image_width, const TrackSettings& st,
                                     const TrackInterpretation& interp) {
  // eq. 6
  TemporalCost c;
  const Appearance& a = s.app;
  if (!prev.empty() && !a.empty())
    c.app_prev = st.phi_p * ColRegCost(a.band_hue, a.band_sat, a.band_valid, prev.hue, prev.sat, prev.valid);
  if (!first.empty() && !a.empty())
    c.app_first =
        st.phi_o * ColRegCost(a.band_hue, a.band_sat, a.band_valid, first.hue, first.sat, first.valid);
  const double iota_pred = std::max(1.0, pred.iota);
  if (interp.occlusion_aware_height && pred.has_top && !interp.literal_height_prediction) {
    // eq. 6 (D), occlusion-aware variant: tables and people in front hide the
    // bottom of a body, not its head, so a segment that ends short of the predicted
    // feet is cheap evidence against the match.
    const double full = std::max(1.0, pred.full_iota);
    const double bottom_pred = pred.top + full - 1.0;
    const double dtop = std::fabs(s.stats.top_y - pred.top);
    const double dbot = s.stats.bottom_y - bottom_pred;
    const double bot_cost = dbot >= 0 ? dbot : interp.short_bottom_weight * -dbot;
    c.d = (dtop + bot_cost) / full;
  } else {
    c.d = std::fabs(s.stats.iota - iota_pred) / iota_pred;
  }
  const double dtheta = interp.literal_azimuth_prediction
                            ? std::fabs(s.stats.theta - pred.theta)  // no wrap, as written
                            : CircularDistRad(s.stats.theta, pred.theta);
  c.a = dtheta * image_width / kTwoPi / iota_pred;
  const double widen = std::max(1.0, pred.widen);
  c.total = c.app_prev + c.app_first + (st.phi_d * c.d + st.phi_a * c.a) / widen;
  if (interp.literal_reject) {
    c.rejected = c.total < st.reject_threshold || c.d == 0.0 || c.a == 0.0;
  } else {
    c.rejected = c.total > TemporalRejectCost(st);
  }
  return c;
}

}  // namespace panopose
