// The terms of the paper's eq. 7 and how this fitter turns them into Ceres
// residuals (docs/fitting.md, "Interpreting eq. 7").
//
//   lambda(n) = lambda_cv(n)^s + lambda_mv(n)^s + lambda_ac(n)^s          (eq. 7)
//   lambda_cv = sum_c sum_o || w_o^c - r_o^c ||                observations vs projections
//   lambda_mv = sum_c sum_o || w_o^c - r'_o^c - psi_o^c ||     (as printed: constant in r)
//   lambda_ac = sum_c sum_o | sigma(r''_o^c, r'_o^c) - sigma(r'_o^c, r_o^c) |   (eq. 4)
//
// Interpretation (each term is a cost, lower is better):
// - lambda_mv as printed does not depend on the current projection r, so it cannot
//   steer the fit; we read it as || r_o^c - (r'_o^c + psi_o^c) ||: the projection
//   should move from the previous frame's by the joint's mean motion psi.
// - lambda_ac: || r_o^c - (r'_o^c + sigma(r'_o^c, r''_o^c)) ||, i.e. the projection
//   should continue the previous frame's image velocity; sigma wraps at the seam.
// - All three are then "the current projection r_o^c against a target pixel", so one
//   residual type serves them all, with per-entry weights (lambda weight x joint
//   confidence for lambda_cv).
// - The exponent s is applied per joint and camera: each l2 norm e enters as e^s
//   (smoothed: (e^2 + eps^2)^(s/2) - eps^s), not as (sum e)^s. For s = 2 this is
//   ordinary least squares; for s < 2 it is a heavier-tailed, more robust cost.
//   A single residual (sum e)^(s/2) would give Gauss-Newton a rank-one model.
//   `Eq7Objective` evaluates the literal eq. 7 for reporting.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/data/pose2d.h"
#include "engine/fit/camera_projector.h"

namespace panopose {

// Per-frame sums of l2 norms (pixels), as in eq. 7.
struct Eq7Terms {
  double cv = 0, mv = 0, ac = 0;
};

// eq. 7, literally: cv^s + mv^s + ac^s.
double Eq7Objective(const Eq7Terms& terms, double s);

// eq. 7 lambda_mv target (our reading): r' + psi.
Eigen::Vector2d MotionTarget(const Eigen::Vector2d& previous, const Eigen::Vector2d& psi);

// eq. 7 lambda_ac target: r' + sigma(r', r''), the constant-velocity prediction;
// sigma is the shortest difference (eq. 4, in pixels across the seam of a 360 image).
Eigen::Vector2d AccelerationTarget(const CameraProjector& camera, const Eigen::Vector2d& before_previous,
                                   const Eigen::Vector2d& previous);

// psi_o^c: the mean per-frame image motion of each joint in one camera over the
// sequence (observations of consecutive frames, both at or above `min_confidence`,
// differences wrapped at the seam). Joints never seen twice in a row get zero.
std::array<Eigen::Vector2d, kNumJoints> MeanJointMotion(
    const CameraProjector& camera, const std::vector<const Pose2D*>& frames, double min_confidence);

// How a 2D residual e (pixels) enters the least-squares cost:
//   cost = weight * robust(power(|e|^2)),
//   power(z) = (z + eps^2)^(s/2) - eps^s   (exactly z when s = 2),
//   robust(u) = b log(1 + u / b), b = robust_px^s (the Cauchy knee at |e| = robust_px);
//   none when robust_px <= 0.
// `Apply` rescales e so that its squared norm equals that cost.
struct ResidualShaping {
  double s = 2.0;
  double robust_px = 0.0;
  double eps_px = 1.0;

  // Scalar cost of a squared norm z (for reporting and tests).
  double Cost(double z, double weight) const;

  template <typename T>
  void Apply(double weight, T* e) const {
    using std::log;
    using std::pow;
    using std::sqrt;
    const T z = e[0] * e[0] + e[1] * e[1];
    const bool plain_power = s == 2.0;
    const double b = robust_px > 0 ? std::pow(robust_px, s) : 0.0;
    if (plain_power && b == 0) {
      const T k(std::sqrt(weight));
      e[0] *= k, e[1] *= k;
      return;
    }
    if (ValueOf(z) < 1e-12) {
      // Limit of cost / z at z = 0: d(power)/dz * d(robust)/du at 0.
      const double dp = plain_power ? 1.0 : 0.5 * s * std::pow(eps_px * eps_px, 0.5 * s - 1.0);
      const T k(std::sqrt(weight * dp));
      e[0] *= k, e[1] *= k;
      return;
    }
    T u = plain_power ? z : pow(z + T(eps_px * eps_px), T(0.5 * s)) - T(std::pow(eps_px, s));
    if (b > 0) u = T(b) * log(T(1) + u / T(b));
    const T k = sqrt(T(weight) * u / z);
    e[0] *= k, e[1] *= k;
  }

 private:
  static double ValueOf(double v) { return v; }
  template <typename J>
  static double ValueOf(const J& j) { return j.a; }
};

}  // namespace panopose
