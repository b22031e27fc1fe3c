#include "engine/detect/crop_view.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace panopose {
namespace {

cv::Mat1f AsProbability(const cv::Mat& m, int size) {
  cv::Mat1f f;
  if (m.depth() == CV_8U)
    m.convertTo(f, CV_32F, 1.0 / 255.0);
  else
    m.convertTo(f, CV_32F);
  if (f.rows != size || f.cols != size) cv::resize(f, f, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
  return f;
}

float Sample(const cv::Mat1f& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= m.cols || y0 + 1 >= m.rows) {
    const int xi = static_cast<int>(std::lround(x)), yi = static_cast<int>(std::lround(y));
    if (xi < 0 || yi < 0 || xi >= m.cols || yi >= m.rows) return 0.f;
    return m(yi, xi);
  }
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  return (1 - fy) * ((1 - fx) * m(y0, x0) + fx * m(y0, x0 + 1)) +
         fy * ((1 - fx) * m(y0 + 1, x0) + fx * m(y0 + 1, x0 + 1));
}

}  // namespace

// --- AffineCrop -------------------------------------------------------------

AffineCrop::AffineCrop(const Eigen::Vector2d& centre, double side_px, int size, int source_width,
                       int source_height)
    : CropView(size),
      centre_(centre),
      scale_(size / std::max(side_px, 1e-6)),
      source_width_(source_width),
      source_height_(source_height) {}

cv::Mat AffineCrop::Render(const cv::Mat& image) const {
  const double c = (size_ - 1) / 2.0;
  cv::Mat m = (cv::Mat_<double>(2, 3) << scale_, 0, c - scale_ * centre_.x(), 0, scale_,
               c - scale_ * centre_.y());
  cv::Mat out;
  cv::warpAffine(image, out, m, cv::Size(size_, size_), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

std::optional<Eigen::Vector2d> AffineCrop::ToSource(const Eigen::Vector2d& p) const {
  const double c = (size_ - 1) / 2.0;
  return centre_ + (p - Eigen::Vector2d(c, c)) / scale_;
}

std::optional<Eigen::Vector2d> AffineCrop::FromSource(const Eigen::Vector2d& p) const {
  const double c = (size_ - 1) / 2.0;
  return Eigen::Vector2d(c, c) + (p - centre_) * scale_;
}

WrappedMask AffineCrop::MaskToSource(const cv::Mat& crop_mask, double threshold) const {
  const cv::Mat1f prob = AsProbability(crop_mask, size_);
  const Eigen::Vector2d a = *ToSource({-0.5, -0.5}), b = *ToSource({size_ - 0.5, size_ - 0.5});
  const int x0 = std::max(0, static_cast<int>(std::floor(a.x()))),
            y0 = std::max(0, static_cast<int>(std::floor(a.y())));
  const int x1 = std::min(source_width_ - 1, static_cast<int>(std::ceil(b.x()))),
            y1 = std::min(source_height_ - 1, static_cast<int>(std::ceil(b.y())));
  cv::Mat1b full(source_height_, source_width_, uchar(0));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d q = *FromSource({x, y});
      if (Sample(prob, q.x(), q.y()) > threshold) full(y, x) = 255;
    }
  return WrappedMask::FromFullImage(full, false);
}

// --- GnomonicCrop -----------------------------------------------------------

GnomonicCrop::GnomonicCrop(const EquirectCamera& camera, double azimuth, double elevation,
                           double half_fov, int size)
    : CropView(size), camera_(camera), azimuth_(azimuth) {
  forward_ = AzimuthElevationToBearing(azimuth, elevation);
  right_ = Eigen::Vector3d(-std::sin(azimuth), -std::cos(azimuth), 0.0);  // d(bearing)/d(azimuth)
  up_ = right_.cross(forward_);
  centre_ = (size - 1) / 2.0;
  focal_ = (size / 2.0) / std::tan(std::clamp(half_fov, 1e-3, 1.5));
}

Eigen::Vector3d GnomonicCrop::CropToBearing(const Eigen::Vector2d& p) const {
  const Eigen::Vector3d d =
      forward_ + ((p.x() - centre_) / focal_) * right_ - ((p.y() - centre_) / focal_) * up_;
  return d.normalized();
}

std::optional<Eigen::Vector2d> GnomonicCrop::BearingToCrop(const Eigen::Vector3d& b) const {
  const double z = b.dot(forward_);
  if (z <= 1e-9) return std::nullopt;
  return Eigen::Vector2d(centre_ + focal_ * b.dot(right_) / z, centre_ - focal_ * b.dot(up_) / z);
}

cv::Mat GnomonicCrop::Render(const cv::Mat& image) const {
  if (map_x_.empty()) {
    map_x_.create(size_, size_, CV_32F);
    map_y_.create(size_, size_, CV_32F);
    const double w = camera_.width(), h = camera_.height();
    for (int v = 0; v < size_; ++v)
      for (int u = 0; u < size_; ++u) {
        const Eigen::Vector3d d = CropToBearing({u, v});
        const double theta = std::atan2(-d.y(), d.x());
        const double phi = std::atan2(d.z(), std::hypot(d.x(), d.y()));
        double x = camera_.AzimuthToX(theta);
        if (x < 0) x += w;
        const double y = std::clamp(camera_.ElevationToY(phi), 0.0, h - 1.0);
        map_x_.at<float>(v, u) = static_cast<float>(x);
        map_y_.at<float>(v, u) = static_cast<float>(y);
      }
  }
  cv::Mat out;
  // BORDER_WRAP makes bilinear sampling between the last and first column correct.
  cv::remap(image, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_WRAP);
  return out;
}

std::optional<Eigen::Vector2d> GnomonicCrop::ToSource(const Eigen::Vector2d& p) const {
  const Eigen::Vector3d d = CropToBearing(p);
  return camera_.Project(d);
}

std::optional<Eigen::Vector2d> GnomonicCrop::FromSource(const Eigen::Vector2d& p) const {
  const auto b = camera_.PixelToBearing(p);
  if (!b) return std::nullopt;
  return BearingToCrop(*b);
}

WrappedMask GnomonicCrop::MaskToSource(const cv::Mat& crop_mask, double threshold) const {
  const cv::Mat1f prob = AsProbability(crop_mask, size_);
  const int w = camera_.width(), h = camera_.height();
  // The view's footprint: azimuth span and rows of its border, measured relative to
  // the centre column so that it may cross the seam.
  const Eigen::Vector2d centre_px = *ToSource({centre_, centre_});
  double dx_min = 0, dx_max = 0, y_min = centre_px.y(), y_max = centre_px.y();
  const int n = 32;
  for (int i = 0; i <= n; ++i) {
    const double t = -0.5 + (size_ * i) / static_cast<double>(n);
    for (const Eigen::Vector2d& q : {Eigen::Vector2d(t, -0.5), Eigen::Vector2d(t, size_ - 0.5),
                                     Eigen::Vector2d(-0.5, t), Eigen::Vector2d(size_ - 0.5, t)}) {
      const auto s = ToSource(q);
      if (!s) continue;
      const double dx = camera_.WrapDx(s->x(), centre_px.x());
      dx_min = std::min(dx_min, dx), dx_max = std::max(dx_max, dx);
      y_min = std::min(y_min, s->y()), y_max = std::max(y_max, s->y());
    }
  }
  // A view that contains a pole covers every column.
  const bool full_width = dx_max - dx_min > w - 2;
  const int cols = full_width ? w : static_cast<int>(std::ceil(dx_max) - std::floor(dx_min)) + 1;
  int x_start = full_width ? 0 : static_cast<int>(std::floor(centre_px.x() + dx_min));
  x_start = ((x_start % w) + w) % w;
  const int ry0 = std::max(0, static_cast<int>(std::floor(y_min))),
            ry1 = std::min(h - 1, static_cast<int>(std::ceil(y_max)));
  cv::Mat1b full(h, w, uchar(0));
  for (int y = ry0; y <= ry1; ++y)
    for (int c = 0; c < std::min(cols, w); ++c) {
      const int x = (x_start + c) % w;
      const auto q = FromSource({x, y});
      if (q && Sample(prob, q->x(), q->y()) > threshold) full(y, x) = 255;
    }
  return WrappedMask::FromFullImage(full, true);
}

}  // namespace panopose
