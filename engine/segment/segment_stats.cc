#include "engine/segment/segment_stats.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/core/error.h"

namespace panopose {

double ColumnToAzimuth(double x, int width) {
  return WrapRad((x + 0.5) * kTwoPi / width - kPi);  // eq. 1
}

double AzimuthToColumn(double theta, int width) {
  return WrapPositive((WrapRad(theta) + kPi) * width / kTwoPi, width) - 0.5;
}

SegmentStats ComputeSegmentStats(const WrappedMask& mask) {
  SegmentStats s;
  if (mask.empty() || mask.image_width <= 0) return s;
  const int w = mask.image_width;
  double sx = 0, cx = 0;
  int top = -1, bottom = -1, area = 0;
  std::vector<int> col_count(mask.crop.cols, 0);
  for (int v = 0; v < mask.crop.rows; ++v) {
    const uchar* row = mask.crop.ptr<uchar>(v);
    int n = 0;
    for (int u = 0; u < mask.crop.cols; ++u)
      if (row[u]) {
        ++col_count[u];
        ++n;
      }
    if (n > 0) {
      if (top < 0) top = v;
      bottom = v;
      area += n;
    }
  }
  if (area == 0) return s;
  for (int u = 0; u < mask.crop.cols; ++u) {
    if (!col_count[u]) continue;
    const double th = ColumnToAzimuth(mask.x0 + u, w);
    sx += col_count[u] * std::sin(th);
    cx += col_count[u] * std::cos(th);
  }
  s.valid = true;
  // A segment is far narrower than a half circle, so the resultant never vanishes;
  // guard anyway with the crop centre.
  s.theta = std::hypot(sx, cx) > 1e-12 ? std::atan2(sx, cx)
                                       : ColumnToAzimuth(mask.x0 + mask.crop.cols / 2.0, w);
  s.theta = WrapRad(s.theta);
  s.x = AzimuthToColumn(s.theta, w);
  s.top_y = mask.y0 + top;
  s.bottom_y = mask.y0 + bottom;
  s.iota = bottom - top + 1;
  s.area = area;
  s.width_px = mask.crop.cols;
  return s;
}

NormalisedSegment NormaliseSegment(const cv::Mat3b& image, const WrappedMask& mask, int kappa) {
  NormalisedSegment out;
  if (mask.empty()) return out;
  if (image.cols != mask.image_width || image.rows != mask.image_height)
    throw Error("segment mask is " + std::to_string(mask.image_width) + "x" +
                std::to_string(mask.image_height) + " but the image is " +
                std::to_string(image.cols) + "x" + std::to_string(image.rows));
  const SegmentStats st = ComputeSegmentStats(mask);
  if (!st.valid) return out;
  const int v0 = static_cast<int>(st.top_y) - mask.y0;
  const int rows = static_cast<int>(st.iota);
  const int cols = mask.crop.cols;
  cv::Mat3b crop(rows, cols);
  cv::Mat1b m(rows, cols);
  for (int v = 0; v < rows; ++v) {
    const int y = mask.y0 + v0 + v;
    const bool inside = y >= 0 && y < image.rows;
    for (int u = 0; u < cols; ++u) {
      const int x = (mask.x0 + u) % image.cols;
      m(v, u) = (inside && mask.crop(v0 + v, u)) ? 255 : 0;
      crop(v, u) = inside ? image(y, x) : cv::Vec3b(0, 0, 0);
    }
  }
  const int new_cols = std::max(1, static_cast<int>(std::lround(cols * double(kappa) / rows)));
  const int interp = kappa < rows ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::resize(crop, out.bgr, cv::Size(new_cols, kappa), 0, 0, interp);
  cv::resize(m, out.mask, cv::Size(new_cols, kappa), 0, 0, cv::INTER_NEAREST);
  return out;
}

}  // namespace panopose
