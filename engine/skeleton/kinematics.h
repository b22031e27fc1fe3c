// The fitted skeleton's parameterisation (section 3.3, after Malleson et al.):
// a root at the neck and one rotation per bone down the kinematic tree
// (kJointParent), with fixed bone lengths.
//
// Convention: every bone b has a global rotation G_b and points along its local +X:
//   joint[child] = joint[parent] + length_b * G_b * e_x.
// The chain composes local rotations: G_b = G_parent(b) * L_b, where G_parent(b) is
// the rotation of the bone ending at the parent joint (the root rotation G_root for
// the five bones leaving the neck).
//
// Per-frame fit parameters are increments on the previous frame's skeleton (the
// paper's "base skeleton"), so every solve starts at zero, far from the axis-angle
// singularity at pi:
//   x[0..2]   root translation (metres, world)
//   x[3..5]   axis-angle increment of the root rotation: G_root' = G_root Exp(x[3..5])
//   x[6+3b..] axis-angle increment of bone b's local rotation: L_b' = L_b Exp(.)
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/rotation.h>

#include "engine/data/pose2d.h"
#include "engine/skeleton/skeleton_def.h"

namespace panopose {

constexpr int kNumPoseParams = 6 + 3 * kNumBones;  // 57

struct SkeletonState {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();  // neck, world metres
  Eigen::Matrix3d root_rotation = Eigen::Matrix3d::Identity();
  std::array<Eigen::Matrix3d, kNumBones> bone_rotation;  // global G_b
  SkeletonState() { bone_rotation.fill(Eigen::Matrix3d::Identity()); }
};

// The rotation the bone ending at `joint` inherits from (G_root for the neck).
inline const Eigen::Matrix3d& ParentRotation(const SkeletonState& s, int bone) {
  const int p = kBones[bone].parent;
  return p == kNeck ? s.root_rotation : s.bone_rotation[BoneOfJoint(p)];
}

// Local rotations L_b = G_parent(b)^T G_b (indexed like kBones).
std::array<Eigen::Matrix3d, kNumBones> LocalRotations(const SkeletonState& s);

// Joint positions of a state (no parameters), all valid.
Pose3D StatePose(const SkeletonState& s, const std::array<double, kNumBones>& lengths);

// A state whose bones point along `directions` (unit, world, indexed like kBones),
// with the root at `root` and root rotation `root_rotation`.
SkeletonState StateFromDirections(const Eigen::Vector3d& root, const Eigen::Matrix3d& root_rotation,
                                  const std::array<Eigen::Vector3d, kNumBones>& directions);

// Applies the increments `x` (kNumPoseParams values) to `base`; rotations are
// re-orthonormalised.
SkeletonState ApplyIncrement(const SkeletonState& base, const double* x);

// Row-major 3x3 helpers for autodiff.
template <typename T>
void Mat3Mul(const T* a, const T* b, T* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

// a (T) times b (constant), row-major.
template <typename T>
void Mat3MulConst(const T* a, const Eigen::Matrix3d& b, T* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b(0, c) + a[3 * r + 1] * b(1, c) + a[3 * r + 2] * b(2, c);
}

// The root rotation at the increments x: base_root_rotation Exp(x[3..5]) (row-major).
template <typename T>
void IncrementedRootRotation(const Eigen::Matrix3d& base_root_rotation, const T* x, T* out) {
  T inc[9];
  ceres::AngleAxisToRotationMatrix(x + 3, ceres::RowMajorAdapter3x3(inc));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = base_root_rotation(r, 0) * inc[c] + base_root_rotation(r, 1) * inc[3 + c] +
                       base_root_rotation(r, 2) * inc[6 + c];
}

// A bone's global rotation at its increment w (3 values): G_parent L_b Exp(w)
// (row-major; parent_rot at the increments too).
template <typename T>
void IncrementedBoneRotation(const T* parent_rot, const Eigen::Matrix3d& base_local, const T* w, T* out) {
  T tmp[9], inc[9];
  Mat3MulConst(parent_rot, base_local, tmp);
  ceres::AngleAxisToRotationMatrix(w, ceres::RowMajorAdapter3x3(inc));
  Mat3Mul(tmp, inc, out);
}

// Forward kinematics of the increments `x` on a base skeleton given by its root,
// root rotation and local rotations. `lengths` (kNumBones values) may be constants
// (L = double) or unknowns (L = T). Writes 18 joints (3 each).
template <typename T, typename L>
void ForwardKinematics(const Eigen::Vector3d& base_root, const Eigen::Matrix3d& base_root_rotation,
                       const std::array<Eigen::Matrix3d, kNumBones>& base_local, const L* lengths, const T* x,
                       std::array<std::array<T, 3>, kNumJoints>* joints) {
  std::array<std::array<T, 9>, kNumBones> global;
  std::array<T, 9> root_rot;
  IncrementedRootRotation(base_root_rotation, x, root_rot.data());
  for (int k = 0; k < 3; ++k) (*joints)[kNeck][k] = T(base_root[k]) + x[k];
  for (int b = 0; b < kNumBones; ++b) {
    const int p = kBones[b].parent, c = kBones[b].child;
    const T* parent_rot = p == kNeck ? root_rot.data() : global[BoneOfJoint(p)].data();
    IncrementedBoneRotation(parent_rot, base_local[b], x + 6 + 3 * b, global[b].data());
    for (int k = 0; k < 3; ++k) (*joints)[c][k] = (*joints)[p][k] + lengths[b] * global[b][3 * k];
  }
}

}  // namespace panopose
