// Triangulation from bearing rays (any camera model) and the paper's azimuth-only
// ground-plane triangulation (figure 2, used by eq. 5). Degenerate geometry is
// reported through a status; results are always finite.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/camera/rig.h"

namespace panopose {

enum class TriangulationStatus {
  kOk,
  kTooFewRays,    // fewer than two rays
  kParallel,      // rays (nearly) parallel: no depth information
  kBehindCamera,  // the best point lies behind at least one camera
  kOnBaseline,    // azimuth case: the person stands on the segment between the cameras
};
const char* ToString(TriangulationStatus s);

struct RayTriangulationOptions {
  double min_angle_deg = 0.5;  // below this the rays count as parallel
};

struct RayTriangulation {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<double> depths;     // signed distance along each ray, metres
  std::vector<double> residuals;  // perpendicular distance of the point to each ray
  double max_angle_deg = 0;       // widest angle between any two rays
  TriangulationStatus status = TriangulationStatus::kTooFewRays;
  bool ok() const { return status == TriangulationStatus::kOk; }
};

// Weighted least squares: the point minimising the sum of squared perpendicular
// distances to the rays. With parallel rays the point is the mean of the origins.
RayTriangulation TriangulateRays(const std::vector<Ray>& rays,
                                 const RayTriangulationOptions& options = {});

struct AzimuthTriangulationOptions {
  double min_angle_deg = 1.0;  // rays closer to parallel than this are degenerate
  double max_range_m = 50.0;   // distances are clamped to this
};

struct AzimuthTriangulation {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // on the floor plane (world x, y)
  double tau_a = 0;  // tau(i, j, alpha): distance from camera a to the point, metres
  double tau_b = 0;  // tau(i, j, beta)
  TriangulationStatus status = TriangulationStatus::kParallel;
  bool ok() const { return status == TriangulationStatus::kOk; }
};

// Figure 2: intersects, in the floor plane, the ray from camera a at azimuth
// theta_a (radians, that camera's eq. 1 azimuth) with the ray from camera b at
// theta_b. For a person on the baseline between the cameras both rays are
// collinear; the point is then the baseline midpoint and tau = baseline / 2.
AzimuthTriangulation TriangulateAzimuths(const RigCamera& a, double theta_a, const RigCamera& b,
                                         double theta_b,
                                         const AzimuthTriangulationOptions& options = {});

// The same in plain floor-plane terms: origins and (not necessarily unit) directions.
AzimuthTriangulation TriangulateFloorRays(const Eigen::Vector2d& origin_a,
                                          const Eigen::Vector2d& dir_a,
                                          const Eigen::Vector2d& origin_b,
                                          const Eigen::Vector2d& dir_b,
                                          const AzimuthTriangulationOptions& options = {});

}  // namespace panopose
