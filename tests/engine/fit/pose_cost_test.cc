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
    const int n = cost->num_residuals();
    std::vector<double> r(n), jac(n * kNumPoseParams), rp(n), rm(n);
    const double* params[] = {x.data()};
    double* jacs[] = {jac.data()};
    ASSERT_TRUE(cost->Evaluate(params, r.data(), jacs));
    const double h = 1e-6;
    for (int col = 0; col < kNumPoseParams; ++col) {
      auto xp = x, xm = x;
      xp[col] += h;
      xm[col] -= h;
      const double* pp[] = {xp.data()};
      const double* pm[] = {xm.data()};
      ASSERT_TRUE(cost->Evaluate(pp, rp.data(), nullptr));
      ASSERT_TRUE(cost->Evaluate(pm, rm.data(), nullptr));
      for (int row = 0; row < n; ++row) {
        const double a = jac[row * kNumPoseParams + col], num = (rp[row] - rm[row]) / (2 * h);
        ASSERT_NEAR(a, num, 1e-5 * (1 + std::fabs(a))) << "s " << s << " row " << row << " col " << col;
      }
    }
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
