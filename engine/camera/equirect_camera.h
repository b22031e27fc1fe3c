// The equirectangular (360) camera model, after the paper's eq. 1-2.
//
// Model frame: +X forward (azimuth 0, the image's centre column), +Y left, +Z up.
// Azimuth theta grows to the right in the image (clockwise seen from above):
//   theta = atan2(-y, x) in [-pi, pi),  elevation phi = atan2(z, hypot(x, y)).
// Pixels (centre of pixel i at x = i, see camera_model.h):
//   eq. 1: theta(x) = (x + 0.5) * 360 / w - 180      (degrees)
//   eq. 2: phi(y)   = -((y + 0.5) * 180 / h - 90)
// The half-pixel shift puts the paper's x = 0 (theta = -180) on the left edge of
// pixel 0, so column 0 and column w-1 are symmetric about the seam.
#pragma once

#include <cmath>

#include "engine/camera/camera_model.h"
#include "engine/core/angles.h"

namespace panopose {

class EquirectCamera final : public CameraModel {
 public:
  EquirectCamera(int width, int height);

  CameraModelKind kind() const override { return CameraModelKind::kEquirect; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  bool wraps_horizontally() const override { return true; }

  std::optional<Eigen::Vector3d> PixelToBearing(const Eigen::Vector2d& px) const override;
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const override;
  Eigen::Vector2d PixelDifference(const Eigen::Vector2d& observed,
                                  const Eigen::Vector2d& predicted) const override;
  std::unique_ptr<CameraModel> Clone() const override;
  void ToJson(Json* out) const override;

  // eq. 1 (radians). x may lie anywhere; the result is wrapped into [-pi, pi).
  double XToAzimuth(double x) const;
  // eq. 2 (radians). Not clamped: callers check the image range.
  double YToElevation(double y) const;
  // Inverses of eq. 1-2. AzimuthToX wraps into [-0.5, w - 0.5).
  double AzimuthToX(double theta) const;
  double ElevationToY(double phi) const;

  // Horizontal pixel distance a - b the short way round the seam, in [-w/2, w/2).
  double WrapDx(double a, double b) const { return WrapSymmetric(a - b, width_); }
  // x wrapped into [-0.5, w - 0.5).
  double WrapX(double x) const { return WrapPositive(x + 0.5, width_) - 0.5; }

 private:
  int width_, height_;
};

// Unit bearing for azimuth/elevation (radians) in the equirect model frame.
inline Eigen::Vector3d AzimuthElevationToBearing(double theta, double phi) {
  const double c = std::cos(phi);
  return Eigen::Vector3d(c * std::cos(theta), -c * std::sin(theta), std::sin(phi));
}

// Templated projection for Ceres autodiff: model-frame point -> (theta, phi), in
// radians. Undefined only at the exact centre; callers keep points away from it.
template <typename T>
void BearingToAzimuthElevation(const T* p, T* theta, T* phi) {
  using std::atan2;
  using std::sqrt;
  *theta = atan2(-p[1], p[0]);
  *phi = atan2(p[2], sqrt(p[0] * p[0] + p[1] * p[1] + T(1e-18)));
}

}  // namespace panopose
