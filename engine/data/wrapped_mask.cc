#include "engine/data/wrapped_mask.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace panopose {

int WrappedMask::Area() const { return crop.empty() ? 0 : cv::countNonZero(crop); }

bool WrappedMask::Contains(double x, double y) const {
  if (crop.empty() || image_width <= 0) return false;
  const int xi = static_cast<int>(std::lround(x));
  const int yi = static_cast<int>(std::lround(y));
  if (yi < y0 || yi >= y0 + crop.rows) return false;
  int u = (xi - x0) % image_width;
  if (u < 0) u += image_width;
  if (u >= crop.cols) return false;
  return crop(yi - y0, u) != 0;
}

cv::Mat1b WrappedMask::ToFullImage() const {
  cv::Mat1b full(image_height, image_width, uchar(0));
  for (int v = 0; v < crop.rows; ++v) {
    const int y = y0 + v;
    if (y < 0 || y >= image_height) continue;
    for (int u = 0; u < crop.cols; ++u)
      if (crop(v, u)) full(y, (x0 + u) % image_width) = 255;
  }
  return full;
}

void WrappedMaskColumns(const std::vector<char>& col_used, bool wrap_horizontal, int* start_out, int* count_out) {
  const int w = static_cast<int>(col_used.size());
  int start = 0, width = 0;
  if (!wrap_horizontal) {
    int xmin = w, xmax = -1;
    for (int x = 0; x < w; ++x)
      if (col_used[x]) {
        xmin = std::min(xmin, x);
        xmax = x;
      }
    start = xmin;
    width = xmax - xmin + 1;
  } else {
    // Widest circular run of empty columns; the box is its complement.
    int best_len = 0, best_end = 0;  // run ends (exclusive) at best_end
    int run = 0;
    for (int k = 0; k < 2 * w; ++k) {
      if (!col_used[k % w]) {
        ++run;
        if (run > best_len && run <= w) {
          best_len = run;
          best_end = k + 1;
        }
      } else {
        run = 0;
      }
    }
    if (best_len == 0) {
      start = 0;
      width = w;
    } else {
      start = best_end % w;
      width = w - best_len;
    }
  }
  *start_out = start;
  *count_out = width;
}

WrappedMask WrappedMask::FromFullImage(const cv::Mat1b& full, bool wrap_horizontal) {
  WrappedMask m;
  m.image_width = full.cols;
  m.image_height = full.rows;
  const int w = full.cols, h = full.rows;
  std::vector<char> col_used(w, 0);
  int ymin = h, ymax = -1;
  for (int y = 0; y < h; ++y) {
    const uchar* row = full.ptr<uchar>(y);
    bool any = false;
    for (int x = 0; x < w; ++x)
      if (row[x]) {
        col_used[x] = 1;
        any = true;
      }
    if (any) {
      ymin = std::min(ymin, y);
      ymax = y;
    }
  }
  if (ymax < 0) return m;
  int start = 0, width = 0;
  WrappedMaskColumns(col_used, wrap_horizontal, &start, &width);
  m.x0 = start;
  m.y0 = ymin;
  m.crop = cv::Mat1b(ymax - ymin + 1, width, uchar(0));
  for (int v = 0; v < m.crop.rows; ++v) {
    const uchar* row = full.ptr<uchar>(ymin + v);
    for (int u = 0; u < width; ++u) m.crop(v, u) = row[(start + u) % w] ? 255 : 0;
  }
  return m;
}

}  // namespace panopose
