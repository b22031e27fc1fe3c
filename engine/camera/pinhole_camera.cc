#include "engine/camera/pinhole_camera.h"

#include <cmath>

#include <Eigen/LU>

#include "engine/core/error.h"

namespace panopose {

PinholeCamera::PinholeCamera(int width, int height, const PinholeIntrinsics& intr)
    : width_(width), height_(height), intr_(intr) {
  if (width <= 0 || height <= 0)
    throw Error("pinhole camera: image size must be positive, got " + std::to_string(width) +
                "x" + std::to_string(height));
  if (!(intr.fx > 0) || !(intr.fy > 0))
    throw Error("pinhole camera: focal lengths must be positive");
}

Eigen::Vector2d PinholeCamera::Distort(const Eigen::Vector2d& xn) const {
  Eigen::Vector2d out;
  const double p[3] = {xn.x(), xn.y(), 1.0};
  PinholeIntrinsics unit = intr_;
  unit.fx = unit.fy = 1.0;
  unit.cx = unit.cy = 0.0;
  PinholeProject(unit, p, out.data());
  return out;
}

std::optional<Eigen::Vector2d> PinholeCamera::Undistort(const Eigen::Vector2d& xd) const {
  // Newton's method on Distort(x) = xd with a numeric Jacobian; converges in a few
  // steps for realistic lenses.
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d f = Distort(x) - xd;
    if (f.norm() < 1e-14) return x;
    Eigen::Matrix2d J;
    const double h = 1e-7;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d xp = x;
      xp[k] += h;
      J.col(k) = (Distort(xp) - Distort(x)) / h;
    }
    if (std::fabs(J.determinant()) < 1e-12) return std::nullopt;
    x -= J.inverse() * f;
    if (!x.allFinite()) return std::nullopt;
  }
  if ((Distort(x) - xd).norm() < 1e-9) return x;
  return std::nullopt;
}

std::optional<Eigen::Vector3d> PinholeCamera::PixelToBearing(const Eigen::Vector2d& px) const {
  if (!px.allFinite()) return std::nullopt;
  const Eigen::Vector2d xd((px.x() - intr_.cx) / intr_.fx, (px.y() - intr_.cy) / intr_.fy);
  const auto xn = Undistort(xd);
  if (!xn) return std::nullopt;
  return Eigen::Vector3d(xn->x(), xn->y(), 1.0).normalized();
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 1e-12) || !p.allFinite()) return std::nullopt;
  Eigen::Vector2d px;
  PinholeProject(intr_, p.data(), px.data());
  return px;
}

std::unique_ptr<CameraModel> PinholeCamera::Clone() const {
  return std::make_unique<PinholeCamera>(*this);
}

void PinholeCamera::ToJson(Json* out) const {
  (*out)["model"] = "pinhole";
  (*out)["width"] = width_;
  (*out)["height"] = height_;
  (*out)["K"] = {{"fx", intr_.fx}, {"fy", intr_.fy}, {"cx", intr_.cx}, {"cy", intr_.cy}};
  (*out)["distortion"] = intr_.dist;
}

}  // namespace panopose
