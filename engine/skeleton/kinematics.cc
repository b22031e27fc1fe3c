#include "engine/skeleton/kinematics.h"

namespace panopose {
namespace {

Eigen::Matrix3d Orthonormalise(const Eigen::Matrix3d& m) {
  return Eigen::Quaterniond(m).normalized().toRotationMatrix();
}

}  // namespace

std::array<Eigen::Matrix3d, kNumBones> LocalRotations(const SkeletonState& s) {
  std::array<Eigen::Matrix3d, kNumBones> l;
  for (int b = 0; b < kNumBones; ++b) l[b] = ParentRotation(s, b).transpose() * s.bone_rotation[b];
  return l;
}

Pose3D StatePose(const SkeletonState& s, const std::array<double, kNumBones>& lengths) {
  Pose3D p;
  p.joints[kNeck] = s.root;
  p.valid.fill(true);
  for (int b = 0; b < kNumBones; ++b)
    p.joints[kBones[b].child] =
        p.joints[kBones[b].parent] + lengths[b] * s.bone_rotation[b].col(0);
  return p;
}

SkeletonState StateFromDirections(const Eigen::Vector3d& root, const Eigen::Matrix3d& root_rotation,
                                  const std::array<Eigen::Vector3d, kNumBones>& directions) {
  SkeletonState s;
  s.root = root;
  s.root_rotation = Orthonormalise(root_rotation);
  for (int b = 0; b < kNumBones; ++b) {
    // The rotation taking the parent's +X to the bone direction, applied on top of
    // the parent's rotation: keeps twist continuous down the chain.
    const Eigen::Matrix3d& parent = ParentRotation(s, b);
    const Eigen::Vector3d from = parent.col(0);
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(from, directions[b].normalized());
    s.bone_rotation[b] = Orthonormalise(q.toRotationMatrix() * parent);
  }
  return s;
}

SkeletonState ApplyIncrement(const SkeletonState& base, const double* x) {
  const auto local = LocalRotations(base);
  auto exp = [](const double* w) {
    Eigen::Matrix3d r;
    ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(r.data()));
    return r;
  };
  SkeletonState s;
  s.root = base.root + Eigen::Vector3d(x[0], x[1], x[2]);
  s.root_rotation = Orthonormalise(base.root_rotation * exp(x + 3));
  for (int b = 0; b < kNumBones; ++b)
    s.bone_rotation[b] = Orthonormalise(ParentRotation(s, b) * local[b] * exp(x + 6 + 3 * b));
  return s;
}

}  // namespace panopose
