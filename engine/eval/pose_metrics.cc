#include "engine/eval/pose_metrics.h"

#include <Eigen/Geometry>

namespace panopose {

std::vector<Eigen::Vector3d> ProcrustesAlign(const std::vector<Eigen::Vector3d>& x,
                                             const std::vector<Eigen::Vector3d>& y) {
  const int n = static_cast<int>(x.size());
  if (n < 3 || y.size() != x.size()) return x;
  Eigen::Matrix3Xd X(3, n), Y(3, n);
  for (int i = 0; i < n; ++i) X.col(i) = x[i], Y.col(i) = y[i];
  const Eigen::Matrix4d T = Eigen::umeyama(X, Y, true);
  std::vector<Eigen::Vector3d> out(n);
  for (int i = 0; i < n; ++i) out[i] = T.topLeftCorner<3, 3>() * x[i] + T.topRightCorner<3, 1>();
  for (const auto& p : out)
    if (!p.allFinite()) return x;
  return out;
}

std::vector<Pose3D> IntersectValid(const std::vector<Pose3D>& a, const std::vector<Pose3D>& b) {
  std::vector<Pose3D> out = a;
  for (size_t f = 0; f < out.size(); ++f)
    for (int j = 0; j < kNumJoints; ++j) out[f].valid[j] = a[f].valid[j] && f < b.size() && b[f].valid[j];
  return out;
}

PoseErrors ComputePoseErrors(const std::vector<Pose3D>& estimate, const std::vector<Pose3D>& gt,
                             const std::vector<Pose3D>* mask) {
  PoseErrors e;
  std::array<double, kNumJoints> sum{};
  std::array<long, kNumJoints> cnt{};
  double total = 0, pa_total = 0;
  long pa_joints = 0;
  const size_t nf = std::min(estimate.size(), gt.size());
  for (size_t f = 0; f < nf; ++f) {
    std::vector<Eigen::Vector3d> x, y;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!estimate[f].valid[j] || !gt[f].valid[j]) continue;
      if (mask && (f >= mask->size() || !(*mask)[f].valid[j])) continue;
      const double d = (estimate[f].joints[j] - gt[f].joints[j]).norm();
      sum[j] += d, cnt[j]++, total += d, e.joints++;
      x.push_back(estimate[f].joints[j]);
      y.push_back(gt[f].joints[j]);
    }
    if (!x.empty()) e.frames++;
    if (x.size() >= 3) {
      const auto aligned = ProcrustesAlign(x, y);
      for (size_t i = 0; i < x.size(); ++i) pa_total += (aligned[i] - y[i]).norm();
      pa_joints += static_cast<long>(x.size());
      e.pa_frames++;
    }
  }
  e.mpjpe_mm = e.joints > 0 ? 1000.0 * total / e.joints : 0;
  e.pa_mpjpe_mm = pa_joints > 0 ? 1000.0 * pa_total / pa_joints : 0;
  for (int j = 0; j < kNumJoints; ++j) e.per_joint_mm[j] = cnt[j] > 0 ? 1000.0 * sum[j] / cnt[j] : 0;
  return e;
}

ReprojectionErrors ComputeReprojectionErrors(const RigCamera& camera,
                                             const std::vector<Pose3D>& estimate,
                                             const std::vector<std::optional<Pose2D>>& reference,
                                             const ReprojectionOptions& options) {
  struct FrameErr {
    double sum = 0, dist = 0;
    long n = 0;
  };
  std::vector<FrameErr> frames;
  const size_t nf = std::min(estimate.size(), reference.size());
  for (size_t f = 0; f < nf; ++f) {
    if (!reference[f]) continue;
    FrameErr fe;
    for (int j = 0; j < kNumJoints; ++j) {
      const Keypoint2D& k = reference[f]->joints[j];
      if (!estimate[f].valid[j] || !k.present() || k.confidence < options.min_confidence) continue;
      const auto px = camera.ProjectWorld(estimate[f].joints[j]);
      if (!px) continue;
      fe.sum += camera.model->PixelDifference(k.px, *px).norm();
      fe.n++;
    }
    if (fe.n == 0) continue;
    int anchor = estimate[f].valid[kNeck] ? kNeck : -1;
    for (int j = 0; anchor < 0 && j < kNumJoints; ++j)
      if (estimate[f].valid[j]) anchor = j;
    fe.dist = (estimate[f].joints[anchor] - camera.position).norm();
    frames.push_back(fe);
  }
  ReprojectionErrors r;
  double dist_sum = 0, raw = 0;
  for (const auto& fe : frames) dist_sum += fe.dist * fe.n, raw += fe.sum, r.joints += fe.n;
  r.frames = static_cast<int>(frames.size());
  if (r.joints == 0) return r;
  const double d_mean = dist_sum / r.joints;
  double norm = 0;
  for (const auto& fe : frames) norm += fe.sum * (d_mean > 0 ? fe.dist / d_mean : 1.0);
  r.mean_px = raw / r.joints;
  r.normalised_px = norm / r.joints;
  return r;
}

}  // namespace panopose
