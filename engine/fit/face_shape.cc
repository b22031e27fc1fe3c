#include "engine/fit/face_shape.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace panopose {
namespace {

constexpr std::array<int, 4> kFaceJoints = {kREye, kLEye, kREar, kLEar};  // template slots
// The slot each ear hangs from (its parent eye's slot).
constexpr std::array<int, 4> kSlotParent = {-1, -1, 0, 1};
constexpr bool IsRightSlot(int s) { return s == 0 || s == 2; }

// Keypoint `slot`'s offset from the nose in the head frame. Free template: 12
// values, slot s at 3 s. Mirror-symmetric template: 6 values, the left eye then the
// left ear; a right keypoint is its left one with y negated.
template <bool kSymmetric, typename T>
void SlotOffset(const T* tmpl, int slot, T* q) {
  if (!kSymmetric) {
    for (int i = 0; i < 3; ++i) q[i] = tmpl[3 * slot + i];
    return;
  }
  const T* v = tmpl + (slot >= 2 ? 3 : 0);
  q[0] = v[0];
  q[1] = IsRightSlot(slot) ? -v[1] : v[1];
  q[2] = v[2];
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
    T p[3] = {pose[3], pose[4], pose[5]};
    if (slot >= 0) {
      T off[3], q[3];
      SlotOffset<kSymmetric>(tmpl, slot, off);
      ceres::AngleAxisRotatePoint(pose, off, q);
      for (int i = 0; i < 3; ++i) p[i] += T(r0(i, 0)) * q[0] + T(r0(i, 1)) * q[1] + T(r0(i, 2)) * q[2];
    }
    T px[2];
    cam->Project(p, px);
    cam->Residual(target.data(), px, r);
    r[0] *= T(weight);
    r[1] *= T(weight);
    return true;
  }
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
                                          int slot, const Eigen::Matrix3d& r0, bool symmetric) {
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

template <bool kSymmetric>
FaceShapeEstimate SolveFaceShape(const std::vector<CameraProjector>& cams, const std::vector<int>& inputs,
                                 const std::vector<MultiViewPose2D>& frames,
                                 const std::vector<NaiveTriangulationResult>& tri,
                                 const std::array<double, kNumBones>& init_lengths, const FaceShapeOptions& options,
                                 const std::vector<UsableFrame>& pick) {
  constexpr int kN = FaceKeypointCost<kSymmetric>::kTemplateSize;
  FaceShapeEstimate out;
  const auto& bones = FaceShapeBones();
  const std::array<int, 5> face = {kNose, kREye, kLEye, kREar, kLEar};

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
  std::array<double, kN> tmpl{};
  for (int i = 0; i < kN / 3; ++i) {
    const Eigen::Vector3d& v = seed[kSymmetric ? (i == 0 ? 1 : 3) : i];
    for (int k = 0; k < 3; ++k) tmpl[3 * i + k] = v[k];
  }

  std::vector<std::array<double, 6>> pose(pick.size());  // (w, t) per frame
  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  size_t best = 0;
  int residuals = 0;
  std::vector<double> turn_scale(pick.size(), 0.0);
  for (size_t i = 0; i < pick.size(); ++i) {
    const int f = pick[i].frame;
    const Eigen::Vector3d& nose = pick[i].nose;
    pose[i] = {0, 0, 0, nose.x(), nose.y(), nose.z()};
    if (pick[i].observations > pick[best].observations) best = i;
    for (int c : inputs) {
      if (c >= static_cast<int>(frames[f].size()) || !frames[f][c]) continue;
      const double px_per_m = cams[c].PixelsPerRadian() / std::max((nose - cams[c].position).norm(), 0.3);
      turn_scale[i] = std::max(turn_scale[i], options.noise_m * px_per_m);
      for (int j : face) {
        const Keypoint2D& kp = frames[f][c]->joints[j];
        if (kp.confidence < options.min_confidence) continue;
        int slot = -1;
        for (int s = 0; s < 4; ++s)
          if (kFaceJoints[s] == j) slot = s;
        ceres::CostFunction* cost = MakeFaceKeypointCost(&cams[c], kp.px, kp.confidence, slot, pick[i].r0, kSymmetric);
        problem.AddResidualBlock(cost, new ceres::CauchyLoss(options.robust_m * px_per_m * kp.confidence),
                                 pose[i].data(), tmpl.data());
        residuals += 2;
      }
    }
    ordering->AddElementToGroup(pose[i].data(), 0);
  }
  ordering->AddElementToGroup(tmpl.data(), 1);
  // Head turn prior between frames at most max_turn_gap apart (an sd of
  // turn_sd_rad per frame, in the units of a noise_m keypoint error). Eliminating
  // the frames one by one (DENSE_SCHUR) needs them independent, so with the prior
  // the Schur step is skipped.
  const bool turn = options.turn_sd_rad > 0;
  for (size_t i = 0; turn && i + 1 < pick.size(); ++i) {
    const int gap = pick[i + 1].frame - pick[i].frame;
    if (gap > options.max_turn_gap) continue;
    const double scale = std::min(turn_scale[i], turn_scale[i + 1]) / (options.turn_sd_rad * std::sqrt(gap));
    problem.AddResidualBlock(MakeHeadTurnCost(pick[i].r0, pick[i + 1].r0, scale), nullptr, pose[i].data(),
                             pose[i + 1].data());
    residuals += 3;
  }
  // The gauge. Free template: a rotation shared by every head and the template, so
  // the best-observed frame's head rotation is held. Symmetric template: its mirror
  // plane fixes roll and yaw, and only the pitch (the head frame's y) is held.
  if (kSymmetric)
    problem.SetManifold(pose[best].data(), new ceres::SubsetManifold(6, {1}));
  else
    problem.SetManifold(pose[best].data(), new ceres::SubsetManifold(6, {0, 1, 2}));

  ceres::Solver::Options so;
  if (turn) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    delete ordering;
  } else {
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.linear_solver_ordering.reset(ordering);
  }
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    out.why = "the head bundle did not converge: " + summary.message;
    return out;
  }
  for (double v : tmpl)
    if (!std::isfinite(v)) {
      out.why = "the head bundle diverged";
      return out;
    }

  // Residual variance (unit weight) and the template's covariance.
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  double raw_cost = 0;
  problem.Evaluate(eo, &raw_cost, nullptr, nullptr, nullptr);
  const int n = static_cast<int>(6 * pick.size() - (kSymmetric ? 1 : 3) + kN);
  out.rms_px = std::sqrt(2 * raw_cost / std::max(residuals, 1));
  const double sigma2 = 2 * summary.final_cost / std::max(residuals - n, 1);

  ceres::Covariance::Options co;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{tmpl.data(), tmpl.data()}};
  if (!covariance.Compute(blocks, &problem)) {
    out.why = "the head template's covariance is singular";
    return out;
  }
  Eigen::Matrix<double, kN, kN, Eigen::RowMajor> cov;
  covariance.GetCovarianceBlock(tmpl.data(), tmpl.data(), cov.data());
  cov *= sigma2;

  for (int s = 0; s < 4; ++s) {
    // Slot s's offset and its Jacobian with respect to the template.
    auto slot_jac = [&](int slot, Eigen::Vector3d* v) {
      Eigen::Matrix<double, 3, kN> jac = Eigen::Matrix<double, 3, kN>::Zero();
      const int base = kSymmetric ? (slot >= 2 ? 3 : 0) : 3 * slot;
      const double sy = kSymmetric && IsRightSlot(slot) ? -1.0 : 1.0;
      *v = Eigen::Vector3d(tmpl[base], sy * tmpl[base + 1], tmpl[base + 2]);
      jac(0, base) = 1, jac(1, base + 1) = sy, jac(2, base + 2) = 1;
      return jac;
    };
    Eigen::Vector3d d;
    Eigen::Matrix<double, 3, kN> jac = slot_jac(s, &d);
    if (kSlotParent[s] >= 0) {
      Eigen::Vector3d dp;
      jac -= slot_jac(kSlotParent[s], &dp);
      d -= dp;
    }
    const double len = d.norm();
    if (!(len > 1e-4)) {
      out.why = "a face bone collapsed";
      return out;
    }
    const Eigen::Matrix<double, kN, 1> g = jac.transpose() * (d / len);
    out.length_m[bones[s]] = len;
    out.se_m[bones[s]] = std::sqrt(std::max(g.dot(cov * g), 0.0));
  }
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
  const std::array<int, 5> face = {kNose, kREye, kLEye, kREar, kLEar};
  for (int f = 0; f < nf; ++f) {
    const Pose3D& p = tri[f].pose;
    Eigen::Matrix3d r0;
    Eigen::Vector3d seed;
    if (!BodyFrame(p, &r0) || !HeadSeed(p, &seed)) continue;
    int obs = 0, views = 0;
    for (int c : inputs) {
      if (c >= static_cast<int>(frames[f].size()) || !frames[f][c]) continue;
      int k = 0;
      for (int j : face) k += frames[f][c]->joints[j].confidence >= options.min_confidence;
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
  return options.symmetric ? SolveFaceShape<true>(cams, inputs, frames, tri, init_lengths, options, pick)
                           : SolveFaceShape<false>(cams, inputs, frames, tri, init_lengths, options, pick);
}

}  // namespace panopose
