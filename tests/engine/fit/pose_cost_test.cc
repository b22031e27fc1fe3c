// Gradient checks for every cost functor of the fit (ceres::GradientChecker).
#include "engine/fit/pose_cost.h"

#include <gtest/gtest.h>

#include <ceres/gradient_checker.h>

#include "engine/camera/pinhole_camera.h"
#include "engine/skeleton/bone_lengths.h"

namespace panopose {
namespace {

std::shared_ptr<PoseFitModel> TestModel() {
  auto m = std::make_shared<PoseFitModel>();
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
  Eigen::Matrix3d body = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& d : dirs) d = body * d;
  m->SetBase(StateFromDirections(Eigen::Vector3d(0.3, 3.0, 1.45), body, dirs));
  m->lengths = DefaultBoneLengths();
  Stereo360RigOptions ro;
  Rig rig = MakeStereo360Rig(ro);
  RigCamera pin;
  pin.name = "pin";
  PinholeIntrinsics in;
  in.fx = in.fy = 800, in.cx = 640, in.cy = 360;
  in.dist = {0.05, -0.01, 0.001, 0.002, 0.0};
  pin.model = std::make_shared<PinholeCamera>(1280, 720, in);
  // Looking along +Y from (0, -1, 1.5): OpenCV frame x right (+X), y down (-Z), z forward (+Y).
  pin.world_from_model << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  pin.position = Eigen::Vector3d(0, -1, 1.5);
  rig.cameras.push_back(pin);
  m->cameras = MakeProjectors(rig);
  return m;
}

// TestModel's skeleton (neutral directions turned by 0.4 rad about the vertical) with
// the bones to joints a and b exchanged.
std::shared_ptr<PoseFitModel> SwappedBones(const PoseFitModel& m, int a, int b) {
  auto out = std::make_shared<PoseFitModel>(m);
  const Eigen::Matrix3d body = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int k = 0; k < kNumBones; ++k) dirs[k] = body * NeutralDirection(k);
  std::swap(dirs[BoneOfJoint(a)], dirs[BoneOfJoint(b)]);
  out->SetBase(StateFromDirections(m.base_root, body, dirs));
  return out;
}

std::vector<ProjectionEntry> TestEntries(const PoseFitModel& m) {
  std::vector<ProjectionEntry> e;
  std::array<double, kNumPoseParams> zero{};
  std::array<std::array<double, 3>, kNumJoints> joints;
  ForwardKinematics(m.base_root, m.base_root_rotation, m.base_local, m.lengths.data(), zero.data(), &joints);
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j < kNumJoints; ++j) {
      Eigen::Vector2d px;
      m.cameras[c].Project(joints[j].data(), px.data());
      // Targets 3..20 px away so the shaping is away from its smoothed core.
      px += Eigen::Vector2d(3 + j, -4 - 0.5 * c);
      e.push_back({c, j, px, 0.5 + 0.03 * j, j % 2 == 0});
    }
  return e;
}

void CheckGradient(ceres::CostFunction* cost, double scale, double precision = 1e-5) {
  std::unique_ptr<ceres::CostFunction> owned(cost);
  std::array<double, kNumPoseParams> x;
  for (int i = 0; i < kNumPoseParams; ++i) x[i] = scale * std::sin(0.9 * i + 0.2);
  const double* params[] = {x.data()};
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-7;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(owned.get(), no_manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params, precision, &results)) << results.error_log;
}

TEST(SkeletonProjectionCost, GradientLeastSquares) {
  auto m = TestModel();
  ResidualShaping shaping;
  CheckGradient(SkeletonProjectionCost::Create(m, TestEntries(*m), shaping), 0.03);
}

// The shaping alone: autodiff against central differences, exactly.
TEST(ResidualShaping, JetDerivativeMatchesCentralDifference) {
  for (double s : {2.0, 0.5, 3.0}) {
    ResidualShaping sh;
    sh.s = s;
    sh.robust_px = 10;
    for (double e0 : {3.0, 8.0, 15.0, 40.0}) {
      using J = ceres::Jet<double, 2>;
      J e[2] = {J(e0, 0), J(-4.0, 1)};
      sh.Apply(0.7, e);
      const double h = 1e-6;
      double a[2] = {e0 + h, -4}, b[2] = {e0 - h, -4};
      sh.Apply(0.7, a);
      sh.Apply(0.7, b);
      EXPECT_NEAR(e[0].v[0], (a[0] - b[0]) / (2 * h), 1e-7) << s << " " << e0;
      EXPECT_NEAR(e[1].v[0], (a[1] - b[1]) / (2 * h), 1e-7) << s << " " << e0;
    }
  }
}

// With shaped residuals ceres' checker reports discrepancies on a few (row, column)
// pairs (0.5 % for s = 2 + Cauchy, up to 69 % for s = 0.5) although our own central
// differences at the same probe point agree with the Jacobian everywhere
// (ShapedJacobianMatchesCentralDifferences; docs/fitting.md). The default shaping is
// kept under the checker at 1 %.
TEST(SkeletonProjectionCost, GradientCauchy) {
  auto m = TestModel();
  ResidualShaping shaping;
  shaping.robust_px = 10;
  CheckGradient(SkeletonProjectionCost::Create(m, TestEntries(*m), shaping), 0.03, 1e-2);
}

// The closed-form Jacobian against the autodiff reference, at increments away from
// zero, for every shaping (s = 2 / 0.5 / 3, with and without the Cauchy part).
TEST(SkeletonProjectionAnalyticCost, MatchesAutodiff) {
  auto m = TestModel();
  const auto entries = TestEntries(*m);
  for (double s : {2.0, 0.5, 3.0})
    for (double robust : {0.0, 10.0}) {
      ResidualShaping sh;
      sh.s = s;
      sh.robust_px = robust;
      std::unique_ptr<ceres::CostFunction> ad(SkeletonProjectionCost::Create(m, entries, sh));
      SkeletonProjectionAnalyticCost an(m, entries, sh);
      ASSERT_EQ(an.num_residuals(), ad->num_residuals());
      std::array<double, kNumPoseParams> x;
      for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.08 * std::sin(1.3 * i + 0.7);
      const double* params[] = {x.data()};
      const int n = ad->num_residuals();
      std::vector<double> ra(n), rb(n), ja(n * kNumPoseParams), jb(n * kNumPoseParams), rc(n);
      double* jpa[] = {ja.data()};
      double* jpb[] = {jb.data()};
      ASSERT_TRUE(ad->Evaluate(params, ra.data(), jpa));
      ASSERT_TRUE(an.Evaluate(params, rb.data(), jpb));
      ASSERT_TRUE(an.Evaluate(params, rc.data(), nullptr));
      double jmax = 0;
      for (double v : ja) jmax = std::max(jmax, std::fabs(v));
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(ra[i], rb[i], 1e-9 * (1 + std::fabs(ra[i])));
        EXPECT_NEAR(rb[i], rc[i], 1e-12 * (1 + std::fabs(rb[i])));
      }
      for (size_t i = 0; i < ja.size(); ++i)
        ASSERT_NEAR(ja[i], jb[i], 1e-8 * jmax) << "s " << s << " robust " << robust << " row " << i / kNumPoseParams
                                               << " col " << i % kNumPoseParams;
    }
}

// Central differences of a one-block cost's residuals against its Jacobian at x, to
// 1e-5 x max(1, |J|) per entry (h = 1e-6). Unlike GradientChecker's relative error
// this also judges columns that are zero to rounding (a term invariant to a
// whole-body turn).
void CheckCentralDifferences(const ceres::CostFunction& cost, const std::array<double, kNumPoseParams>& x) {
  const int n = cost.num_residuals();
  std::vector<double> r(n), jac(static_cast<size_t>(n) * kNumPoseParams), rp(n), rm(n);
  const double* params[] = {x.data()};
  double* jacs[] = {jac.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jacs));
  const double h = 1e-6;
  for (int col = 0; col < kNumPoseParams; ++col) {
    auto xp = x, xm = x;
    xp[col] += h;
    xm[col] -= h;
    const double* pp[] = {xp.data()};
    const double* pm[] = {xm.data()};
    ASSERT_TRUE(cost.Evaluate(pp, rp.data(), nullptr));
    ASSERT_TRUE(cost.Evaluate(pm, rm.data(), nullptr));
    for (int row = 0; row < n; ++row) {
      const double a = jac[static_cast<size_t>(row) * kNumPoseParams + col], num = (rp[row] - rm[row]) / (2 * h);
      ASSERT_NEAR(a, num, 1e-5 * std::max(1.0, std::fabs(a))) << "row " << row << " col " << col;
    }
  }
}

// Shaped residuals against our own central differences at GradientChecker's probe
// point: they agree for every shaping, including the (row, column) pairs the checker
// flags (docs/fitting.md: its numeric side is what disagrees).
TEST(SkeletonProjectionCost, ShapedJacobianMatchesCentralDifferences) {
  auto m = TestModel();
  const auto entries = TestEntries(*m);
  for (double s : {2.0, 0.5, 3.0}) {
    ResidualShaping sh;
    sh.s = s;
    sh.robust_px = 10;
    std::unique_ptr<ceres::CostFunction> cost(SkeletonProjectionCost::Create(m, entries, sh));
    std::array<double, kNumPoseParams> x;
    for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.03 * std::sin(0.9 * i + 0.2);
    SCOPED_TRACE("s " + std::to_string(s));
    CheckCentralDifferences(*cost, x);
  }
}

TEST(SkeletonProjectionCost, ZeroResidualAtBaseAndFiniteBehindPinhole) {
  auto m = TestModel();
  auto entries = TestEntries(*m);
  for (auto& e : entries) e.target -= Eigen::Vector2d(3 + e.joint, -4 - 0.5 * e.camera);
  std::unique_ptr<ceres::CostFunction> cost(SkeletonProjectionCost::Create(m, entries, ResidualShaping{}));
  std::array<double, kNumPoseParams> x{};
  const double* params[] = {x.data()};
  std::vector<double> r(cost->num_residuals());
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  for (double v : r) EXPECT_NEAR(v, 0, 1e-9);
  x[1] = -5;  // moves the whole skeleton behind the pinhole camera
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  for (double v : r) EXPECT_TRUE(std::isfinite(v));
}

TEST(SkeletonProjectionCost, WrapsAtTheSeam) {
  // A joint straight behind camera 0 projects near the seam; a target on the other
  // side of the seam gives a small residual.
  auto m = TestModel();
  std::array<double, kNumPoseParams> zero{};
  std::array<std::array<double, 3>, kNumJoints> joints;
  ForwardKinematics(m->base_root, m->base_root_rotation, m->base_local, m->lengths.data(), zero.data(), &joints);
  Eigen::Vector2d px;
  m->cameras[0].Project(joints[kNeck].data(), px.data());
  ProjectionEntry e{0, kNeck, Eigen::Vector2d(px.x() + 1920 + 2, px.y()), 1.0, false};
  std::unique_ptr<ceres::CostFunction> cost(SkeletonProjectionCost::Create(m, {e}, ResidualShaping{}));
  const double* params[] = {zero.data()};
  double r[2];
  ASSERT_TRUE(cost->Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 2, 1e-9);
}

TEST(IncrementDampingCost, Gradient) {
  CheckGradient(IncrementDampingCost::Create(0.1, 0.3), 0.2);
}

}  // namespace
}  // namespace panopose

namespace panopose {
namespace {

// The smoother's temporal cost: residuals against projections computed directly
// (eq. 7's lambda_mv / lambda_ac of three free frames) and its Jacobian against
// central differences.
// The floor contact: sqrt(w) (z_ankle - h) by hand at the base, and its gradient.
TEST(FloorContactCost, ResidualByHandAndGradient) {
  auto m = TestModel();
  std::array<double, kNumPoseParams> zero{};
  std::array<std::array<double, 3>, kNumJoints> joints;
  ForwardKinematics(m->base_root, m->base_root_rotation, m->base_local, m->lengths.data(), zero.data(), &joints);
  for (int joint : {kRAnkle, kLAnkle}) {
    std::unique_ptr<ceres::CostFunction> cost(FloorContactCost::Create(m, joint, 0.08, 1e4));
    const double* params[] = {zero.data()};
    double r = 0;
    ASSERT_TRUE(cost->Evaluate(params, &r, nullptr));
    EXPECT_NEAR(r, 100.0 * (joints[joint][2] - 0.08), 1e-9);
    // Raising the root by 1 cm raises the ankle by 1 cm: the residual grows by 1.
    std::array<double, kNumPoseParams> up{};
    up[2] = 0.01;
    const double* params_up[] = {up.data()};
    double r_up = 0;
    ASSERT_TRUE(cost->Evaluate(params_up, &r_up, nullptr));
    EXPECT_NEAR(r_up - r, 1.0, 1e-9);
    CheckGradient(FloorContactCost::Create(m, joint, 0.08, 1e4), 0.03);
  }
}

// Facing: the residual by hand from the full forward kinematics, one-sided, and its
// gradient where it is active.
TEST(FacingCost, ResidualByHandOneSidedAndGradient) {
  auto m = TestModel();
  auto ahead_of = [&](const PoseFitModel& model, const std::array<double, kNumPoseParams>& x) {
    std::array<std::array<double, 3>, kNumJoints> j;
    ForwardKinematics(model.base_root, model.base_root_rotation, model.base_local, model.lengths.data(), x.data(),
                      &j);
    const Eigen::Vector3d left(j[kLShoulder][0] - j[kRShoulder][0], j[kLShoulder][1] - j[kRShoulder][1], 0.0);
    const Eigen::Vector3d front = left.cross(Eigen::Vector3d::UnitZ()) /
                                  (model.lengths[BoneOfJoint(kRShoulder)] + model.lengths[BoneOfJoint(kLShoulder)]);
    const Eigen::Vector3d nose(j[kNose][0] - j[kNeck][0], j[kNose][1] - j[kNeck][1], j[kNose][2] - j[kNeck][2]);
    return nose.dot(front);
  };
  std::array<double, kNumPoseParams> x{};
  for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.03 * std::sin(0.9 * i + 0.2);
  const double* params[] = {x.data()};
  const double ahead = ahead_of(*m, x);
  ASSERT_GT(ahead, 0.04);  // the neutral skeleton's nose is in front
  for (double margin : {0.0, 0.03, 0.5}) {
    std::unique_ptr<ceres::CostFunction> cost(FacingCost::Create(m, margin, 1e4));
    double r = -1;
    ASSERT_TRUE(cost->Evaluate(params, &r, nullptr));
    EXPECT_NEAR(r, 100.0 * std::max(0.0, margin - ahead), 1e-9) << margin;
  }
  CheckGradient(FacingCost::Create(m, 0.5, 1e4), 0.03);

  // The shoulders exchanged (the upper body turned under the head): the nose is
  // behind the shoulder line and the residual is active at margin 0.
  const auto turned = SwappedBones(*m, kRShoulder, kLShoulder);
  const double behind = ahead_of(*turned, x);
  ASSERT_LT(behind, -0.04);
  std::unique_ptr<ceres::CostFunction> cost(FacingCost::Create(turned, 0.0, 1e4));
  double r = -1;
  ASSERT_TRUE(cost->Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, -100.0 * behind, 1e-9);
  CheckGradient(FacingCost::Create(turned, 0.0, 1e4), 0.03);
}

// Hip side: the residual by hand from the full forward kinematics, one-sided, and its
// gradient where it is active; a hip carried across to the other side activates it.
TEST(HipSideCost, ResidualByHandOneSidedAndGradient) {
  auto m = TestModel();
  auto along_of = [&](const PoseFitModel& model, const std::array<double, kNumPoseParams>& x) {
    std::array<std::array<double, 3>, kNumJoints> j;
    ForwardKinematics(model.base_root, model.base_root_rotation, model.base_local, model.lengths.data(), x.data(),
                      &j);
    auto v = [&](int a, int b) { return Eigen::Vector3d(j[a][0] - j[b][0], j[a][1] - j[b][1], j[a][2] - j[b][2]); };
    return v(kLHip, kRHip).dot(v(kLShoulder, kRShoulder)) /
           (model.lengths[BoneOfJoint(kRShoulder)] + model.lengths[BoneOfJoint(kLShoulder)]);
  };
  std::array<double, kNumPoseParams> x{};
  for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.03 * std::sin(0.9 * i + 0.2);
  const double* params[] = {x.data()};
  const double along = along_of(*m, x);
  ASSERT_GT(along, 0.1);  // the neutral skeleton's left hip is on its left
  for (double margin : {0.0, 0.05, 0.5}) {
    std::unique_ptr<ceres::CostFunction> cost(HipSideCost::Create(m, margin, 1e4));
    double r = -1;
    ASSERT_TRUE(cost->Evaluate(params, &r, nullptr));
    EXPECT_NEAR(r, 100.0 * std::max(0.0, margin - along), 1e-9) << margin;
  }
  CheckCentralDifferences(*std::unique_ptr<ceres::CostFunction>(HipSideCost::Create(m, 0.5, 1e4)), x);

  // The hip bones exchanged (a hip carried across to the other side, as one camera's
  // ray allowed on occluded-crate): the residual is active at margin 0, and its
  // gradient moves the hip and shoulder bones only.
  const auto crossed = SwappedBones(*m, kRHip, kLHip);
  const double across = along_of(*crossed, x);
  ASSERT_LT(across, -0.1);
  std::unique_ptr<ceres::CostFunction> cost(HipSideCost::Create(crossed, 0.0, 1e4));
  double r = -1;
  ASSERT_TRUE(cost->Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, -100.0 * across, 1e-9);
  std::array<double, kNumPoseParams> jac{};
  double* jacs[] = {jac.data()};
  ASSERT_TRUE(cost->Evaluate(params, &r, jacs));
  auto moves = [&](int joint) {
    const int b = BoneOfJoint(joint);
    return Eigen::Vector3d(jac[6 + 3 * b], jac[7 + 3 * b], jac[8 + 3 * b]).norm() > 1e-3;
  };
  EXPECT_TRUE(moves(kRHip) && moves(kLHip) && moves(kRShoulder) && moves(kLShoulder));
  EXPECT_FALSE(moves(kNose) || moves(kRKnee) || moves(kLElbow));
  // A turn of the whole body (the root rotation, parameters 3..5) leaves it unchanged.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(jac[i], 0.0, 1e-9) << i;
  CheckCentralDifferences(*cost, x);
}

TEST(TemporalSmoothingCost, ResidualsByHandAndJacobianMatchesCentralDifferences) {
  auto base = TestModel();
  std::vector<std::shared_ptr<PoseFitModel>> models;
  std::vector<TemporalSmoothingCost::Slot> slots;
  for (int k = 0; k < 3; ++k) {
    auto m = std::make_shared<PoseFitModel>(*base);
    SkeletonState st;
    std::array<Eigen::Vector3d, kNumBones> dirs;
    for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
    const Eigen::Matrix3d body = Eigen::AngleAxisd(0.4 + 0.05 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (auto& d : dirs) d = body * d;
    m->SetBase(StateFromDirections(Eigen::Vector3d(0.3 + 0.04 * k, 3.0, 1.45), body, dirs));
    TemporalSmoothingCost::Slot sl;
    sl.model = m;
    std::array<double, kNumPoseParams> zero{};
    std::array<std::array<double, 3>, kNumJoints> joints;
    ForwardKinematics(m->base_root, m->base_root_rotation, m->base_local, m->lengths.data(), zero.data(), &joints);
    sl.px.resize(m->cameras.size());
    for (size_t c = 0; c < m->cameras.size(); ++c)
      for (int j = 0; j < kNumJoints; ++j) m->cameras[c].Project(joints[j].data(), sl.px[c][j].data());
    models.push_back(m);
    slots.push_back(sl);
  }
  std::vector<TemporalSmoothingCost::Entry> entries;
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j < kNumJoints; j += 2) entries.push_back({c, j, Eigen::Vector2d(1.5, -0.5 * c), 0.3, 0.1});
  TemporalSmoothingCost cost(slots, entries);
  ASSERT_EQ(cost.parameter_block_sizes().size(), 3u);
  std::array<std::array<double, kNumPoseParams>, 3> x;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < kNumPoseParams; ++i) x[k][i] = 0.02 * std::sin(0.7 * i + k);
  const double* params[3] = {x[0].data(), x[1].data(), x[2].data()};
  const int m = cost.num_residuals();
  std::vector<double> r(m);
  std::vector<std::vector<double>> jac(3, std::vector<double>(static_cast<size_t>(m) * kNumPoseParams));
  double* jp[3] = {jac[0].data(), jac[1].data(), jac[2].data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jp));
  // By hand: project each frame's joints at its increments.
  std::array<std::vector<std::array<Eigen::Vector2d, kNumJoints>>, 3> px;
  for (int k = 0; k < 3; ++k) {
    std::array<std::array<double, 3>, kNumJoints> joints;
    const PoseFitModel& mk = *models[k];
    ForwardKinematics(mk.base_root, mk.base_root_rotation, mk.base_local, mk.lengths.data(), x[k].data(), &joints);
    px[k].resize(mk.cameras.size());
    for (size_t c = 0; c < mk.cameras.size(); ++c)
      for (int j = 0; j < kNumJoints; ++j) mk.cameras[c].Project(joints[j].data(), px[k][c][j].data());
  }
  const int ne = static_cast<int>(entries.size());
  for (int i = 0; i < ne; ++i) {
    const auto& e = entries[i];
    const auto& cam = base->cameras[e.camera];
    const Eigen::Vector2d v_n = cam.Difference(px[2][e.camera][e.joint], px[1][e.camera][e.joint]);
    const Eigen::Vector2d v_p = cam.Difference(px[1][e.camera][e.joint], px[0][e.camera][e.joint]);
    const Eigen::Vector2d mv = std::sqrt(0.3) * (v_n - e.psi), ac = std::sqrt(0.1) * (v_n - v_p);
    for (int d = 0; d < 2; ++d) {
      EXPECT_NEAR(r[2 * i + d], mv[d], 1e-9) << i;
      EXPECT_NEAR(r[2 * ne + 2 * i + d], ac[d], 1e-9) << i;
    }
  }
  // Jacobian against central differences.
  double worst = 0;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < kNumPoseParams; ++c) {
      auto xp = x, xm = x;
      const double h = 1e-6;
      xp[k][c] += h, xm[k][c] -= h;
      std::vector<double> rp(m), rm(m);
      const double* pp[3] = {xp[0].data(), xp[1].data(), xp[2].data()};
      const double* pm[3] = {xm[0].data(), xm[1].data(), xm[2].data()};
      ASSERT_TRUE(cost.Evaluate(pp, rp.data(), nullptr));
      ASSERT_TRUE(cost.Evaluate(pm, rm.data(), nullptr));
      for (int q = 0; q < m; ++q) {
        const double num = (rp[q] - rm[q]) / (2 * h);
        const double ana = jac[k][static_cast<size_t>(q) * kNumPoseParams + c];
        worst = std::max(worst, std::fabs(num - ana) / std::max(1.0, std::fabs(num)));
      }
    }
  EXPECT_LT(worst, 1e-5);
  // Two slots (frame n - 1 fixed): lambda_mv only, one parameter block.
  std::vector<TemporalSmoothingCost::Slot> two = {slots[1], slots[2]};
  two[0].model = nullptr;
  TemporalSmoothingCost short_cost(two, entries);
  EXPECT_EQ(short_cost.parameter_block_sizes().size(), 1u);
  EXPECT_THROW(TemporalSmoothingCost({slots[2]}, entries), std::invalid_argument);
}

}  // namespace
}  // namespace panopose
