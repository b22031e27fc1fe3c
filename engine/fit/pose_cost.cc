#include "engine/fit/pose_cost.h"

#include <stdexcept>

namespace panopose {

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

namespace {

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

TemporalSmoothingCost::TemporalSmoothingCost(std::vector<Slot> slots, std::vector<Entry> entries)
    : slots_(std::move(slots)), entries_(std::move(entries)) {
  if (slots_.size() < 2 || slots_.size() > 3 || !slots_.back().model)
    throw std::invalid_argument("TemporalSmoothingCost: 2 or 3 slots, the last free");
  ResidualShaping linear;  // s = 2, no robust part: residual = base px - px
  int blocks = 0;
  for (const Slot& sl : slots_) {
    if (!sl.model) {
      inner_.emplace_back();
      block_of_slot_.push_back(-1);
      continue;
    }
    std::vector<ProjectionEntry> pe;
    for (const Entry& e : entries_) pe.push_back({e.camera, e.joint, sl.px[e.camera][e.joint], 1.0, false});
    inner_.emplace_back(new SkeletonProjectionAnalyticCost(sl.model, std::move(pe), linear));
    block_of_slot_.push_back(blocks++);
    mutable_parameter_block_sizes()->push_back(kNumPoseParams);
  }
  set_num_residuals(4 * static_cast<int>(entries_.size()));
}

bool TemporalSmoothingCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const size_t ns = slots_.size(), ne = entries_.size();
  const int rows = 2 * static_cast<int>(ne);
  // Per slot: R = base px - px (2 per entry) and dR/dx (row-major rows x 51).
  std::vector<std::vector<double>> r(ns, std::vector<double>(rows, 0.0));
  std::vector<std::vector<double>> jac(ns);
  for (size_t k = 0; k < ns; ++k) {
    if (!inner_[k]) continue;
    const bool want = jacobians && jacobians[block_of_slot_[k]];
    if (want) jac[k].assign(static_cast<size_t>(rows) * kNumPoseParams, 0.0);
    const double* p[1] = {parameters[block_of_slot_[k]]};
    double* jp[1] = {want ? jac[k].data() : nullptr};
    if (!inner_[k]->Evaluate(p, r[k].data(), want ? jp : nullptr)) return false;
  }
  const CameraProjector* cams = nullptr;
  for (const Slot& sl : slots_)
    if (sl.model) cams = sl.model->cameras.data();
  // px_k = B_k - R_k; differences of the base projections wrap at the seam.
  const size_t n = ns - 1;  // frame n's slot
  std::vector<std::array<double, 3>> coef(ne);  // d residual / d R_k (before sqrt w), per slot
  for (size_t i = 0; i < ne; ++i) {
    const Entry& e = entries_[i];
    const CameraProjector& cam = cams[e.camera];
    const Eigen::Vector2d bn = slots_[n].px[e.camera][e.joint], bp = slots_[n - 1].px[e.camera][e.joint];
    const Eigen::Vector2d dn = cam.Difference(bn, bp);  // B_n - B_{n-1}
    const double wm = std::sqrt(e.weight_mv), wa = ns == 3 ? std::sqrt(e.weight_ac) : 0.0;
    Eigen::Vector2d ac = Eigen::Vector2d::Zero();
    if (ns == 3) ac = dn - cam.Difference(bp, slots_[0].px[e.camera][e.joint]);
    for (int d = 0; d < 2; ++d) {
      const int q = 2 * static_cast<int>(i) + d;
      // mv: (px_n - px_{n-1}) - psi = dn - R_n + R_{n-1} - psi
      residuals[q] = wm * (dn[d] - r[n][q] + r[n - 1][q] - e.psi[d]);
      // ac: (px_n - px_{n-1}) - (px_{n-1} - px_{n-2}) = ac - R_n + 2 R_{n-1} - R_{n-2}
      residuals[rows + q] = ns == 3 ? wa * (ac[d] - r[n][q] + 2 * r[n - 1][q] - r[0][q]) : 0.0;
    }
  }
  if (!jacobians) return true;
  for (size_t k = 0; k < ns; ++k) {
    if (!inner_[k] || !jacobians[block_of_slot_[k]]) continue;
    double* J = jacobians[block_of_slot_[k]];
    const bool is_n = k == n, is_prev = k == n - 1;
    for (size_t i = 0; i < ne; ++i) {
      const double wm = std::sqrt(entries_[i].weight_mv), wa = ns == 3 ? std::sqrt(entries_[i].weight_ac) : 0.0;
      const double cm = is_n ? -wm : is_prev ? wm : 0.0;
      const double ca = ns == 3 ? (is_n ? -wa : is_prev ? 2 * wa : -wa) : 0.0;
      for (int d = 0; d < 2; ++d) {
        const int q = 2 * static_cast<int>(i) + d;
        const double* src = jac[k].data() + static_cast<size_t>(q) * kNumPoseParams;
        double* mv = J + static_cast<size_t>(q) * kNumPoseParams;
        double* acr = J + static_cast<size_t>(rows + q) * kNumPoseParams;
        for (int c = 0; c < kNumPoseParams; ++c) mv[c] = cm * src[c], acr[c] = ca * src[c];
      }
    }
  }
  return true;
}

}  // namespace panopose
