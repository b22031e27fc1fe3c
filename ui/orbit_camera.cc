#include "ui/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace panopose::ui {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kFovYDeg = 45.0;  // must match the 3D view's projection
}  // namespace

Eigen::Vector3d OrbitEye(const OrbitView& v) {
  const double yaw = v.yaw_deg * kDeg, pitch = v.pitch_deg * kDeg;
  const Eigen::Vector3d dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                            std::sin(pitch));
  return Eigen::Vector3d(v.target[0], v.target[1], v.target[2]) + v.distance_m * dir;
}

Eigen::Matrix4d OrbitViewMatrix(const OrbitView& v) {
  const Eigen::Vector3d eye = OrbitEye(v);
  const Eigen::Vector3d target(v.target[0], v.target[1], v.target[2]);
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();  // pitch < 90°
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d PerspectiveMatrix(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * kDeg);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (far_m + near_m) / (near_m - far_m);
  p(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  p(3, 2) = -1.0;
  return p;
}

void OrbitRotate(OrbitView* v, double dx, double dy) {
  v->yaw_deg = std::remainder(v->yaw_deg - 0.3 * dx, 360.0);
  v->pitch_deg = std::clamp(v->pitch_deg + 0.3 * dy, -kMaxPitchDeg, kMaxPitchDeg);
}

void OrbitPan(OrbitView* v, double dx, double dy, double viewport_height_px) {
  const Eigen::Matrix4d view = OrbitViewMatrix(*v);
  const Eigen::Vector3d right = view.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3d up = view.block<1, 3>(1, 0).transpose();
  // Metres per pixel at the target's depth.
  const double mpp = 2.0 * v->distance_m * std::tan(0.5 * kFovYDeg * kDeg) /
                     std::max(1.0, viewport_height_px);
  const Eigen::Vector3d d = (-dx * right + dy * up) * mpp;
  for (int i = 0; i < 3; ++i) v->target[i] += d[i];
}

void OrbitZoom(OrbitView* v, double steps) {
  v->distance_m = std::clamp(v->distance_m * std::pow(0.9, steps), kMinDistanceM, kMaxDistanceM);
}

bool ProjectToViewport(const Eigen::Matrix4d& clip_from_world, const Eigen::Vector3d& p,
                       const Eigen::Vector2d& size, Eigen::Vector2d* pixel) {
  const Eigen::Vector4d c = clip_from_world * p.homogeneous();
  if (c.w() <= 1e-9) return false;
  const double x = c.x() / c.w(), y = c.y() / c.w();
  *pixel = Eigen::Vector2d((x * 0.5 + 0.5) * size.x(), (0.5 - y * 0.5) * size.y());
  return true;
}

}  // namespace panopose::ui
