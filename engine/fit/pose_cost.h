// Ceres cost functors of the per-frame skeleton fit (COLMAP style: the constructor
// stores the measurements, a templated operator() computes residuals, Create()
// builds the AutoDiffCostFunction).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "engine/fit/camera_projector.h"
#include "engine/fit/eq7_terms.h"
#include "engine/skeleton/kinematics.h"

namespace panopose {

// What stays fixed during one frame's solve: the base skeleton (previous frame),
// the bone lengths and the cameras.
struct PoseFitModel {
  Eigen::Vector3d base_root = Eigen::Vector3d::Zero();
  Eigen::Matrix3d base_root_rotation = Eigen::Matrix3d::Identity();
  std::array<Eigen::Matrix3d, kNumBones> base_local;
  std::array<double, kNumBones> lengths{};
  std::vector<CameraProjector> cameras;

  void SetBase(const SkeletonState& s) {
    base_root = s.root;
    base_root_rotation = s.root_rotation;
    base_local = LocalRotations(s);
  }
};

// One eq. 7 residual: joint `joint` projected into camera `camera` against `target`
// (an observation for lambda_cv, a motion target for lambda_mv / lambda_ac).
struct ProjectionEntry {
  int camera = 0;  // index into PoseFitModel::cameras
  int joint = 0;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double weight = 1.0;  // lambda weight (x confidence for lambda_cv)
  bool robust = false;  // apply the Cauchy part of the shaping
};

// All eq. 7 residuals of one frame in one block: the forward kinematics run once
// per evaluation and every (camera, joint) projection once. Residuals: 2 per entry.
class SkeletonProjectionCost {
 public:
  SkeletonProjectionCost(std::shared_ptr<const PoseFitModel> model, std::vector<ProjectionEntry> entries,
                         ResidualShaping shaping)
      : model_(std::move(model)), entries_(std::move(entries)), shaping_(shaping) {
    shaping_plain_ = shaping_;
    shaping_plain_.robust_px = 0;
  }

  template <typename T>
  bool operator()(const T* x, T* residuals) const {
    return Evaluate(x, model_->lengths.data(), residuals);
  }

  // The shared body: `lengths` constants (double) or unknowns (T).
  template <typename T, typename L>
  bool Evaluate(const T* x, const L* lengths, T* residuals) const {
    std::array<std::array<T, 3>, kNumJoints> joints;
    ForwardKinematics(model_->base_root, model_->base_root_rotation, model_->base_local, lengths, x, &joints);
    const int num_cams = static_cast<int>(model_->cameras.size());
    std::vector<std::array<T, 2>> px(static_cast<size_t>(num_cams) * kNumJoints);
    std::vector<char> done(px.size(), 0);
    for (size_t i = 0; i < entries_.size(); ++i) {
      const ProjectionEntry& e = entries_[i];
      const size_t k = static_cast<size_t>(e.camera) * kNumJoints + e.joint;
      const CameraProjector& cam = model_->cameras[e.camera];
      if (!done[k]) {
        cam.Project(joints[e.joint].data(), px[k].data());
        done[k] = 1;
      }
      T* r = residuals + 2 * i;
      cam.Residual(e.target.data(), px[k].data(), r);
      (e.robust ? shaping_ : shaping_plain_).Apply(e.weight, r);
    }
    return true;
  }

  static ceres::CostFunction* Create(std::shared_ptr<const PoseFitModel> model,
                                     std::vector<ProjectionEntry> entries, ResidualShaping shaping) {
    const int n = 2 * static_cast<int>(entries.size());
    return new ceres::AutoDiffCostFunction<SkeletonProjectionCost, ceres::DYNAMIC, kNumPoseParams>(
        new SkeletonProjectionCost(std::move(model), std::move(entries), shaping), n);
  }

 private:
  std::shared_ptr<const PoseFitModel> model_;
  std::vector<ProjectionEntry> entries_;
  ResidualShaping shaping_, shaping_plain_;
};

// The same residuals as SkeletonProjectionCost with a closed-form Jacobian (ours, for
// speed; SkeletonProjectionCost stays the autodiff reference it is tested against).
// With G_b the global rotation of bone b at the current increments and J_r the
// right Jacobian of SO(3) (d/dw Exp(w) v = -Exp(w) [v]x J_r(w)):
//   d p_d / d t       = I                                 (root translation)
//   d p_d / d w_root  = -[p_d - p_neck]x G_root J_r(w_root)
//   d p_d / d w_b     = -[p_d - p_parent(b)]x G_b J_r(w_b)  for d below bone b
// The 2x3 projection Jacobian and the 2x2 Jacobian of the residual shaping come
// from small Jets (3 and 2 dimensions) of the same templated code.
class SkeletonProjectionAnalyticCost : public ceres::CostFunction {
 public:
  SkeletonProjectionAnalyticCost(std::shared_ptr<const PoseFitModel> model, std::vector<ProjectionEntry> entries,
                                 ResidualShaping shaping);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::shared_ptr<const PoseFitModel> model_;
  std::vector<ProjectionEntry> entries_;
  ResidualShaping shaping_, shaping_plain_;
};

// A prior on the root translation increment of a single-view frame (ours): the
// root should be at `target` (world metres, as an increment on the base root),
// the constant-velocity extrapolation from the last two-view frames. Residuals:
// sqrt(weight) * (x[0..2] - target); exact Jacobian.
class RootPriorCost : public ceres::SizedCostFunction<3, kNumPoseParams> {
 public:
  RootPriorCost(const Eigen::Vector3d& target_increment, double weight)
      : target_(target_increment), sqrt_w_(std::sqrt(weight)) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (int i = 0; i < 3; ++i) residuals[i] = sqrt_w_ * (parameters[0][i] - target_[i]);
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + 3 * kNumPoseParams, 0.0);
      for (int i = 0; i < 3; ++i) jacobians[0][i * kNumPoseParams + i] = sqrt_w_;
    }
    return true;
  }

 private:
  Eigen::Vector3d target_;
  double sqrt_w_;
};

// Floor contact (ours, FitOptions::single_view_floor_weight): in a frame one camera
// sees, the lower ankle (chosen on the base skeleton) at the person's usual lower
// ankle height h: sqrt(w) (z_ankle - h). One camera's rays leave the legs' depth to
// the temporal terms, and the feet drift off the floor; this keeps them on it.
class FloorContactCost {
 public:
  FloorContactCost(std::shared_ptr<const PoseFitModel> model, int joint, double height, double weight)
      : model_(std::move(model)), joint_(joint), height_(height), sqrt_w_(std::sqrt(weight)) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    std::array<std::array<T, 3>, kNumJoints> joints;
    ForwardKinematics(model_->base_root, model_->base_root_rotation, model_->base_local, model_->lengths.data(), x,
                      &joints);
    residual[0] = T(sqrt_w_) * (joints[joint_][2] - T(height_));
    return true;
  }
  static ceres::CostFunction* Create(std::shared_ptr<const PoseFitModel> model, int joint, double height,
                                     double weight) {
    return new ceres::AutoDiffCostFunction<FloorContactCost, 1, kNumPoseParams>(
        new FloorContactCost(std::move(model), joint, height, weight));
  }

 private:
  std::shared_ptr<const PoseFitModel> model_;
  int joint_;
  double height_, sqrt_w_;
};

// A one-sided residual sqrt(w) max(0, Derived::ShortBy(x)) over the pose increments
// (ShortBy in metres, <= 0 where the pose is acceptable). Almost every frame's pose
// is well inside, so the residual is evaluated in doubles first; the Jacobian
// (autodiff) is computed only where the term is active.
template <class Derived>
class OneSidedPoseCost : public ceres::SizedCostFunction<1, kNumPoseParams> {
 public:
  OneSidedPoseCost(std::shared_ptr<const PoseFitModel> model, double margin, double weight)
      : model_(std::move(model)), margin_(margin), sqrt_w_(std::sqrt(weight)) {}

  static ceres::CostFunction* Create(std::shared_ptr<const PoseFitModel> model, double margin, double weight) {
    return new Derived(std::move(model), margin, weight);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Derived& self = static_cast<const Derived&>(*this);
    const double* x = parameters[0];
    const double short_by = self.ShortBy(x);
    residuals[0] = short_by > 0 ? sqrt_w_ * short_by : 0.0;
    if (!jacobians || !jacobians[0]) return true;
    std::fill(jacobians[0], jacobians[0] + kNumPoseParams, 0.0);
    if (short_by <= 0) return true;
    using J = ceres::Jet<double, kNumPoseParams>;
    std::array<J, kNumPoseParams> xj;
    for (int i = 0; i < kNumPoseParams; ++i) xj[i] = J(x[i], i);
    const J r = self.ShortBy(xj.data());
    for (int i = 0; i < kNumPoseParams; ++i) jacobians[0][i] = sqrt_w_ * r.v[i];
    return true;
  }

 protected:
  std::shared_ptr<const PoseFitModel> model_;
  double margin_;  // metres

 private:
  double sqrt_w_;
};

// The offsets from the neck of joints whose bones leave the neck (nose, shoulders,
// hips): each bone's global direction times its length. The root translation cancels
// in their differences, so only the root rotation and these bones are evaluated.
template <typename T>
class NeckOffsets {
 public:
  NeckOffsets(const PoseFitModel& model, const T* x) : model_(model), x_(x) {
    IncrementedRootRotation(model.base_root_rotation, x, root_rot_.data());
  }
  std::array<T, 3> operator()(int joint) const {
    const int b = BoneOfJoint(joint);
    std::array<T, 9> g;
    IncrementedBoneRotation(root_rot_.data(), model_.base_local[b], x_ + 6 + 3 * b, g.data());
    return {model_.lengths[b] * g[0], model_.lengths[b] * g[3], model_.lengths[b] * g[6]};
  }

 private:
  const PoseFitModel& model_;
  const T* x_;
  std::array<T, 9> root_rot_;
};

// The two shoulder bones' lengths (the span of a neck at the shoulders' midpoint).
inline double ShoulderWidth(const PoseFitModel& model) {
  return std::max(model.lengths[BoneOfJoint(kRShoulder)] + model.lengths[BoneOfJoint(kLShoulder)], 1e-6);
}

// Facing (ours, FitOptions::facing_weight): the nose in front of the shoulder line.
// With f = (l_shoulder - r_shoulder) x up, the floor normal of the shoulder line
// pointing to the front, scaled by the two shoulder bones' lengths (so it is the unit
// normal for a level shoulder line and fades as the line turns vertical, where the
// facing is undefined), the residual is one-sided:
//   sqrt(w) max(0, m - (nose - neck) . f / (l_rs + l_ls)).
// Only the root and the three bones leaving the neck to the nose and the shoulders
// are evaluated (the other bones do not move these joints).
class FacingCost : public OneSidedPoseCost<FacingCost> {
 public:
  using OneSidedPoseCost::OneSidedPoseCost;

  // How far the nose is short of the margin (metres; <= 0: the term is inactive).
  template <typename T>
  T ShortBy(const T* x) const {
    const NeckOffsets<T> offset(*model_, x);
    const std::array<T, 3> nose = offset(kNose), rs = offset(kRShoulder), ls = offset(kLShoulder);
    const T dx = ls[0] - rs[0], dy = ls[1] - rs[1];  // (dx, dy, .) x (0, 0, 1) = (dy, -dx, 0)
    const T ahead = (nose[0] * dy - nose[1] * dx) / T(ShoulderWidth(*model_));
    return T(margin_) - ahead;
  }
};

// Hip side (ours, FitOptions::hip_side_weight): the left hip on the left of the right
// hip, along the shoulder line. The skeleton has no pelvis (each hip hangs from the
// neck on its own bone), so one camera's ray can take a hip across to the other side,
// a twist of the pelvis against the shoulders that the spine cannot make. One-sided:
//   sqrt(w) max(0, m - (l_hip - r_hip) . (l_shoulder - r_shoulder) / (l_rs + l_ls)).
// The shoulder line's direction in 3D (not on the floor), so it measures the twist in
// any posture. Only the root and the four bones leaving the neck to the hips and
// shoulders are evaluated.
class HipSideCost : public OneSidedPoseCost<HipSideCost> {
 public:
  using OneSidedPoseCost::OneSidedPoseCost;

  // How far the hips are short of the margin along the shoulder line (metres).
  template <typename T>
  T ShortBy(const T* x) const {
    const NeckOffsets<T> offset(*model_, x);
    const std::array<T, 3> rs = offset(kRShoulder), ls = offset(kLShoulder), rh = offset(kRHip),
                           lh = offset(kLHip);
    T along(0.0);
    for (int k = 0; k < 3; ++k) along += (lh[k] - rh[k]) * (ls[k] - rs[k]);
    return T(margin_) - along / T(ShoulderWidth(*model_));
  }
};

// Eq. 7's temporal terms for the windowed smoother (FitOptions::smoother_window,
// ours: the paper solves each frame given the previous ones) with the previous
// frames' projections unknowns too: for frame n and every (camera, joint) entry,
//   lambda_mv: sqrt(w_mv) (r_n - r_{n-1} - psi)                          (eq. 7)
//   lambda_ac: sqrt(w_ac) (sigma(r_{n-1}, r_n) - sigma(r_{n-2}, r_{n-1})) (eq. 7, eq. 4)
// Each of the up to three frames n-2, n-1, n is either free (a parameter block of
// increments on its base skeleton; its projections px = base px - R with R the
// analytic cost's residual against the base projections, exact) or fixed (constant
// projections). Slots are ordered oldest first; the parameter blocks are the free
// slots in that order. s = 2 (plain least squares) only.
class TemporalSmoothingCost : public ceres::CostFunction {
 public:
  struct Slot {
    std::shared_ptr<const PoseFitModel> model;  // null: fixed
    // Projections [camera][joint]: the base skeleton's (free) or the constants (fixed).
    std::vector<std::array<Eigen::Vector2d, kNumJoints>> px;
  };
  struct Entry {
    int camera = 0, joint = 0;
    Eigen::Vector2d psi = Eigen::Vector2d::Zero();
    double weight_mv = 0, weight_ac = 0;  // weight_ac needs three slots
  };
  // `slots`: 2 or 3 (n-1, n or n-2, n-1, n); the last one (frame n) must be free.
  TemporalSmoothingCost(std::vector<Slot> slots, std::vector<Entry> entries);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::vector<Slot> slots_;
  std::vector<Entry> entries_;
  std::vector<std::unique_ptr<SkeletonProjectionAnalyticCost>> inner_;  // per slot (null: fixed)
  std::vector<int> block_of_slot_;                                     // -1: fixed
};

// The right Jacobian of SO(3) at axis-angle w (row-major 3x3 into `out`).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w);
// [v]x, the cross-product matrix: Skew(v) u = v x u.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);
// The rotation of axis-angle w (3 values), Exp(w).
Eigen::Matrix3d ExpSO3(const double* w);

// The same residuals with the bone lengths as a second parameter block (17
// values): used to refine the lengths jointly over many frames.
class SkeletonLengthsProjectionCost {
 public:
  SkeletonLengthsProjectionCost(std::shared_ptr<const PoseFitModel> model, std::vector<ProjectionEntry> entries,
                                ResidualShaping shaping)
      : inner_(std::move(model), std::move(entries), shaping) {}

  template <typename T>
  bool operator()(const T* x, const T* lengths, T* residuals) const {
    return inner_.Evaluate(x, lengths, residuals);
  }

  static ceres::CostFunction* Create(std::shared_ptr<const PoseFitModel> model,
                                     std::vector<ProjectionEntry> entries, ResidualShaping shaping) {
    const int n = 2 * static_cast<int>(entries.size());
    return new ceres::AutoDiffCostFunction<SkeletonLengthsProjectionCost, ceres::DYNAMIC, kNumPoseParams,
                                           kNumBones>(
        new SkeletonLengthsProjectionCost(std::move(model), std::move(entries), shaping), n);
  }

 private:
  SkeletonProjectionCost inner_;
};

// A pull of the increments towards zero (the solve's start: the previous frame's
// skeleton). It fixes the gauge (twist about a bone moves nothing but its children,
// which can compensate), keeps the normal equations regular, holds the depth of a
// person seen by one camera only, and, at FitOptions' rotation weight, is a prior on
// each bone's rotation change per frame that holds limbs no camera sees
// (docs/fitting.md "Per-frame solver and increment damping").
// Residuals: sqrt(w_t) * translation (3), sqrt(w_r) * rotations.
class IncrementDampingCost : public ceres::SizedCostFunction<kNumPoseParams, kNumPoseParams> {
 public:
  IncrementDampingCost(double translation_weight, double rotation_weight)
      : sqrt_t_(std::sqrt(translation_weight)), sqrt_r_(std::sqrt(rotation_weight)) {}

  // Closed form (the Jacobian is diagonal and constant; tests check it against
  // numeric differentiation).
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    for (int i = 0; i < kNumPoseParams; ++i) residuals[i] = Weight(i) * x[i];
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + kNumPoseParams * kNumPoseParams, 0.0);
      for (int i = 0; i < kNumPoseParams; ++i) jacobians[0][i * kNumPoseParams + i] = Weight(i);
    }
    return true;
  }

  static ceres::CostFunction* Create(double translation_weight, double rotation_weight) {
    return new IncrementDampingCost(translation_weight, rotation_weight);
  }

 private:
  double Weight(int i) const { return i < 3 ? sqrt_t_ : sqrt_r_; }
  double sqrt_t_, sqrt_r_;
};

}  // namespace panopose
