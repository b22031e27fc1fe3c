#include "ui/player_view.h"

#include <algorithm>
#include <cmath>

#include "ui/app_state.h"

namespace panopose::ui {

ViewMapping::ViewMapping(int image_w, int image_h, ScreenRect rect, const PlayerViewState& view)
    : w_(std::max(1, image_w)), h_(std::max(1, image_h)), rect_(rect) {
  const float zoom = std::max(1.f, view.zoom);
  const float span = 1.f / zoom;
  const float cu = 0.5f + view.roll + view.pan_x;
  u0_ = cu - 0.5f * span;
  u1_ = cu + 0.5f * span;
  const float cv = std::clamp(0.5f + view.pan_y, 0.5f * span, 1.f - 0.5f * span);
  v0_ = cv - 0.5f * span;
  v1_ = cv + 0.5f * span;
}

float ViewMapping::ScreenX(double x, int shift) const {
  const double u = (x + double(shift) * w_) / w_;
  return rect_.x + float((u - u0_) / (u1_ - u0_)) * rect_.w;
}

float ViewMapping::ScreenY(double y) const {
  const double v = y / h_;
  return rect_.y + float((v - v0_) / (v1_ - v0_)) * rect_.h;
}

double ViewMapping::ImageX(float sx) const {
  const double u = u0_ + double(sx - rect_.x) / rect_.w * (u1_ - u0_);
  double x = u * w_;
  x = std::fmod(x, double(w_));
  if (x < 0) x += w_;
  return x;
}

double ViewMapping::ImageY(float sy) const {
  return (v0_ + double(sy - rect_.y) / rect_.h * (v1_ - v0_)) * h_;
}

std::vector<int> ViewMapping::Shifts(double x_min, double x_max) const {
  std::vector<int> out;
  const double lo = double(u0_) * w_, hi = double(u1_) * w_;
  const int k_min = int(std::floor((lo - x_max) / w_)) - 1;
  const int k_max = int(std::ceil((hi - x_min) / w_)) + 1;
  for (int k = k_min; k <= k_max; ++k)
    if (x_max + double(k) * w_ >= lo && x_min + double(k) * w_ <= hi) out.push_back(k);
  return out;
}

double UnwrapNear(double x, double ref, double width) {
  if (width <= 0) return x;
  return ref + std::remainder(x - ref, width);
}

std::vector<float> StackLabels(const std::vector<ScreenRect>& boxes, float gap) {
  std::vector<int> order(boxes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (boxes[a].y != boxes[b].y) return boxes[a].y > boxes[b].y;
    return boxes[a].x < boxes[b].x;
  });
  std::vector<float> top(boxes.size());
  std::vector<int> placed;
  for (const int i : order) {
    const ScreenRect& r = boxes[i];
    float y = r.y;
    // Each move goes above one placed box, so |placed| moves at most.
    for (size_t tries = 0; tries <= placed.size(); ++tries) {
      int hit = -1;
      for (const int j : placed) {
        const ScreenRect& q = boxes[j];
        const bool x_overlap = r.x < q.x + q.w + gap && q.x < r.x + r.w + gap;
        const bool y_overlap = y < top[j] + q.h + gap && top[j] < y + r.h + gap;
        if (x_overlap && y_overlap && (hit < 0 || top[j] < top[hit])) hit = j;
      }
      if (hit < 0) break;
      y = top[hit] - r.h - gap;
    }
    top[i] = y;
    placed.push_back(i);
  }
  return top;
}

ScreenRect FitRect(int image_w, int image_h, ScreenRect avail) {
  const float aspect = float(std::max(1, image_w)) / float(std::max(1, image_h));
  float w = avail.w, h = avail.w / aspect;
  if (h > avail.h) {
    h = avail.h;
    w = h * aspect;
  }
  return {avail.x + 0.5f * (avail.w - w), avail.y + 0.5f * (avail.h - h), w, h};
}

}  // namespace panopose::ui
