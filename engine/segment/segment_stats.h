// Per-segment geometry on an equirect image (paper section 3.1): centroid azimuth
// theta (a circular mean, so a segment straddling the seam is one segment), height
// iota in pixels, and the crop normalised to a constant height kappa with
// proportional width (what the colour models are computed on).
#pragma once

#include <opencv2/core.hpp>

#include "engine/data/wrapped_mask.h"

namespace panopose {

struct SegmentStats {
  bool valid = false;  // false for an empty mask: every other member is then 0
  double theta = 0;    // radians, eq. 1 azimuth of the pixel-weighted circular mean column
  double x = 0;        // the same as a column, wrapped into [-0.5, w - 0.5)
  double top_y = 0, bottom_y = 0;  // first and last non-empty row (pixels)
  double iota = 0;     // height in pixels: bottom_y - top_y + 1
  int area = 0;        // foreground pixels
  int width_px = 0;    // crop width (may cross the seam)
};

// theta(x) of eq. 1 for an image `width` pixels wide (pixel centres at integers).
double ColumnToAzimuth(double x, int width);
double AzimuthToColumn(double theta, int width);

SegmentStats ComputeSegmentStats(const WrappedMask& mask);

// The segment's pixels resampled to `kappa` rows and round(cols * kappa / iota)
// columns (at least 1): `bgr` keeps colour (area interpolation), `mask` is 0/255.
struct NormalisedSegment {
  cv::Mat3b bgr;
  cv::Mat1b mask;
  bool empty() const { return bgr.empty(); }
};

// `image` is the full equirect frame (CV_8UC3 BGR) the mask was cut from. The crop
// is read across the seam when the mask wraps. Empty masks give an empty result.
NormalisedSegment NormaliseSegment(const cv::Mat3b& image, const WrappedMask& mask, int kappa);

}  // namespace panopose
