#include "engine/skeleton/naive_triangulation.h"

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
    }
  }
  return out;
}

}  // namespace panopose
