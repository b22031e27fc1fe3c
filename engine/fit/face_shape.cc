#include "engine/fit/face_shape.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "engine/fit/pose_cost.h"

namespace panopose {
namespace {

// The five face keypoints: slot -1 is the nose (the head's origin), slots 0..3 the
// template's points.
constexpr std::array<int, 4> kFaceJoints = {kREye, kLEye, kREar, kLEar};
int SlotJoint(int slot) { return slot < 0 ? kNose : kFaceJoints[slot]; }
// The slot each ear hangs from (its parent eye's slot).
constexpr std::array<int, 4> kSlotParent = {-1, -1, 0, 1};
constexpr bool IsRightSlot(int s) { return s == 0 || s == 2; }

// Where slot s (>= 0) lives in the template: its 3 values from `base`, the y one
// times `sy`. Free template: 12 values, slot s at 3 s. Mirror-symmetric template: 6
// values, the left eye then the left ear; a right keypoint is its left one with y
// negated.
struct SlotLayout {
  int base;
  double sy;
};
template <bool kSymmetric>
SlotLayout Layout(int slot) {
  if (!kSymmetric) return {3 * slot, 1.0};
  return {slot >= 2 ? 3 : 0, IsRightSlot(slot) ? -1.0 : 1.0};
}

// Keypoint `slot`'s offset from the nose in the head frame.
template <bool kSymmetric, typename T>
void SlotOffset(const T* tmpl, int slot, T* q) {
  const SlotLayout l = Layout<kSymmetric>(slot);
  q[0] = tmpl[l.base];
  q[1] = T(l.sy) * tmpl[l.base + 1];
  q[2] = tmpl[l.base + 2];
}

// Keypoint `slot` of a head pose (w, t): t + R0 Exp(w) p_slot (the nose, slot -1, is t).
template <bool kSymmetric, typename T>
void FacePoint(const T* pose, const T* tmpl, int slot, const Eigen::Matrix3d& r0, T* p) {
  for (int i = 0; i < 3; ++i) p[i] = pose[3 + i];
  if (slot < 0) return;
  T off[3], q[3];
  SlotOffset<kSymmetric>(tmpl, slot, off);
  ceres::AngleAxisRotatePoint(pose, off, q);
  for (int i = 0; i < 3; ++i) p[i] += T(r0(i, 0)) * q[0] + T(r0(i, 1)) * q[1] + T(r0(i, 2)) * q[2];
}

// One face keypoint of one frame in one camera: the weighted, seam-wrapped pixel
// residual of t + R0 Exp(w) p_slot, pose = (w, t) (the nose, slot -1, is t itself).
template <bool kSymmetric>
struct FaceKeypointCost {
  static constexpr int kTemplateSize = kSymmetric ? 6 : 12;
  const CameraProjector* cam;
  Eigen::Vector2d target;
  double weight;
  int slot;
  Eigen::Matrix3d r0;

  template <typename T>
  bool operator()(const T* pose, const T* tmpl, T* r) const {
    T p[3];
    FacePoint<kSymmetric>(pose, tmpl, slot, r0, p);
    T px[2];
    cam->Project(p, px);
    cam->Residual(target.data(), px, r);
    r[0] *= T(weight);
    r[1] *= T(weight);
    return true;
  }
};

// The same residual with a closed-form Jacobian (ours, for speed: autodiff spent
// two thirds of the bundle's time in the Jacobians). With R = R0 Exp(w) and
// d/dw Exp(w) v = -Exp(w) [v]x J_r(w) (RightJacobianSO3):
//   dp/dt = I,  dp/dw = -R0 Exp(w) [off]x J_r(w),  dp/d(template) = R M (M the
//   slot's mirror, diag(1, +-1, 1)),
// and the 2x3 projection Jacobian from a 3-dimensional Jet of the same Project.
template <bool kSymmetric>
class FaceKeypointAnalyticCost : public ceres::SizedCostFunction<2, 6, FaceKeypointCost<kSymmetric>::kTemplateSize> {
 public:
  static constexpr int kN = FaceKeypointCost<kSymmetric>::kTemplateSize;
  explicit FaceKeypointAnalyticCost(const FaceKeypointCost<kSymmetric>& f) : f_(f) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* pose = parameters[0];
    const double* tmpl = parameters[1];
    const Eigen::Vector3d w(pose[0], pose[1], pose[2]);
    Eigen::Vector3d off = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rot = f_.r0;
    if (f_.slot >= 0) {
      SlotOffset<kSymmetric>(tmpl, f_.slot, off.data());
      // Eigen's angle-axis, not ExpSO3 (pose_cost.h): equal up to rounding, and the
      // documented session-21 results were measured with this one.
      const double angle = w.norm();
      if (angle > 0) rot = f_.r0 * Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    }
    const Eigen::Vector3d p = Eigen::Vector3d(pose[3], pose[4], pose[5]) + rot * off;
    using J3 = ceres::Jet<double, 3>;
    J3 pj[3] = {J3(p[0], 0), J3(p[1], 1), J3(p[2], 2)};
    J3 px[2], r[2];
    f_.cam->Project(pj, px);
    f_.cam->Residual(f_.target.data(), px, r);
    residuals[0] = f_.weight * r[0].a;
    residuals[1] = f_.weight * r[1].a;
    if (!jacobians) return true;
    Eigen::Matrix<double, 2, 3> dr_dp;
    for (int k = 0; k < 3; ++k) dr_dp(0, k) = f_.weight * r[0].v[k], dr_dp(1, k) = f_.weight * r[1].v[k];
    if (jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> j(jacobians[0]);
      j.setZero();
      j.rightCols<3>() = dr_dp;
      if (f_.slot >= 0) j.leftCols<3>() = -dr_dp * rot * Skew(off) * RightJacobianSO3(w);
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, 2, kN, Eigen::RowMajor>> j(jacobians[1]);
      j.setZero();
      if (f_.slot >= 0) {
        const SlotLayout l = Layout<kSymmetric>(f_.slot);
        Eigen::Matrix3d m = rot;
        m.col(1) *= l.sy;
        j.template middleCols<3>(l.base) = dr_dp * m;
      }
    }
    return true;
  }

 private:
  FaceKeypointCost<kSymmetric> f_;
};

// The head turns smoothly: the relative rotation of two nearby frames' heads,
// (R_a^T R_b - R_b^T R_a)^vee / 2 (the rotation vector for small angles), times
// `scale`.
struct HeadTurnCost {
  Eigen::Matrix3d r0a, r0b;
  double scale;

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    T ea[9], eb[9], ra[9], rb[9];
    ceres::AngleAxisToRotationMatrix(a, ceres::RowMajorAdapter3x3(ea));
    ceres::AngleAxisToRotationMatrix(b, ceres::RowMajorAdapter3x3(eb));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        ra[3 * i + j] = T(r0a(i, 0)) * ea[j] + T(r0a(i, 1)) * ea[3 + j] + T(r0a(i, 2)) * ea[6 + j];
        rb[3 * i + j] = T(r0b(i, 0)) * eb[j] + T(r0b(i, 1)) * eb[3 + j] + T(r0b(i, 2)) * eb[6 + j];
      }
    T m[9];  // R_a^T R_b
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[3 * i + j] = ra[i] * rb[j] + ra[3 + i] * rb[3 + j] + ra[6 + i] * rb[6 + j];
    r[0] = T(0.5 * scale) * (m[7] - m[5]);
    r[1] = T(0.5 * scale) * (m[2] - m[6]);
    r[2] = T(0.5 * scale) * (m[3] - m[1]);
    return true;
  }
};

// Upright head frame (columns forward, left, up; world +Z up) facing the way the
// shoulders (else the hips) of the naive triangulation face; false when neither pair
// was triangulated or the pair is vertical.
bool BodyFrame(const Pose3D& p, Eigen::Matrix3d* r0) {
  for (auto pair : {std::array<int, 2>{kRShoulder, kLShoulder}, std::array<int, 2>{kRHip, kLHip}}) {
    if (!p.valid[pair[0]] || !p.valid[pair[1]]) continue;
    Eigen::Vector3d left = p.joints[pair[1]] - p.joints[pair[0]];
    left.z() = 0;
    if (left.norm() < 0.05) continue;
    left.normalize();
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    r0->col(0) = left.cross(up);
    r0->col(1) = left;
    r0->col(2) = up;
    return true;
  }
  return false;
}

}  // namespace

const std::array<int, 4>& FaceShapeBones() {
  static const std::array<int, 4> bones = {BoneOfJoint(kREye), BoneOfJoint(kLEye), BoneOfJoint(kREar),
                                           BoneOfJoint(kLEar)};
  return bones;
}

ceres::CostFunction* MakeFaceKeypointCost(const CameraProjector* cam, const Eigen::Vector2d& target, double weight,
                                          int slot, const Eigen::Matrix3d& r0, bool symmetric, bool analytic) {
  if (analytic && symmetric) return new FaceKeypointAnalyticCost<true>({cam, target, weight, slot, r0});
  if (analytic) return new FaceKeypointAnalyticCost<false>({cam, target, weight, slot, r0});
  if (symmetric)
    return new ceres::AutoDiffCostFunction<FaceKeypointCost<true>, 2, 6, 6>(
        new FaceKeypointCost<true>{cam, target, weight, slot, r0});
  return new ceres::AutoDiffCostFunction<FaceKeypointCost<false>, 2, 6, 12>(
      new FaceKeypointCost<false>{cam, target, weight, slot, r0});
}

ceres::CostFunction* MakeHeadTurnCost(const Eigen::Matrix3d& r0a, const Eigen::Matrix3d& r0b, double scale) {
  return new ceres::AutoDiffCostFunction<HeadTurnCost, 3, 6, 6>(new HeadTurnCost{r0a, r0b, scale});
}

namespace {

struct UsableFrame {
  int frame;
  Eigen::Matrix3d r0;
  int observations;
  Eigen::Vector3d nose;  // seed
};

// Where the nose starts: triangulated, else the first triangulated eye or ear, else
// 0.2 m above the neck; false when none of them was triangulated.
bool HeadSeed(const Pose3D& p, Eigen::Vector3d* nose) {
  for (int j : {kNose, kREye, kLEye, kREar, kLEar})
    if (p.valid[j]) {
      *nose = p.joints[j];
      return true;
    }
  if (!p.valid[kNeck]) return false;
  *nose = p.joints[kNeck] + Eigen::Vector3d(0, 0, 0.2);
  return true;
}

struct FaceObs {
  int frame;  // index into the picked frames
  int camera;
  int slot;   // -1 the nose, else kFaceJoints' index
  Eigen::Vector2d target;
  double weight;   // the keypoint's confidence
  double knee_px;  // the Cauchy knee of its weighted residual
};

struct TurnLink {
  int a, b;  // picked frames
  double scale;
};

template <bool kSymmetric>
struct FaceBundle {
  static constexpr int kN = FaceKeypointCost<kSymmetric>::kTemplateSize;
  std::vector<std::array<double, 6>> pose;  // (w, t) per picked frame
  std::array<double, kN> tmpl{};
};

// Builds the bundle's problem on `obs` into `problem` and solves it from `b`.
template <bool kSymmetric>
ceres::Solver::Summary SolveBundle(const std::vector<CameraProjector>& cams, const std::vector<UsableFrame>& pick,
                                   const std::vector<FaceObs>& obs, const std::vector<TurnLink>& links, size_t gauge,
                                   int max_iterations, FaceBundle<kSymmetric>* b, ceres::Problem* problem) {
  for (const FaceObs& o : obs)
    problem->AddResidualBlock(
        MakeFaceKeypointCost(&cams[o.camera], o.target, o.weight, o.slot, pick[o.frame].r0, kSymmetric),
        new ceres::CauchyLoss(o.knee_px), b->pose[o.frame].data(), b->tmpl.data());
  for (const TurnLink& l : links)
    problem->AddResidualBlock(MakeHeadTurnCost(pick[l.a].r0, pick[l.b].r0, l.scale), nullptr, b->pose[l.a].data(),
                              b->pose[l.b].data());
  // The gauge. Free template: a rotation shared by every head and the template, so
  // the best-observed frame's head rotation is held. Symmetric template: its mirror
  // plane fixes roll and yaw, and only the pitch (the head frame's y) is held.
  if (kSymmetric)
    problem->SetManifold(b->pose[gauge].data(), new ceres::SubsetManifold(6, {1}));
  else
    problem->SetManifold(b->pose[gauge].data(), new ceres::SubsetManifold(6, {0, 1, 2}));
  ceres::Solver::Options so;
  if (links.empty()) {
    // The frames are independent given the template: eliminate them (Schur).
    auto* ordering = new ceres::ParameterBlockOrdering;
    for (auto& p : b->pose) ordering->AddElementToGroup(p.data(), 0);
    ordering->AddElementToGroup(b->tmpl.data(), 1);
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.linear_solver_ordering.reset(ordering);
  } else {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  }
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  return summary;
}

// The last parameter block's (kN values, no manifold) block of (J^T J)^-1 at
// the problem's state, J the Jacobian over `blocks` in that order (tangent spaces,
// robust loss applied, as ceres::Covariance). Ours rather than ceres::Covariance:
// its SuiteSparseQR result depended on the heap's layout in the last bits (most
// likely BLAS kernels taking other paths at other alignments), so two identical
// fits could differ; Eigen's simplicial LDL^T of the sparse normal equations does not
// (docs/fitting.md "Rigid-head face bones", determinism). False when singular.
template <int kN>
bool TemplateCovariance(ceres::Problem* problem, const std::vector<double*>& blocks,
                        Eigen::Matrix<double, kN, kN>* cov) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(eo, nullptr, nullptr, nullptr, &crs)) return false;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) t.emplace_back(r, crs.cols[k], crs.values[k]);
  Eigen::SparseMatrix<double> jac(crs.num_rows, crs.num_cols);
  jac.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> h = Eigen::SparseMatrix<double>(jac.transpose()) * jac;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd d = ldlt.vectorD();
  if (!(d.minCoeff() > 1e-12 * d.cwiseAbs().maxCoeff())) return false;
  const int n = crs.num_cols;
  if (n < kN) return false;
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, kN);
  for (int i = 0; i < kN; ++i) e(n - kN + i, i) = 1.0;
  const Eigen::MatrixXd x = ldlt.solve(e);
  *cov = x.bottomRows(kN);
  *cov = 0.5 * (*cov + cov->transpose()).eval();
  return cov->allFinite();
}

// The four bone lengths of a template (FaceShapeBones' order) and their gradients.
template <bool kSymmetric>
std::array<double, 4> TemplateLengths(const std::array<double, FaceBundle<kSymmetric>::kN>& tmpl,
                                      std::array<Eigen::Matrix<double, FaceBundle<kSymmetric>::kN, 1>, 4>* grad) {
  constexpr int kN = FaceBundle<kSymmetric>::kN;
  std::array<double, 4> out{};
  for (int s = 0; s < 4; ++s) {
    // Slot s's offset and its Jacobian with respect to the template.
    auto slot_jac = [&](int slot, Eigen::Vector3d* v) {
      Eigen::Matrix<double, 3, kN> jac = Eigen::Matrix<double, 3, kN>::Zero();
      const SlotLayout l = Layout<kSymmetric>(slot);
      SlotOffset<kSymmetric>(tmpl.data(), slot, v->data());
      jac(0, l.base) = 1, jac(1, l.base + 1) = l.sy, jac(2, l.base + 2) = 1;
      return jac;
    };
    Eigen::Vector3d d;
    Eigen::Matrix<double, 3, kN> jac = slot_jac(s, &d);
    if (kSlotParent[s] >= 0) {
      Eigen::Vector3d dp;
      jac -= slot_jac(kSlotParent[s], &dp);
      d -= dp;
    }
    out[s] = d.norm();
    if (grad) (*grad)[s] = out[s] > 0 ? Eigen::Matrix<double, kN, 1>(jac.transpose() * (d / out[s]))
                                      : Eigen::Matrix<double, kN, 1>::Zero();
  }
  return out;
}

template <bool kSymmetric>
FaceShapeEstimate SolveFaceShape(const std::vector<CameraProjector>& cams, const std::vector<int>& inputs,
                                 const std::vector<MultiViewPose2D>& frames,
                                 const std::array<double, kNumBones>& init_lengths, const FaceShapeOptions& options,
                                 const std::vector<UsableFrame>& pick) {
  constexpr int kN = FaceBundle<kSymmetric>::kN;
  FaceShapeEstimate out;
  const auto& bones = FaceShapeBones();

  // Template seed: anatomical directions (head frame: +X forward, +Y left, +Z up)
  // at the seed lengths; the symmetric template keeps the left side.
  std::array<Eigen::Vector3d, 4> seed;
  const Eigen::Vector3d eye_dir = Eigen::Vector3d(-0.45, 0.65, 0.6).normalized();
  const Eigen::Vector3d ear_dir = Eigen::Vector3d(-0.85, 0.45, -0.2).normalized();
  for (int s = 0; s < 4; ++s) {
    const double side = IsRightSlot(s) ? -1.0 : 1.0;
    const Eigen::Vector3d& dir = kSlotParent[s] < 0 ? eye_dir : ear_dir;
    seed[s] = init_lengths[bones[s]] * Eigen::Vector3d(dir.x(), side * dir.y(), dir.z());
    if (kSlotParent[s] >= 0) seed[s] += seed[kSlotParent[s]];
  }
  FaceBundle<kSymmetric> bundle;
  for (int s = 0; s < 4; ++s) {  // the seed is mirror-symmetric: both sides write the same
    const SlotLayout l = Layout<kSymmetric>(s);
    bundle.tmpl[l.base] = seed[s].x();
    bundle.tmpl[l.base + 1] = l.sy * seed[s].y();
    bundle.tmpl[l.base + 2] = seed[s].z();
  }

  // Observations, seeds, the turn prior's links and the gauge frame.
  bundle.pose.resize(pick.size());
  std::vector<FaceObs> obs;
  std::vector<double> turn_scale(pick.size(), 0.0);
  size_t gauge = 0;
  for (size_t i = 0; i < pick.size(); ++i) {
    const int f = pick[i].frame;
    const Eigen::Vector3d& nose = pick[i].nose;
    bundle.pose[i] = {0, 0, 0, nose.x(), nose.y(), nose.z()};
    if (pick[i].observations > pick[gauge].observations) gauge = i;
    for (int c : inputs) {
      if (c >= static_cast<int>(frames[f].size()) || !frames[f][c]) continue;
      const double px_per_m = cams[c].PixelsPerRadian() / std::max((nose - cams[c].position).norm(), 0.3);
      turn_scale[i] = std::max(turn_scale[i], options.noise_m * px_per_m);
      for (int slot = -1; slot < 4; ++slot) {
        const Keypoint2D& kp = frames[f][c]->joints[SlotJoint(slot)];
        if (kp.confidence < options.min_confidence) continue;
        obs.push_back({static_cast<int>(i), c, slot, kp.px, kp.confidence, options.robust_m * px_per_m * kp.confidence});
      }
    }
  }
  // Head turn prior between frames at most max_turn_gap apart: an sd of turn_sd_rad
  // per frame, in the units of a noise_m keypoint error.
  std::vector<TurnLink> links;
  for (size_t i = 0; options.turn_sd_rad > 0 && i + 1 < pick.size(); ++i) {
    const int gap = pick[i + 1].frame - pick[i].frame;
    if (gap > options.max_turn_gap) continue;
    links.push_back({static_cast<int>(i), static_cast<int>(i + 1),
                     std::min(turn_scale[i], turn_scale[i + 1]) / (options.turn_sd_rad * std::sqrt(gap))});
  }

  ceres::Problem problem;
  const ceres::Solver::Summary summary =
      SolveBundle(cams, pick, obs, links, gauge, options.max_iterations, &bundle, &problem);
  if (!summary.IsSolutionUsable()) {
    out.why = "the head bundle did not converge: " + summary.message;
    return out;
  }
  for (double v : bundle.tmpl)
    if (!std::isfinite(v)) {
      out.why = "the head bundle diverged";
      return out;
    }

  // Residual variance (unit weight) and the template's covariance.
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  double raw_cost = 0;
  std::vector<double> residuals;
  problem.Evaluate(eo, &raw_cost, &residuals, nullptr, nullptr);
  const int m = static_cast<int>(2 * obs.size() + 3 * links.size());
  const int n = static_cast<int>(6 * pick.size() - (kSymmetric ? 1 : 3) + kN);
  out.rms_px = std::sqrt(2 * raw_cost / std::max(m, 1));
  const double sigma2 = 2 * summary.final_cost / std::max(m - n, 1);

  Eigen::Matrix<double, kN, kN> cov;
  {
    std::vector<double*> blocks;
    for (auto& p : bundle.pose) blocks.push_back(p.data());
    blocks.push_back(bundle.tmpl.data());
    if (!TemplateCovariance(&problem, blocks, &cov)) {
      out.why = "the head template's covariance is singular";
      return out;
    }
  }
  cov *= sigma2;
  std::array<Eigen::Matrix<double, kN, 1>, 4> grad;
  const std::array<double, 4> lengths = TemplateLengths<kSymmetric>(bundle.tmpl, &grad);
  std::array<double, 4> se{};
  for (int s = 0; s < 4; ++s) {
    if (!(lengths[s] > 1e-4)) {
      out.why = "a face bone collapsed";
      return out;
    }
    se[s] = std::sqrt(std::max(grad[s].dot(cov * grad[s]), 0.0));
  }

  // The bundle's own bias (bias_replicates; ours). Every frame brings six unknowns
  // of its own and few keypoints, so pixel noise the head poses cannot absorb
  // inflates the template (on the walker bed: ears +5 % at 3 px, +21 % at 6 px). A
  // parametric bootstrap measures it: `bias_replicates` times, every keypoint is
  // redrawn about the solution's projection with the residuals' robust spread /
  // its weight, the bundle re-solved from the solution, and the mean change of
  // each length subtracted. Its Monte Carlo error joins the standard error.
  const int reps = options.bias_replicates;
  if (reps > 0) {
    std::vector<double> comp;  // weighted keypoint residual components
    for (size_t k = 0; k < 2 * obs.size(); ++k) comp.push_back(std::fabs(residuals[k]));
    std::nth_element(comp.begin(), comp.begin() + comp.size() / 2, comp.end());
    const double sigma_w =
        1.4826 * comp[comp.size() / 2] * std::sqrt(static_cast<double>(m) / std::max(m - n, 1));
    std::mt19937 rng(0x5eed1234u);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::array<double, 4> sum{}, sum2{};
    int used = 0;
    for (int r = 0; r < reps; ++r) {
      std::vector<FaceObs> sim = obs;
      for (FaceObs& o : sim) {
        double p[3];
        FacePoint<kSymmetric>(bundle.pose[o.frame].data(), bundle.tmpl.data(), o.slot, pick[o.frame].r0, p);
        double px[2];
        cams[o.camera].Project(p, px);
        const double sd = sigma_w / o.weight;
        o.target = Eigen::Vector2d(px[0] + sd * n01(rng), px[1] + sd * n01(rng));
      }
      FaceBundle<kSymmetric> rb = bundle;
      ceres::Problem rp;
      const ceres::Solver::Summary rs =
          SolveBundle(cams, pick, sim, links, gauge, options.max_iterations, &rb, &rp);
      if (!rs.IsSolutionUsable()) continue;
      const std::array<double, 4> rl = TemplateLengths<kSymmetric>(rb.tmpl, nullptr);
      bool finite = true;
      for (double v : rl) finite = finite && std::isfinite(v);
      if (!finite) continue;
      for (int s = 0; s < 4; ++s) sum[s] += rl[s] - lengths[s], sum2[s] += (rl[s] - lengths[s]) * (rl[s] - lengths[s]);
      ++used;
    }
    if (used > 0)
      for (int s = 0; s < 4; ++s) {
        const double bias = sum[s] / used;
        const double var = std::max(sum2[s] / used - bias * bias, 0.0);
        out.length_m[bones[s]] = std::max(lengths[s] - bias, 0.25 * lengths[s]);
        out.se_m[bones[s]] = std::sqrt(se[s] * se[s] + var / used);
      }
    out.replicates = used;
  }
  if (out.replicates == 0)
    for (int s = 0; s < 4; ++s) out.length_m[bones[s]] = lengths[s], out.se_m[bones[s]] = se[s];
  out.frames = static_cast<int>(pick.size());
  out.ok = true;
  return out;
}

}  // namespace

FaceShapeEstimate EstimateFaceShape(const std::vector<CameraProjector>& cams, const std::vector<int>& inputs,
                                    const std::vector<MultiViewPose2D>& frames,
                                    const std::vector<NaiveTriangulationResult>& tri,
                                    const std::array<double, kNumBones>& init_lengths,
                                    const FaceShapeOptions& options) {
  const int nf = static_cast<int>(std::min(frames.size(), tri.size()));
  // Usable frames: a body frame, a seed for the head's place (HeadSeed), at least
  // min_keypoints face keypoints over the input cameras, and face keypoints in two
  // of them (the head's depth).
  std::vector<UsableFrame> usable;
  for (int f = 0; f < nf; ++f) {
    const Pose3D& p = tri[f].pose;
    Eigen::Matrix3d r0;
    Eigen::Vector3d seed;
    if (!BodyFrame(p, &r0) || !HeadSeed(p, &seed)) continue;
    int obs = 0, views = 0;
    for (int c : inputs) {
      if (c >= static_cast<int>(frames[f].size()) || !frames[f][c]) continue;
      int k = 0;
      for (int slot = -1; slot < 4; ++slot) k += frames[f][c]->joints[SlotJoint(slot)].confidence >= options.min_confidence;
      obs += k;
      views += k > 0;
    }
    if (obs >= options.min_keypoints && views >= 2) usable.push_back({f, r0, obs, seed});
  }
  if (static_cast<int>(usable.size()) < options.min_frames) {
    FaceShapeEstimate out;
    out.why = "too few frames with the face seen";
    return out;
  }
  std::vector<UsableFrame> pick;
  const int k = std::min<int>(options.max_frames, static_cast<int>(usable.size()));
  for (int i = 0; i < k; ++i) pick.push_back(usable[(static_cast<long>(i) * usable.size()) / k]);
  return options.symmetric ? SolveFaceShape<true>(cams, inputs, frames, init_lengths, options, pick)
                           : SolveFaceShape<false>(cams, inputs, frames, init_lengths, options, pick);
}

}  // namespace panopose
