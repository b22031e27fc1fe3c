#include "engine/skeleton/naive_triangulation.h"

#include <Eigen/Dense>

namespace panopose {

NaiveTriangulationResult TriangulatePose(const Rig& rig, const MultiViewPose2D& views,
                                         const NaiveTriangulationOptions& options) {
  NaiveTriangulationResult out;
  out.status.fill(TriangulationStatus::kTooFewRays);
  for (int j = 0; j < kNumJoints; ++j) {
    std::vector<Ray> rays;
    for (size_t c = 0; c < rig.cameras.size() && c < views.size(); ++c) {
      const RigCamera& cam = rig.cameras[c];
      if (cam.role != CameraRole::kInput || !views[c]) continue;
      const Keypoint2D& k = views[c]->joints[j];
      if (!k.present() || k.confidence < options.min_confidence) continue;
      if (auto ray = cam.PixelRay(k.px)) rays.push_back(*ray);
    }
    out.num_views[j] = static_cast<int>(rays.size());
    if (rays.size() < 2) continue;
    const RayTriangulation t = TriangulateRays(rays, options.rays);
    out.status[j] = t.status;
    if (t.ok() && t.point.allFinite()) {
      out.pose.joints[j] = t.point;
      out.pose.valid[j] = true;
      Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
      for (const Ray& r : rays) {
        const Eigen::Vector3d u = r.direction.normalized();
        a += Eigen::Matrix3d::Identity() - u * u.transpose();
      }
      const Eigen::Matrix3d inv = a.inverse();
      out.noise_factor[j] = inv.allFinite() ? inv.trace() : 1e6;
      double rss = 0;
      for (double d : t.residuals) rss += d * d;
      out.rss[j] = rss;
      out.dof[j] = 2 * static_cast<int>(rays.size()) - 3;
    }
  }
  return out;
}

}  // namespace panopose
