#include "engine/geometry/triangulation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "engine/core/angles.h"

namespace panopose {

const char* ToString(TriangulationStatus s) {
  switch (s) {
    case TriangulationStatus::kOk: return "ok";
    case TriangulationStatus::kTooFewRays: return "too-few-rays";
    case TriangulationStatus::kParallel: return "parallel";
    case TriangulationStatus::kBehindCamera: return "behind-camera";
    case TriangulationStatus::kOnBaseline: return "on-baseline";
  }
  return "unknown";
}

RayTriangulation TriangulateRays(const std::vector<Ray>& rays,
                                 const RayTriangulationOptions& options) {
  RayTriangulation out;
  std::vector<Eigen::Vector3d> dirs;
  std::vector<double> weights;
  Eigen::Vector3d origin_mean = Eigen::Vector3d::Zero();
  double wsum = 0;
  for (const Ray& r : rays) {
    const double n = r.direction.norm();
    if (!(n > 0) || !r.direction.allFinite() || !r.origin.allFinite() || !(r.weight > 0)) {
      dirs.push_back(Eigen::Vector3d::UnitX());
      weights.push_back(0.0);
      continue;
    }
    dirs.push_back(r.direction / n);
    weights.push_back(r.weight);
    origin_mean += r.weight * r.origin;
    wsum += r.weight;
  }
  out.depths.assign(rays.size(), 0.0);
  out.residuals.assign(rays.size(), 0.0);
  int usable = 0;
  for (double w : weights) usable += w > 0;
  if (usable < 2) {
    out.status = TriangulationStatus::kTooFewRays;
    if (wsum > 0) out.point = origin_mean / wsum;
    return out;
  }
  origin_mean /= wsum;

  for (size_t i = 0; i < dirs.size(); ++i)
    for (size_t j = i + 1; j < dirs.size(); ++j) {
      if (weights[i] <= 0 || weights[j] <= 0) continue;
      const double c = std::clamp(dirs[i].dot(dirs[j]), -1.0, 1.0);
      out.max_angle_deg = std::max(out.max_angle_deg, RadToDeg(std::acos(c)));
    }

  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < rays.size(); ++i) {
    if (weights[i] <= 0) continue;
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - dirs[i] * dirs[i].transpose();
    a += weights[i] * p;
    b += weights[i] * p * rays[i].origin;
  }
  // The smallest eigenvalue of A measures how well depth is constrained; for two
  // rays at angle g it is about w * (1 - cos g).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  const double min_ev = eig.eigenvalues()(0) / wsum;
  const double limit = 1.0 - std::cos(DegToRad(options.min_angle_deg));
  if (!(min_ev > 0.5 * limit) || out.max_angle_deg < options.min_angle_deg ||
      out.max_angle_deg > 180.0 - options.min_angle_deg) {
    // Parallel or anti-parallel (a point on the line through the cameras).
    out.status = TriangulationStatus::kParallel;
    out.point = origin_mean;
  } else {
    out.point = a.ldlt().solve(b);
    out.status = TriangulationStatus::kOk;
  }
  if (!out.point.allFinite()) {
    out.point = origin_mean;
    out.status = TriangulationStatus::kParallel;
  }
  for (size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector3d v = out.point - rays[i].origin;
    out.depths[i] = v.dot(dirs[i]);
    out.residuals[i] = (v - out.depths[i] * dirs[i]).norm();
    if (out.status == TriangulationStatus::kOk && weights[i] > 0 && out.depths[i] <= 0)
      out.status = TriangulationStatus::kBehindCamera;
  }
  return out;
}

AzimuthTriangulation TriangulateFloorRays(const Eigen::Vector2d& oa, const Eigen::Vector2d& da_in,
                                          const Eigen::Vector2d& ob, const Eigen::Vector2d& db_in,
                                          const AzimuthTriangulationOptions& options) {
  AzimuthTriangulation out;
  const Eigen::Vector2d base = ob - oa;
  const double rho = base.norm();
  const double na = da_in.norm(), nb = db_in.norm();
  if (!(na > 0) || !(nb > 0) || !da_in.allFinite() || !db_in.allFinite()) {
    out.status = TriangulationStatus::kParallel;
    out.point = 0.5 * (oa + ob);
    out.tau_a = out.tau_b = options.max_range_m;
    return out;
  }
  const Eigen::Vector2d da = da_in / na, db = db_in / nb;
  const double cross = da.x() * db.y() - da.y() * db.x();
  const double sin_min = std::sin(DegToRad(options.min_angle_deg));
  if (std::fabs(cross) < sin_min) {
    // Collinear directions. If a looks at b and b looks at a, the person stands on
    // the baseline between them: depth is unobservable from azimuths alone.
    if (rho > 0 && da.dot(base) > 0 && db.dot(-base) > 0 && da.dot(db) < 0) {
      out.status = TriangulationStatus::kOnBaseline;
      out.point = 0.5 * (oa + ob);
      out.tau_a = out.tau_b = 0.5 * rho;
    } else {
      out.status = TriangulationStatus::kParallel;
      out.point = oa + options.max_range_m * da;
      out.tau_a = out.tau_b = options.max_range_m;
    }
    return out;
  }
  // oa + s da = ob + t db  ->  s = cross(base, db) / cross(da, db), t = cross(base, da) / cross
  const double s = (base.x() * db.y() - base.y() * db.x()) / cross;
  const double t = (base.x() * da.y() - base.y() * da.x()) / cross;
  out.point = oa + s * da;
  out.tau_a = std::min(std::fabs(s), options.max_range_m);
  out.tau_b = std::min(std::fabs(t), options.max_range_m);
  if (s <= 0 || t <= 0) {
    out.status = TriangulationStatus::kBehindCamera;
  } else if (s > options.max_range_m || t > options.max_range_m) {
    out.status = TriangulationStatus::kParallel;
    out.point = oa + out.tau_a * da;
  } else {
    out.status = TriangulationStatus::kOk;
  }
  return out;
}

AzimuthTriangulation TriangulateAzimuths(const RigCamera& a, double theta_a, const RigCamera& b,
                                         double theta_b,
                                         const AzimuthTriangulationOptions& options) {
  const Eigen::Vector3d da = a.AzimuthToWorldDirection(theta_a);
  const Eigen::Vector3d db = b.AzimuthToWorldDirection(theta_b);
  return TriangulateFloorRays(a.position.head<2>(), da.head<2>(), b.position.head<2>(),
                              db.head<2>(), options);
}

}  // namespace panopose
