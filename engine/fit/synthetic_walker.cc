#include "engine/fit/synthetic_walker.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "engine/skeleton/bone_lengths.h"

namespace panopose {
namespace {

Eigen::Vector3d Swing(double a, const Eigen::Vector3d& side_bias) {
  // Down (-Z) rotated forward (+X) by a, in the body frame, plus a small sideways part.
  return (Eigen::Vector3d(std::sin(a), 0, -std::cos(a)) + side_bias).normalized();
}

}  // namespace

std::array<double, kNumBones> WalkerBoneLengths(const WalkerSpec& w) {
  auto l = DefaultBoneLengths(w.height_m);
  for (int b = 0; b < kNumBones; ++b) {
    const int c = kBones[b].child;
    if (c == kRElbow || c == kLElbow || c == kRWrist || c == kLWrist) l[b] *= w.arm_ratio;
    if (c == kRKnee || c == kLKnee || c == kRAnkle || c == kLAnkle) l[b] *= w.leg_ratio;
  }
  return l;
}

Pose3D WalkerPose(const WalkerSpec& w, double t) {
  const auto len = WalkerBoneLengths(w);
  Eigen::Vector2d xy, fwd2;
  if (w.radius_m > 0) {
    const double a = w.phase + w.speed_mps * t / w.radius_m;
    xy = w.centre + w.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    fwd2 = Eigen::Vector2d(-std::sin(a), std::cos(a));
  } else {
    const double d = (w.to - w.from).norm();
    double s = std::fmod(w.phase * 2 * d + w.speed_mps * t, 2 * d);
    const Eigen::Vector2d dir = (w.to - w.from) / d;
    if (s < d) xy = w.from + s * dir, fwd2 = dir;
    else xy = w.to - (s - d) * dir, fwd2 = -dir;
  }
  const double stride_hz = w.speed_mps / (0.8 * w.height_m);  // gait cycles per second
  const double g = 2 * kPi * stride_hz * t;
  const double swing = 0.45 * std::sin(g);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d fwd(fwd2.x(), fwd2.y(), 0);
  const Eigen::Vector3d left = up.cross(fwd).normalized();
  Eigen::Matrix3d body;
  body << fwd, left, up;

  // Bone directions in the body frame by child joint.
  auto dir = [&](int child) -> Eigen::Vector3d {
    switch (child) {
      case kRElbow: return Swing(-0.7 * swing, {0, -0.15, 0});
      case kLElbow: return Swing(0.7 * swing, {0, 0.15, 0});
      case kRWrist: return Swing(-0.7 * swing + 0.35 + 0.2 * std::sin(g), {0, -0.1, 0});
      case kLWrist: return Swing(0.7 * swing + 0.35 - 0.2 * std::sin(g), {0, 0.1, 0});
      case kRKnee: return Swing(swing, {0, 0, 0});
      case kLKnee: return Swing(-swing, {0, 0, 0});
      case kRAnkle: return Swing(swing - 0.3 * (1 + std::cos(g)), {0, 0, 0});
      case kLAnkle: return Swing(-swing - 0.3 * (1 - std::cos(g)), {0, 0, 0});
      default: return NeutralDirection(BoneOfJoint(child));
    }
  };
  Pose3D p;
  const double neck_h = 0.818 * w.height_m + 0.015 * std::cos(2 * g);
  p.joints[kNeck] = Eigen::Vector3d(xy.x(), xy.y(), neck_h);
  for (int b = 0; b < kNumBones; ++b)
    p.joints[kBones[b].child] = p.joints[kBones[b].parent] + len[b] * body * dir(kBones[b].child);
  p.valid.fill(true);
  return p;
}

SyntheticScene MakeSyntheticScene(const Rig& rig, const SyntheticSceneSpec& spec) {
  SyntheticScene out;
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uni(0, 1);
  const size_t np = spec.people.size();
  out.gt.resize(np);
  out.observed.resize(np);
  out.clean.resize(np);
  for (size_t p = 0; p < np; ++p) {
    out.gt_bones.push_back(WalkerBoneLengths(spec.people[p]));
    out.observed[p].person_id = out.clean[p].person_id = static_cast<int>(p);
  }
  for (int f = 0; f < spec.frames; ++f) {
    const double t = f / spec.fps;
    for (size_t p = 0; p < np; ++p) {
      const Pose3D pose = WalkerPose(spec.people[p], t);
      out.gt[p].push_back(pose);
      const bool hidden = static_cast<int>(p) == spec.hide_person && f >= spec.hide_from && f < spec.hide_to;
      MultiViewPose2D obs(rig.cameras.size()), clean(rig.cameras.size());
      for (size_t c = 0; c < rig.cameras.size(); ++c) {
        const RigCamera& cam = rig.cameras[c];
        Pose2D exact, noisy;
        int seen = 0;
        for (int j = 0; j < kNumJoints; ++j) {
          const auto px = cam.ProjectWorld(pose.joints[j]);
          // Draw every random number regardless of visibility so scenes stay
          // comparable across options.
          const double nx = gauss(rng), ny = gauss(rng), drop = uni(rng), conf = uni(rng),
                       out_p = uni(rng), out_a = uni(rng), out_r = uni(rng);
          if (!px || !cam.model->InImage(*px)) continue;
          exact.joints[j] = {*px, 1.0};
          ++seen;
          if (drop < spec.noise.dropout) continue;
          Eigen::Vector2d q = *px + spec.noise.sigma_px * Eigen::Vector2d(nx, ny);
          if (out_p < spec.noise.outlier)
            q += (30 + 90 * out_r) * Eigen::Vector2d(std::cos(2 * kPi * out_a), std::sin(2 * kPi * out_a));
          if (cam.model->wraps_horizontally()) q.x() = WrapPositive(q.x() + 0.5, cam.model->width()) - 0.5;
          const double k = spec.noise.min_confidence +
                           (spec.noise.max_confidence - spec.noise.min_confidence) * conf;
          noisy.joints[j] = {q, spec.noise.sigma_px > 0 || spec.noise.dropout > 0 ? k : 1.0};
        }
        const double sw = uni(rng), which = uni(rng);
        if (sw < spec.noise.swap) {
          for (int j = 0; j < kNumJoints; ++j) {
            const int m = kJointMirror[j];
            if (m <= j) continue;
            const bool leg = j == kRHip || j == kRKnee || j == kRAnkle;
            if (which < 0.5 || leg) std::swap(noisy.joints[j], noisy.joints[m]);
          }
        }
        if (seen == 0 || hidden) continue;
        clean[c] = exact;
        obs[c] = noisy;
      }
      out.observed[p].frames.push_back(obs);
      out.clean[p].frames.push_back(clean);
    }
  }
  return out;
}

}  // namespace panopose
