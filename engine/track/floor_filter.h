// A person's floor point over time (ours, docs/tracking.md "Floor filter"): a
// constant-velocity Kalman filter in the floor plane. Two kinds of measurement:
// the triangulated point of a two-camera pair (eq. 5's tau, with the covariance
// the two azimuths' noise gives it), and, in frames only one camera sees the
// person, that camera's ray (a bearing: it fixes the point across the ray and
// leaves it free along it). Positions in metres, velocities in metres per frame.
#pragma once

#include <Eigen/Core>

namespace panopose {

struct FloorFilterSettings {
  double accel_sd = 1.0 / (30.0 * 30.0);  // process noise: m / frame^2 (1 m/s^2 at 30 fps)
  double initial_speed_sd = 1.0 / 30.0;   // m / frame on a track's first point
  double azimuth_sd = 0.015;              // rad: a segment centroid's azimuth noise
  double max_speed = 3.0 / 30.0;          // m / frame: the velocity is clipped to this
};

struct FloorFilter {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  // (px, py, vx, vy)
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  bool initialised = false;

  // The state `steps` frames on (constant velocity; P grows by the white-acceleration noise).
  void Predict(int steps, const FloorFilterSettings& s);
  // A triangulated point with covariance R (starts the filter when not initialised).
  void UpdatePoint(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, const FloorFilterSettings& s);
  // A ray from `origin` along `dir` (floor plane): the point lies on it, with
  // perpendicular standard deviation `sd_perp` metres. Requires an initialised filter.
  void UpdateRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double sd_perp);
  Eigen::Vector2d position() const { return x.head<2>(); }
  Eigen::Vector2d velocity() const { return x.tail<2>(); }
};

// Covariance of a two-ray floor point p (cameras at origin_a, origin_b) when each
// camera's azimuth has standard deviation `azimuth_sd`, to first order: a ray turned
// by e moves by r e across itself at p (r = the camera's distance), so with N the
// two rays' unit normals as rows, dp = N^-1 diag(r_a, r_b) e. Rays closer to
// parallel than ~1 degree (a point on the baseline) give `fallback_sd`^2 I.
Eigen::Matrix2d FloorPointCovariance(const Eigen::Vector2d& origin_a, const Eigen::Vector2d& origin_b,
                                     const Eigen::Vector2d& p, double azimuth_sd, double fallback_sd = 1.0);

}  // namespace panopose
