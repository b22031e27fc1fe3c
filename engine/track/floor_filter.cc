#include "engine/track/floor_filter.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "engine/core/angles.h"

namespace panopose {
namespace {

Eigen::Matrix4d Transition(int steps) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = steps;
  return F;
}

// Discrete white-acceleration noise over `steps` frames.
Eigen::Matrix4d ProcessNoise(int steps, double accel_sd) {
  const double t = steps, q = accel_sd * accel_sd;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int k = 0; k < 2; ++k) {
    Q(k, k) = q * t * t * t / 3.0;
    Q(k, k + 2) = Q(k + 2, k) = q * t * t / 2.0;
    Q(k + 2, k + 2) = q * t;
  }
  return Q;
}

void ClipSpeed(Eigen::Vector4d* x, double max_speed) {
  const double v = x->tail<2>().norm();
  if (max_speed > 0 && v > max_speed) x->tail<2>() *= max_speed / v;
}

}  // namespace

void FloorFilter::Predict(int steps, const FloorFilterSettings& s) {
  if (!initialised || steps <= 0) return;
  const Eigen::Matrix4d F = Transition(steps);
  x = F * x;
  P = F * P * F.transpose() + ProcessNoise(steps, s.accel_sd);
}

void FloorFilter::UpdatePoint(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, const FloorFilterSettings& s) {
  if (!initialised) {
    x << z, 0.0, 0.0;
    P.setZero();
    P.topLeftCorner<2, 2>() = R;
    P(2, 2) = P(3, 3) = s.initial_speed_sd * s.initial_speed_sd;
    initialised = true;
    return;
  }
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Matrix2d S = H * P * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = P * H.transpose() * S.inverse();
  x += K * (z - H * x);
  P = (Eigen::Matrix4d::Identity() - K * H) * P;
  P = 0.5 * (P + P.transpose());
  ClipSpeed(&x, s.max_speed);
}

void FloorFilter::UpdateRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double sd_perp) {
  if (!initialised || dir.norm() < 1e-12) return;
  const Eigen::Vector2d d = dir.normalized();
  const Eigen::Vector2d nrm(-d.y(), d.x());
  Eigen::Matrix<double, 1, 4> H = Eigen::Matrix<double, 1, 4>::Zero();
  H(0, 0) = nrm.x();
  H(0, 1) = nrm.y();
  const double innovation = nrm.dot(origin) - H.dot(x);
  const double S = (H * P * H.transpose())(0, 0) + sd_perp * sd_perp;
  if (!(S > 0)) return;
  const Eigen::Vector4d K = P * H.transpose() / S;
  x += K * innovation;
  P = (Eigen::Matrix4d::Identity() - K * H) * P;
  P = 0.5 * (P + P.transpose());
  // A point behind the camera is not on the ray: keep it at least 0.3 m in front.
  const double along = (x.head<2>() - origin).dot(d);
  if (along < 0.3) x.head<2>() += (0.3 - along) * d;
}

Eigen::Matrix2d FloorPointCovariance(const Eigen::Vector2d& origin_a, const Eigen::Vector2d& origin_b,
                                     const Eigen::Vector2d& p, double azimuth_sd, double fallback_sd) {
  const Eigen::Vector2d da = p - origin_a, db = p - origin_b;
  const double ra = da.norm(), rb = db.norm();
  const Eigen::Matrix2d fallback = fallback_sd * fallback_sd * Eigen::Matrix2d::Identity();
  if (ra < 1e-6 || rb < 1e-6) return fallback;
  Eigen::Matrix2d N;
  N << -da.y() / ra, da.x() / ra, -db.y() / rb, db.x() / rb;
  if (std::fabs(N.determinant()) < std::sin(DegToRad(1.0))) return fallback;
  const Eigen::Matrix2d Ninv = N.inverse();
  const Eigen::Matrix2d D = Eigen::Vector2d(ra, rb).asDiagonal();
  return azimuth_sd * azimuth_sd * Ninv * D * D * Ninv.transpose();
}

}  // namespace panopose
