// A binary instance mask stored as its tight bounding-box crop. On 360 images the
// box may cross the seam: crop column u is image column (x0 + u) mod image_width,
// so a person straddling the seam is one mask, not two.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace panopose {

struct WrappedMask {
  int image_width = 0, image_height = 0;
  int x0 = 0, y0 = 0;  // x0 in [0, image_width)
  cv::Mat1b crop;      // non-zero = inside; crop.cols <= image_width

  bool empty() const { return crop.empty(); }
  bool wraps() const { return x0 + crop.cols > image_width; }
  int Area() const;
  // Whether the pixel nearest (x, y) is inside; x wraps when `wrap_horizontal`.
  bool Contains(double x, double y) const;
  cv::Mat1b ToFullImage() const;

  // Tight box of the non-zero pixels of a full-size mask. With wrap_horizontal the
  // box may cross the seam: it starts after the widest run of empty columns
  // (circularly), so a mask touching both edges becomes one wrapped box.
  static WrappedMask FromFullImage(const cv::Mat1b& full, bool wrap_horizontal);
};

// The crop's columns for a mask whose non-empty image columns are flagged in
// `column_used` (one per image column): FromFullImage's rule, shared with the
// importers that build a crop without a full-size image (engine/io/coco_rle.h).
// Sets *start in [0, width) and *count >= 1; call only when some column is used.
void WrappedMaskColumns(const std::vector<char>& column_used, bool wrap_horizontal, int* start, int* count);

}  // namespace panopose
