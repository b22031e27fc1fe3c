// The colour models of section 3.1, computed on a segment normalised to height
// kappa (segment_stats.h), and the three colour costs col_glo, col_reg, col_loc.
//
// Units: hue in degrees [0, 360) (OpenCV's 8-bit hue times 2; circular, eq. 4),
// saturation 0..255. Every function here returns a COST (lower = more alike);
// docs/tracking.md records how each of the paper's terms became one.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "engine/data/wrapped_mask.h"
#include "engine/session/settings.h"

namespace panopose {

struct Appearance {
  // Global histogram over B hue bins: eta[k] = share of the segment's pixels in
  // bin k (sums to 1); delta[k] = share of the segment's saturation mass in bin k
  // (sum over the bin's pixels of sat/255, divided by the pixel count). Pixels are
  // split linearly between the two nearest bins, circularly.
  std::vector<float> eta, delta;
  // b horizontal bands, top to bottom: circular median hue and median saturation.
  std::vector<float> band_hue, band_sat;
  std::vector<unsigned char> band_valid;
  // kappa rows of the normalised segment: circular median hue and median saturation.
  std::vector<float> row_hue, row_sat;
  std::vector<unsigned char> row_valid;
  int pixels = 0;  // foreground pixels of the normalised segment
  bool empty() const { return pixels == 0; }
};

// From a normalised segment (BGR + 0/255 mask of kappa rows).
Appearance ComputeAppearance(const cv::Mat3b& bgr, const cv::Mat1b& mask,
                             const AppearanceSettings& settings);
// Convenience: normalise the segment of `image` under `mask`, then compute.
Appearance ComputeSegmentAppearance(const cv::Mat3b& image, const WrappedMask& mask,
                                    const AppearanceSettings& settings);

// Circular median of hues (degrees, period 360) given as a 180-bin histogram of
// OpenCV hue values (2 degrees each): the linear median after cutting the circle
// opposite the circular mean. Exact whenever the hues span less than a half circle.
double CircularHistogramMedianDeg(const int* hist180, int total);

// col_glo: Phi_glo * (sum_k |eta_i - eta_j| + sum_k |delta_i - delta_j|). In [0, 4 Phi].
double ColGlo(const Appearance& i, const Appearance& j, const AppearanceSettings& s);

// col_reg as a cost, per band: sigma(mu_i, mu_j) / 180 + |nu_i - nu_j| / 255 (eq. 4
// for hue), averaged over the bands, times Phi_reg. A band empty in either segment
// costs 1 (the midpoint). In [0, 2 Phi]. `phi` overrides Phi_reg (eq. 6 reuses it).
double ColRegCost(const std::vector<float>& hue_i, const std::vector<float>& sat_i,
                  const std::vector<unsigned char>& valid_i, const std::vector<float>& hue_j,
                  const std::vector<float>& sat_j, const std::vector<unsigned char>& valid_j);
double ColReg(const Appearance& i, const Appearance& j, const AppearanceSettings& s);

// The share of the kappa rows that are similar, l(k): sigma(hue) < lambda and
// |sat difference| < zeta; a row empty in either segment is not similar.
double SimilarRowShare(const Appearance& i, const Appearance& j, const AppearanceSettings& s);
// col_loc as a cost: Phi_loc * (1 - SimilarRowShare). In [0, Phi].
double ColLoc(const Appearance& i, const Appearance& j, const AppearanceSettings& s);

struct ColourCost {
  double glo = 0, reg = 0, loc = 0;
  double total() const { return glo + reg + loc; }
};
// col = col_glo + col_reg + col_loc (eq. 3's first term). Each of the three is 0
// when either segment has no colour model (no video frame): no evidence either way.
ColourCost Col(const Appearance& i, const Appearance& j, const AppearanceSettings& s);

}  // namespace panopose
