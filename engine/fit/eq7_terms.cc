#include "engine/fit/eq7_terms.h"

namespace panopose {

double Eq7Objective(const Eq7Terms& t, double s) {
  return std::pow(t.cv, s) + std::pow(t.mv, s) + std::pow(t.ac, s);  // eq. 7
}

Eigen::Vector2d MotionTarget(const Eigen::Vector2d& previous, const Eigen::Vector2d& psi) {
  return previous + psi;  // eq. 7, lambda_mv
}

Eigen::Vector2d AccelerationTarget(const CameraProjector& camera, const Eigen::Vector2d& before_previous,
                                   const Eigen::Vector2d& previous) {
  // eq. 7, lambda_ac: sigma(r'', r') = sigma(r', r) <=> r = r' + sigma(r', r'') (eq. 4).
  return previous + camera.Difference(previous, before_previous);
}

std::array<Eigen::Vector2d, kNumJoints> MeanJointMotion(const CameraProjector& camera,
                                                        const std::vector<const Pose2D*>& frames,
                                                        double min_confidence) {
  std::array<Eigen::Vector2d, kNumJoints> sum;
  std::array<int, kNumJoints> n{};
  sum.fill(Eigen::Vector2d::Zero());
  for (size_t f = 1; f < frames.size(); ++f) {
    const Pose2D *a = frames[f - 1], *b = frames[f];
    if (!a || !b) continue;
    for (int j = 0; j < kNumJoints; ++j) {
      const Keypoint2D &ka = a->joints[j], &kb = b->joints[j];
      if (!ka.present() || !kb.present() || ka.confidence < min_confidence ||
          kb.confidence < min_confidence)
        continue;
      sum[j] += camera.Difference(kb.px, ka.px);
      ++n[j];
    }
  }
  for (int j = 0; j < kNumJoints; ++j) sum[j] = n[j] > 0 ? Eigen::Vector2d(sum[j] / n[j]) : Eigen::Vector2d::Zero();
  return sum;
}

double ResidualShaping::Cost(double z, double weight) const {
  double e[2] = {std::sqrt(std::max(z, 0.0)), 0.0};
  Apply(weight, e);
  return e[0] * e[0];
}

}  // namespace panopose
