#include "engine/fit/face_shape.h"

#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <thread>

#include "engine/camera/rig.h"
#include "engine/fit/synthetic_walker.h"
#include "engine/skeleton/bone_lengths.h"

namespace panopose {
namespace {

Rig Stereo() { return MakeStereo360Rig(Stereo360RigOptions{}); }

struct Bed {
  Rig rig;
  SyntheticScene scene;
  std::vector<NaiveTriangulationResult> tri;
};

// A walker on a circle (the head turns through every heading), 2D per camera.
Bed CircleWalker(Noise2DSpec noise, int frames = 120, uint64_t seed = 5) {
  Bed b;
  b.rig = Stereo();
  SyntheticSceneSpec s;
  s.people.push_back(WalkerSpec{});
  s.frames = frames;
  s.noise = noise;
  s.seed = seed;
  b.scene = MakeSyntheticScene(b.rig, s);
  for (const auto& f : b.scene.observed[0].frames) b.tri.push_back(TriangulatePose(b.rig, f));
  return b;
}

double MeanFaceError(const std::array<double, kNumBones>& l, const std::array<double, kNumBones>& gt) {
  double sum = 0;
  for (int b : FaceShapeBones()) sum += std::fabs(l[b] / gt[b] - 1);
  return sum / 4;
}

TEST(EstimateFaceShape, RecoversTheFaceExactlyFromNoiseFreeKeypoints) {
  const Bed b = CircleWalker(Noise2DSpec::Clean());
  const auto gt = b.scene.gt_bones[0];
  std::array<double, kNumBones> seed = gt;
  for (double& x : seed) x *= 0.7;  // start 30 % short
  // The head-turn prior is not zero at the truth (the head does turn), so only
  // without it is the fit exact; with it the lengths are still within 0.1 %.
  for (bool symmetric : {true, false})
    for (bool turn : {false, true}) {
      FaceShapeOptions o;
      o.symmetric = symmetric;
      if (!turn) o.turn_sd_rad = 0;
      const FaceShapeEstimate e = EstimateFaceShape(MakeProjectors(b.rig), b.rig.InputCameras(), b.scene.observed[0].frames,
                                                    b.tri, seed, o);
      ASSERT_TRUE(e.ok) << e.why;
      EXPECT_GE(e.frames, 100);
      EXPECT_LT(e.rms_px, turn ? 0.1 : 1e-3);
      for (int bone : FaceShapeBones()) {
        EXPECT_NEAR(e.length_m[bone], gt[bone], turn ? 1e-3 * gt[bone] : 1e-6)
            << JointName(kBones[bone].child) << " symmetric " << symmetric << " turn " << turn;
        EXPECT_LT(e.se_m[bone], 1e-3);
      }
    }
}

// The point of the bundle: under pixel noise, the distance between two
// triangulated face keypoints knows little about a 4 cm bone, the rigid head's 2D
// keypoints much more.
TEST(EstimateFaceShape, BeatsTheTriangulatedFaceUnderNoise) {
  // Seeds 1-8 measured: triangulated 11-28 %, bundle 1.6-8.7 % (means 20.1 / 5.6 %).
  double sum_tri = 0, sum_bundle = 0;
  for (uint64_t seed : {1, 2, 3, 4}) {
    const Bed b = CircleWalker(Noise2DSpec::OpenPoseLike(), 150, seed);
    const auto gt = b.scene.gt_bones[0];
    BoneLengthOptions bl;
    bl.prior_relative_sd = 0;  // the data alone
    bl.trim_correction = true;
    const BoneLengths tri = EstimateBoneLengthsDebiased(b.tri, bl);
    std::array<double, kNumBones> tri_data{};
    for (int bone = 0; bone < kNumBones; ++bone) tri_data[bone] = tri.bones[bone].data_m;
    const FaceShapeEstimate e = EstimateFaceShape(MakeProjectors(b.rig), b.rig.InputCameras(), b.scene.observed[0].frames,
                                                  b.tri, DefaultBoneLengths(1.5));
    ASSERT_TRUE(e.ok) << e.why;
    sum_tri += MeanFaceError(tri_data, gt);
    sum_bundle += MeanFaceError(e.length_m, gt);
    // The standard errors are honest to a factor of about two.
    for (int bone : FaceShapeBones())
      EXPECT_LT(std::fabs(e.length_m[bone] - gt[bone]), 4 * e.se_m[bone] + 1e-3) << "seed " << seed;
  }
  std::printf("face bones, mean |error| over 4 seeds: triangulated %.1f %%, bundle %.1f %%\n", 25 * sum_tri,
              25 * sum_bundle);
  EXPECT_LT(sum_bundle, 0.5 * sum_tri);
  EXPECT_LT(sum_bundle / 4, 0.08);
}

// FaceShapeOptions::bias_replicates: per-frame head poses absorb some of the pixel
// noise and the template comes out too large, more so the larger the noise; the
// parametric bootstrap removes most of it. Measured on seeds 1-8 at 6 px (clean
// otherwise), mean signed error: eyes / ears +17.7 / +20.7 % without, +7.9 / +2.2 %
// with.
TEST(EstimateFaceShape, TheBootstrapRemovesMostOfTheNoiseInflation) {
  double with[2] = {0, 0}, without[2] = {0, 0};
  for (uint64_t seed : {1, 2, 3, 4}) {
    const Bed b = CircleWalker(Noise2DSpec{6, 0, 0, 0, 1, 1}, 150, seed);
    const auto gt = b.scene.gt_bones[0];
    for (int reps : {0, 4}) {
      FaceShapeOptions o;
      o.bias_replicates = reps;
      const FaceShapeEstimate e = EstimateFaceShape(MakeProjectors(b.rig), b.rig.InputCameras(), b.scene.observed[0].frames,
                                                    b.tri, DefaultBoneLengths(1.5), o);
      ASSERT_TRUE(e.ok) << e.why;
      EXPECT_EQ(e.replicates, reps);
      double* sum = reps > 0 ? with : without;
      for (int k = 0; k < 4; ++k) {
        const int bone = FaceShapeBones()[k];
        sum[k / 2] += (e.length_m[bone] / gt[bone] - 1) / 8;  // 4 seeds x 2 sides
      }
    }
  }
  std::printf("signed error, eyes / ears: without %+.1f / %+.1f %%, with %+.1f / %+.1f %%\n", 100 * without[0],
              100 * without[1], 100 * with[0], 100 * with[1]);
  EXPECT_GT(without[1], 0.10);  // the inflation is there
  for (int k = 0; k < 2; ++k) EXPECT_LT(std::fabs(with[k]), 0.5 * std::fabs(without[k]));
}

// Two estimates at once give the bits one alone gives (docs/fitting.md "Rigid-head
// face bones", determinism): the covariance behind the standard errors used
// SuiteSparseQR, whose TBB threads summed in another order when two ran together.
TEST(EstimateFaceShape, ConcurrentEstimatesGiveTheSameBits) {
  const Bed b = CircleWalker(Noise2DSpec::OpenPoseLike(), 150, 3);
  const auto cams = MakeProjectors(b.rig);
  auto estimate = [&] {
    return EstimateFaceShape(cams, b.rig.InputCameras(), b.scene.observed[0].frames, b.tri, DefaultBoneLengths(1.5));
  };
  const FaceShapeEstimate alone = estimate();
  ASSERT_TRUE(alone.ok) << alone.why;
  constexpr int kThreads = 4, kRounds = 3;
  std::vector<std::vector<FaceShapeEstimate>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRounds; ++r) got[t].push_back(estimate());
    });
  for (auto& th : threads) th.join();
  for (const auto& per_thread : got)
    for (const FaceShapeEstimate& e : per_thread)
      for (int bone : FaceShapeBones()) {
        EXPECT_EQ(e.length_m[bone], alone.length_m[bone]) << "bone " << bone;
        EXPECT_EQ(e.se_m[bone], alone.se_m[bone]) << "bone " << bone;
      }
}

TEST(EstimateFaceShape, TooFewFramesIsNoEstimate) {
  const Bed b = CircleWalker(Noise2DSpec::Clean(), 6);
  const FaceShapeEstimate e = EstimateFaceShape(MakeProjectors(b.rig), b.rig.InputCameras(), b.scene.observed[0].frames,
                                                b.tri, DefaultBoneLengths());
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.why.find("too few frames"), std::string::npos) << e.why;
}

void CheckGradient(ceres::CostFunction* cost, const std::vector<std::vector<double>>& values) {
  std::unique_ptr<ceres::CostFunction> owned(cost);
  std::vector<const double*> params;
  for (const auto& v : values) params.push_back(v.data());
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-7;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(owned.get(), no_manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params.data(), 1e-5, &results)) << results.error_log;
}

TEST(FaceShapeCosts, Gradients) {
  const Rig rig = Stereo();
  const auto cams = MakeProjectors(rig);
  Eigen::Matrix3d r0 = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<double> pose = {0.1, -0.2, 0.3, 0.5, 3.0, 1.6};
  const std::vector<double> t12 = {-0.02, -0.03, 0.03, -0.02, 0.03, 0.03, -0.1, -0.07, 0.0, -0.1, 0.07, 0.0};
  const std::vector<double> t6 = {-0.02, 0.03, 0.03, -0.1, 0.07, 0.0};
  for (int slot = -1; slot < 4; ++slot)
    for (bool analytic : {true, false}) {
      CheckGradient(MakeFaceKeypointCost(&cams[0], Eigen::Vector2d(700, 420), 0.8, slot, r0, false, analytic),
                    {pose, t12});
      CheckGradient(MakeFaceKeypointCost(&cams[1], Eigen::Vector2d(300, 450), 0.6, slot, r0, true, analytic),
                    {pose, t6});
    }
  // The closed form equals the autodiff reference (and the residual across the seam).
  for (const Eigen::Vector2d& target : {Eigen::Vector2d(700, 420), Eigen::Vector2d(1915, 430)})
    for (int slot = -1; slot < 4; ++slot) {
      std::unique_ptr<ceres::CostFunction> a(MakeFaceKeypointCost(&cams[0], target, 0.7, slot, r0, true, true));
      std::unique_ptr<ceres::CostFunction> d(MakeFaceKeypointCost(&cams[0], target, 0.7, slot, r0, true, false));
      const double* params[] = {pose.data(), t6.data()};
      double ra[2], rd[2], ja0[12], ja1[12], jd0[12], jd1[12];
      double* ja[] = {ja0, ja1};
      double* jd[] = {jd0, jd1};
      ASSERT_TRUE(a->Evaluate(params, ra, ja));
      ASSERT_TRUE(d->Evaluate(params, rd, jd));
      for (int k = 0; k < 2; ++k) EXPECT_NEAR(ra[k], rd[k], 1e-9);
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(ja0[k], jd0[k], 1e-6 * (1 + std::fabs(jd0[k]))) << "slot " << slot;
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(ja1[k], jd1[k], 1e-6 * (1 + std::fabs(jd1[k]))) << "slot " << slot;
    }
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  CheckGradient(MakeHeadTurnCost(r0, r1, 3.0), {pose, {-0.1, 0.25, 0.05, 0.4, 3.1, 1.6}});
}

}  // namespace
}  // namespace panopose
