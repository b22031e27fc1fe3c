// Pinhole camera with OpenCV's radial/tangential distortion (k1, k2, p1, p2, k3).
// Model frame: OpenCV's (+X right, +Y down, +Z forward). Agrees with
// cv::projectPoints for the same K and distortion (tested).
#pragma once

#include <array>

#include "engine/camera/camera_model.h"

namespace panopose {

struct PinholeIntrinsics {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  std::array<double, 5> dist{0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3
};

class PinholeCamera final : public CameraModel {
 public:
  PinholeCamera(int width, int height, const PinholeIntrinsics& intr);

  CameraModelKind kind() const override { return CameraModelKind::kPinhole; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  const PinholeIntrinsics& intrinsics() const { return intr_; }

  std::optional<Eigen::Vector3d> PixelToBearing(const Eigen::Vector2d& px) const override;
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const override;
  std::unique_ptr<CameraModel> Clone() const override;
  void ToJson(Json* out) const override;

  // Applies the distortion to normalised coordinates (x/z, y/z).
  Eigen::Vector2d Distort(const Eigen::Vector2d& xn) const;
  // Inverts Distort iteratively; nullopt when it does not converge.
  std::optional<Eigen::Vector2d> Undistort(const Eigen::Vector2d& xd) const;

 private:
  int width_, height_;
  PinholeIntrinsics intr_;
};

// Templated projection for Ceres autodiff (point in the model frame, z > 0).
template <typename T>
void PinholeProject(const PinholeIntrinsics& in, const T* p, T* px) {
  const T x = p[0] / p[2], y = p[1] / p[2];
  const T r2 = x * x + y * y;
  const T radial = T(1) + T(in.dist[0]) * r2 + T(in.dist[1]) * r2 * r2 + T(in.dist[4]) * r2 * r2 * r2;
  const T xd = x * radial + T(2 * in.dist[2]) * x * y + T(in.dist[3]) * (r2 + T(2) * x * x);
  const T yd = y * radial + T(in.dist[2]) * (r2 + T(2) * y * y) + T(2 * in.dist[3]) * x * y;
  px[0] = T(in.fx) * xd + T(in.cx);
  px[1] = T(in.fy) * yd + T(in.cy);
}

}  // namespace panopose
