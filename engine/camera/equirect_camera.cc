#include "engine/camera/equirect_camera.h"

#include "engine/core/error.h"

namespace panopose {

EquirectCamera::EquirectCamera(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw Error("equirect camera: image size must be positive, got " + std::to_string(width) +
                "x" + std::to_string(height));
}

double EquirectCamera::XToAzimuth(double x) const {
  return WrapRad(DegToRad((x + 0.5) * 360.0 / width_ - 180.0));  // eq. 1
}

double EquirectCamera::YToElevation(double y) const {
  return DegToRad(-((y + 0.5) * 180.0 / height_ - 90.0));  // eq. 2
}

double EquirectCamera::AzimuthToX(double theta) const {
  return WrapX((RadToDeg(theta) + 180.0) * width_ / 360.0 - 0.5);
}

double EquirectCamera::ElevationToY(double phi) const {
  return (90.0 - RadToDeg(phi)) * height_ / 180.0 - 0.5;
}

std::optional<Eigen::Vector3d> EquirectCamera::PixelToBearing(const Eigen::Vector2d& px) const {
  if (!std::isfinite(px.x()) || !std::isfinite(px.y())) return std::nullopt;
  if (px.y() < -0.5 || px.y() > height_ - 0.5) return std::nullopt;
  return AzimuthElevationToBearing(XToAzimuth(px.x()), YToElevation(px.y()));
}

std::optional<Eigen::Vector2d> EquirectCamera::Project(const Eigen::Vector3d& p) const {
  const double horiz = std::hypot(p.x(), p.y());
  if (!(horiz > 0.0 || p.z() != 0.0) || !p.allFinite()) return std::nullopt;
  // At the poles (horiz == 0) the azimuth is undefined; atan2(0, 0) = 0 picks the
  // centre column, which is as good as any and never NaN.
  const double theta = std::atan2(-p.y(), p.x());
  const double phi = std::atan2(p.z(), horiz);
  return Eigen::Vector2d(AzimuthToX(theta), ElevationToY(phi));
}

Eigen::Vector2d EquirectCamera::PixelDifference(const Eigen::Vector2d& observed,
                                                const Eigen::Vector2d& predicted) const {
  return Eigen::Vector2d(WrapDx(observed.x(), predicted.x()), observed.y() - predicted.y());
}

std::unique_ptr<CameraModel> EquirectCamera::Clone() const {
  return std::make_unique<EquirectCamera>(*this);
}

void EquirectCamera::ToJson(Json* out) const {
  (*out)["model"] = "equirect";
  (*out)["width"] = width_;
  (*out)["height"] = height_;
}

}  // namespace panopose
