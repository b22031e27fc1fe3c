#include "engine/fit/pose_cost.h"

namespace panopose {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d ExpSO3(const double* w) {
  Eigen::Matrix3d r;
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(r.data()));
  return r;
}

// Ancestor bones of every joint (the bone ending at it first), root excluded.
struct Chains {
  std::array<std::vector<int>, kNumJoints> bones;
  Chains() {
    for (int j = 0; j < kNumJoints; ++j)
      for (int k = j; k != kNeck; k = kJointParent[k]) bones[j].push_back(BoneOfJoint(k));
  }
};
const Chains& AncestorChains() {
  static const Chains c;
  return c;
}

}  // namespace

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  const Eigen::Matrix3d k = Skew(w);
  if (t2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * k + (1.0 / 6.0) * k * k;
  const double t = std::sqrt(t2);
  return Eigen::Matrix3d::Identity() - (1 - std::cos(t)) / t2 * k + (t - std::sin(t)) / (t2 * t) * k * k;
}

SkeletonProjectionAnalyticCost::SkeletonProjectionAnalyticCost(std::shared_ptr<const PoseFitModel> model,
                                                               std::vector<ProjectionEntry> entries,
                                                               ResidualShaping shaping)
    : model_(std::move(model)), entries_(std::move(entries)), shaping_(shaping) {
  shaping_plain_ = shaping_;
  shaping_plain_.robust_px = 0;
  set_num_residuals(2 * static_cast<int>(entries_.size()));
  mutable_parameter_block_sizes()->push_back(kNumPoseParams);
}

bool SkeletonProjectionAnalyticCost::Evaluate(double const* const* parameters, double* residuals,
                                              double** jacobians) const {
  const double* x = parameters[0];
  const PoseFitModel& m = *model_;
  // Forward kinematics in doubles (the same composition as ForwardKinematics).
  std::array<Eigen::Vector3d, kNumJoints> p;
  std::array<Eigen::Matrix3d, kNumBones> g;
  const Eigen::Matrix3d root_rot = m.base_root_rotation * ExpSO3(x + 3);
  p[kNeck] = m.base_root + Eigen::Vector3d(x[0], x[1], x[2]);
  for (int b = 0; b < kNumBones; ++b) {
    const int pa = kBones[b].parent, c = kBones[b].child;
    const Eigen::Matrix3d& parent_rot = pa == kNeck ? root_rot : g[BoneOfJoint(pa)];
    g[b] = parent_rot * m.base_local[b] * ExpSO3(x + 6 + 3 * b);
    p[c] = p[pa] + m.lengths[b] * g[b].col(0);
  }

  const bool want_j = jacobians != nullptr && jacobians[0] != nullptr;
  // d p_j / d x (3 x 57) for the joints that are needed.
  using JointJac = Eigen::Matrix<double, 3, kNumPoseParams>;
  std::array<JointJac, kNumJoints> jp;
  std::array<char, kNumJoints> jp_done{};
  std::array<Eigen::Matrix3d, kNumBones> gjr;  // G_b J_r(w_b), lazily
  std::array<char, kNumBones> gjr_done{};
  Eigen::Matrix3d root_gjr;
  if (want_j) root_gjr = root_rot * RightJacobianSO3(Eigen::Vector3d(x[3], x[4], x[5]));
  auto joint_jac = [&](int j) -> const JointJac& {
    if (jp_done[j]) return jp[j];
    JointJac& J = jp[j];
    J.setZero();
    J.block<3, 3>(0, 0).setIdentity();
    if (j != kNeck) {
      J.block<3, 3>(0, 3) = -Skew(p[j] - p[kNeck]) * root_gjr;
      for (int b : AncestorChains().bones[j]) {
        if (!gjr_done[b]) {
          gjr[b] = g[b] * RightJacobianSO3(Eigen::Vector3d(x[6 + 3 * b], x[7 + 3 * b], x[8 + 3 * b]));
          gjr_done[b] = 1;
        }
        J.block<3, 3>(0, 6 + 3 * b) = -Skew(p[j] - p[kBones[b].parent]) * gjr[b];
      }
    }
    jp_done[j] = 1;
    return J;
  };

  using J3 = ceres::Jet<double, 3>;
  using J2 = ceres::Jet<double, 2>;
  const int num_cams = static_cast<int>(m.cameras.size());
  std::vector<Eigen::Vector2d> px(static_cast<size_t>(num_cams) * kNumJoints);
  std::vector<Eigen::Matrix<double, 2, 3>> dpx(want_j ? px.size() : 0);
  std::vector<char> done(px.size(), 0);
  for (size_t i = 0; i < entries_.size(); ++i) {
    const ProjectionEntry& e = entries_[i];
    const size_t k = static_cast<size_t>(e.camera) * kNumJoints + e.joint;
    const CameraProjector& cam = m.cameras[e.camera];
    if (!done[k]) {
      if (want_j) {
        J3 pw[3] = {J3(p[e.joint].x(), 0), J3(p[e.joint].y(), 1), J3(p[e.joint].z(), 2)};
        J3 out[2];
        cam.Project(pw, out);
        px[k] = Eigen::Vector2d(out[0].a, out[1].a);
        dpx[k].row(0) = out[0].v.transpose();
        dpx[k].row(1) = out[1].v.transpose();
      } else {
        double pw[3] = {p[e.joint].x(), p[e.joint].y(), p[e.joint].z()};
        cam.Project(pw, px[k].data());
      }
      done[k] = 1;
    }
    const ResidualShaping& sh = e.robust ? shaping_ : shaping_plain_;
    double* r = residuals + 2 * i;
    if (!want_j) {
      cam.Residual(e.target.data(), px[k].data(), r);
      sh.Apply(e.weight, r);
      continue;
    }
    double raw[2];
    cam.Residual(e.target.data(), px[k].data(), raw);
    J2 rj[2] = {J2(raw[0], 0), J2(raw[1], 1)};
    sh.Apply(e.weight, rj);
    r[0] = rj[0].a, r[1] = rj[1].a;
    Eigen::Matrix2d S;
    S.row(0) = rj[0].v.transpose();
    S.row(1) = rj[1].v.transpose();
    // residual = shape(target - px): d/dx = -S dpx dp/dx.
    const Eigen::Matrix<double, 2, 3> a = -S * dpx[k];
    const JointJac& J = joint_jac(e.joint);
    Eigen::Map<Eigen::Matrix<double, 2, kNumPoseParams, Eigen::RowMajor>> out(jacobians[0] + 2 * i * kNumPoseParams);
    out.noalias() = a * J;
  }
  return true;
}

}  // namespace panopose
