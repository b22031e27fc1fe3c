// A rig camera's world -> pixel projection in a form Ceres can differentiate,
// for either camera model, and the seam-aware pixel residual.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "engine/camera/equirect_camera.h"
#include "engine/camera/pinhole_camera.h"
#include "engine/camera/rig.h"

namespace panopose {

struct CameraProjector {
  CameraModelKind kind = CameraModelKind::kEquirect;
  Eigen::Matrix3d model_from_world = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int width = 0, height = 0;
  PinholeIntrinsics intrinsics;  // pinhole only
  // Pinhole points closer than this in front of the camera are clamped to it, so a
  // bad iterate behind the camera gives a large finite residual, never NaN.
  static constexpr double kMinDepth = 1e-3;

  static CameraProjector FromRigCamera(const RigCamera& cam);

  // Pixel of a world point (same convention as CameraModel::Project).
  template <typename T>
  void Project(const T* p_world, T* px) const {
    T d[3] = {p_world[0] - T(position[0]), p_world[1] - T(position[1]), p_world[2] - T(position[2])};
    T p[3];
    for (int r = 0; r < 3; ++r)
      p[r] = T(model_from_world(r, 0)) * d[0] + T(model_from_world(r, 1)) * d[1] +
             T(model_from_world(r, 2)) * d[2];
    if (kind == CameraModelKind::kEquirect) {
      T theta, phi;
      BearingToAzimuthElevation(p, &theta, &phi);
      // Inverse of eq. 1-2 (equirect_camera.h), radians in, pixels out; x is not
      // wrapped here (theta is in (-pi, pi]); residuals wrap instead.
      px[0] = (theta + T(kPi)) * T(width / kTwoPi) - T(0.5);
      px[1] = (T(kPi / 2) - phi) * T(height / kPi) - T(0.5);
    } else {
      if (p[2] < T(kMinDepth)) p[2] = T(kMinDepth);
      PinholeProject(intrinsics, p, px);
    }
  }

  // Pixel of a world point in doubles (no clamping; false when not imageable).
  bool ProjectPoint(const Eigen::Vector3d& p_world, Eigen::Vector2d* px) const;

  // target - predicted with the horizontal wrap at the seam of 360 images (the
  // shortest way round, eq. 4 in pixels). The wrap count is taken from the value,
  // so derivatives pass through unchanged.
  template <typename T>
  void Residual(const double* target, const T* predicted, T* r) const {
    r[0] = T(target[0]) - predicted[0];
    r[1] = T(target[1]) - predicted[1];
    if (kind == CameraModelKind::kEquirect) {
      const double v = ValueOf(r[0]);
      const double k = std::floor(v / width + 0.5);
      if (k != 0) r[0] -= T(k * width);
    }
  }

  // Pixel difference a - b in doubles (wrapped for 360 images).
  Eigen::Vector2d Difference(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Pixels per radian at the image centre: equirect w / 2pi, pinhole fx.
  double PixelsPerRadian() const;

 private:
  static double ValueOf(double v) { return v; }
  template <typename J>
  static double ValueOf(const J& j) { return j.a; }
};

std::vector<CameraProjector> MakeProjectors(const Rig& rig);

}  // namespace panopose
