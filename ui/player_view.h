// The geometry of one player view, without GL or ImGui: which part of an equirect
// image a screen rectangle shows (roll, zoom, pan) and the wrap-aware mapping between
// image pixels and screen points. Horizontal image coordinates are periodic with the
// image width, so a shape is drawn once per copy of the image that the view shows
// (a shape crossing the seam appears on both edges).
#pragma once

#include <vector>

namespace panopose::ui {

struct PlayerViewState;

struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;
};

class ViewMapping {
 public:
  // `image_w` x `image_h` pixels shown in `rect` under `view` (roll, zoom, pan).
  ViewMapping(int image_w, int image_h, ScreenRect rect, const PlayerViewState& view);

  // The visible window in texture coordinates: u may lie outside [0, 1] (the texture
  // repeats horizontally), v in [0, 1].
  float u0() const { return u0_; }
  float u1() const { return u1_; }
  float v0() const { return v0_; }
  float v1() const { return v1_; }
  const ScreenRect& rect() const { return rect_; }
  // Screen pixels per image pixel.
  float scale() const { return rect_.w / ((u1_ - u0_) * w_); }

  // Image pixel -> screen point for the copy of the image shifted by `shift` widths.
  float ScreenX(double x, int shift = 0) const;
  float ScreenY(double y) const;
  // Screen point -> image pixel, x wrapped into [0, image_w).
  double ImageX(float sx) const;
  double ImageY(float sy) const;
  // The shifts k for which [x_min, x_max] + k * image_w overlaps the visible window
  // (x_max may exceed image_w for a shape crossing the seam).
  std::vector<int> Shifts(double x_min, double x_max) const;

  int image_w() const { return w_; }
  int image_h() const { return h_; }

 private:
  int w_, h_;
  ScreenRect rect_;
  float u0_, u1_, v0_, v1_;
};

// x moved by whole widths to lie within half a width of `ref` (shortest circular
// difference, as eq. 4 does for azimuths).
double UnwrapNear(double x, double ref, double width);

// Label boxes placed without overlap: each box (screen rect, y = its preferred top)
// keeps its x and moves up, in order of preferred top from the bottom up (then left
// to right), until it overlaps no box placed before it, keeping `gap` pixels
// between boxes. Returns the new top of every box, in input order. People standing
// side by side at one azimuth (or merged in one segment) get a label each, stacked
// above their heads instead of drawn over one another.
std::vector<float> StackLabels(const std::vector<ScreenRect>& boxes, float gap = 2.f);

// Fits a 2:1 (or image_w:image_h) image into `avail`, centred.
ScreenRect FitRect(int image_w, int image_h, ScreenRect avail);

}  // namespace panopose::ui
