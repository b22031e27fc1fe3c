#include "engine/skeleton/bone_lengths.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/camera/rig.h"
#include "engine/skeleton/kinematics.h"
#include "engine/skeleton/naive_triangulation.h"

namespace panopose {
namespace {

TEST(TrimmedMean, HandComputed) {
  // Section 3.3: drop floor(n * 0.1) at each end. n = 10 drops 1 and 100.
  EXPECT_DOUBLE_EQ(TrimmedMean({100, 2, 3, 4, 5, 6, 7, 8, 9, 1}, 0.1), 5.5);
  EXPECT_DOUBLE_EQ(TrimmedMean({1, 2, 3, 4, 100}, 0.2), 3.0);
  // n = 5 with 0.1: nothing dropped.
  EXPECT_DOUBLE_EQ(TrimmedMean({1, 2, 3, 4, 100}, 0.1), 22.0);
  EXPECT_DOUBLE_EQ(TrimmedMean({}, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(TrimmedMean({7}, 0.4), 7.0);
}

Pose3D PoseWithLengths(const std::array<double, kNumBones>& l, double scale_noise, int f) {
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
  SkeletonState s = StateFromDirections(Eigen::Vector3d(0, 3, 1.4), Eigen::Matrix3d::Identity(), dirs);
  auto ll = l;
  for (auto& x : ll) x *= 1.0 + scale_noise * ((f % 7) - 3) / 3.0;
  return StatePose(s, ll);
}

TEST(EstimateBoneLengths, TrimmedMeanRejectsOutliersAndReportsSpread) {
  const auto gt = DefaultBoneLengths(1.8);
  std::vector<Pose3D> frames;
  for (int f = 0; f < 50; ++f) frames.push_back(PoseWithLengths(gt, 0.02, f));
  // Five wild frames (e.g. joints on the baseline between the cameras).
  for (int f = 0; f < 5; ++f) frames.push_back(PoseWithLengths(gt, 0.0, 0)), frames.back().joints[kRWrist] *= 3;
  const BoneLengths bl = EstimateBoneLengths(frames);
  for (int b = 0; b < kNumBones; ++b) {
    EXPECT_TRUE(bl.bones[b].estimated);
    EXPECT_EQ(bl.bones[b].count, 55);
    EXPECT_NEAR(bl.Length(b), gt[b], 0.01 * gt[b]) << "bone " << b;
    EXPECT_GT(bl.bones[b].std_m, 0);
    EXPECT_GT(bl.bones[b].iqr_m, 0);
  }
}

TEST(EstimateBoneLengths, FallsBackToMirrorThenScaledDefault) {
  const auto gt = DefaultBoneLengths(1.6);
  std::vector<Pose3D> frames;
  for (int f = 0; f < 10; ++f) {
    Pose3D p = PoseWithLengths(gt, 0, f);
    p.valid[kRWrist] = false;  // right forearm never seen: mirror
    p.valid[kLEar] = p.valid[kREar] = false;  // ears never seen: scaled default
    frames.push_back(p);
  }
  const BoneLengths bl = EstimateBoneLengths(frames);
  const int rfore = BoneOfJoint(kRWrist), lfore = BoneOfJoint(kLWrist), rear = BoneOfJoint(kREar);
  EXPECT_FALSE(bl.bones[rfore].estimated);
  EXPECT_DOUBLE_EQ(bl.Length(rfore), bl.Length(lfore));
  EXPECT_FALSE(bl.bones[rear].estimated);
  EXPECT_NEAR(bl.Length(rear), gt[rear], 1e-9);  // default scaled by 1.6 / 1.75
}

TEST(EstimateBoneLengths, SymmetricAveragesPairs) {
  auto gt = DefaultBoneLengths(1.75);
  const int r = BoneOfJoint(kRKnee), l = BoneOfJoint(kLKnee);
  gt[r] = 0.40, gt[l] = 0.44;
  std::vector<Pose3D> frames(5, PoseWithLengths(gt, 0, 0));
  BoneLengthOptions o;
  o.symmetric = true;
  const BoneLengths bl = EstimateBoneLengths(frames, o);
  EXPECT_NEAR(bl.Length(r), 0.42, 1e-9);
  EXPECT_NEAR(bl.Length(l), 0.42, 1e-9);
}

TEST(TriangulatePose, NeedsTwoConfidentInputViews) {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6, 1.4);
  const Rig rig = MakeStereo360Rig(ro);
  const Eigen::Vector3d p(0.3, 3, 1.2);
  MultiViewPose2D views(rig.cameras.size());
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    Pose2D pose;
    pose.joints[kNeck] = {*rig.cameras[c].ProjectWorld(p), 1.0};
    pose.joints[kNose] = {*rig.cameras[c].ProjectWorld(p), c == 0 ? 0.05 : 1.0};  // low in cam 0
    views[c] = pose;
  }
  const auto r = TriangulatePose(rig, views);
  EXPECT_TRUE(r.pose.valid[kNeck]);
  EXPECT_NEAR((r.pose.joints[kNeck] - p).norm(), 0, 1e-6);
  EXPECT_EQ(r.num_views[kNeck], 2);  // the evaluation camera is not used
  EXPECT_FALSE(r.pose.valid[kNose]);
  EXPECT_EQ(r.num_views[kNose], 1);
  EXPECT_FALSE(r.pose.valid[kRWrist]);
}

TEST(TriangulatePose, NoiseFactorAndResidualsFollowTheRayGeometry) {
  // Two rays at angle g: tr(A^-1) = 1/2 + 2 / sin^2 g (A = sum (I - u u^T)); exact
  // observations give rss 0 and dof 2 * 2 - 3 = 1.
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6, 1.4);
  const Rig rig = MakeStereo360Rig(ro);
  const Eigen::Vector3d p(0.7, 2.5, 1.3);
  MultiViewPose2D views(rig.cameras.size());
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    Pose2D pose;
    pose.joints[kNeck] = {*rig.cameras[c].ProjectWorld(p), 1.0};
    views[c] = pose;
  }
  const auto r = TriangulatePose(rig, views);
  ASSERT_TRUE(r.pose.valid[kNeck]);
  const Eigen::Vector3d u0 = (p - rig.cameras[0].position).normalized(), u1 = (p - rig.cameras[1].position).normalized();
  const double sin2 = u0.cross(u1).squaredNorm();
  EXPECT_NEAR(r.noise_factor[kNeck], 0.5 + 2.0 / sin2, 1e-6 * (0.5 + 2.0 / sin2));
  EXPECT_NEAR(r.rss[kNeck], 0, 1e-12);
  EXPECT_EQ(r.dof[kNeck], 1);
}

// Noisy two-camera observations of a standing skeleton moving about the scene:
// the plain trimmed mean (section 3.3) is biased long, the de-biased estimate is not.
// `neck_sigma_px` >= 0: the neck keypoint's own noise.
std::vector<NaiveTriangulationResult> NoisyTriangulations(const Rig& rig, const std::array<double, kNumBones>& l,
                                                          double sigma_px, int frames, unsigned seed = 7,
                                                          double neck_sigma_px = -1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
  std::vector<NaiveTriangulationResult> out;
  for (int f = 0; f < frames; ++f) {
    const double a = 0.1 * f;
    const Eigen::Vector3d root(1.5 * std::cos(a), 3.0 + 1.0 * std::sin(a), 1.45);
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::array<Eigen::Vector3d, kNumBones> d;
    for (int b = 0; b < kNumBones; ++b) d[b] = rot * dirs[b];
    const Pose3D pose = StatePose(StateFromDirections(root, rot, d), l);
    MultiViewPose2D views(rig.cameras.size());
    for (size_t c = 0; c < 2; ++c) {
      Pose2D p2;
      for (int j = 0; j < kNumJoints; ++j) {
        auto px = rig.cameras[c].ProjectWorld(pose.joints[j]);
        if (!px) continue;
        const double sd = j == kNeck && neck_sigma_px >= 0 ? neck_sigma_px : sigma_px;
        p2.joints[j] = {*px + sd * Eigen::Vector2d(n01(rng), n01(rng)), 0.9};
      }
      views[c] = p2;
    }
    out.push_back(TriangulatePose(rig, views));
  }
  return out;
}

Rig NoiseTestRig() {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6, 1.4);
  return MakeStereo360Rig(ro);
}

TEST(EstimateBoneLengthsDebiased, RemovesTheTriangulationNoiseBias) {
  const Rig rig = NoiseTestRig();
  const auto truth = DefaultBoneLengths(1.7);
  const auto tri = NoisyTriangulations(rig, truth, 3.0, 300);
  std::vector<Pose3D> poses;
  for (const auto& t : tri) poses.push_back(t.pose);
  BoneLengthOptions no_prior;
  no_prior.prior_relative_sd = 0;
  const BoneLengths plain = EstimateBoneLengths(poses);
  const BoneLengths debiased = EstimateBoneLengthsDebiased(tri, no_prior);
  double plain_mean = 0, debiased_mean = 0;
  const std::vector<int> limbs = {BoneOfJoint(kRElbow), BoneOfJoint(kLElbow), BoneOfJoint(kRKnee),
                                  BoneOfJoint(kLKnee),  BoneOfJoint(kRAnkle), BoneOfJoint(kLAnkle),
                                  BoneOfJoint(kRHip),   BoneOfJoint(kLHip)};
  for (int b : limbs) {
    const double ep = plain.Length(b) / truth[b] - 1, ed = debiased.Length(b) / truth[b] - 1;
    plain_mean += ep / limbs.size();
    debiased_mean += ed / limbs.size();
    EXPECT_LT(std::fabs(ed), 0.04) << "bone " << b;
  }
  EXPECT_GT(plain_mean, 0.015);  // the bias this estimator exists to remove
  EXPECT_LT(std::fabs(debiased_mean), 0.4 * plain_mean);
  // The face bones: noise far above their length; the prior keeps them sane.
  const BoneLengths with_prior = EstimateBoneLengthsDebiased(tri);
  for (int j : {kREye, kLEye, kREar, kLEar}) {
    const int b = BoneOfJoint(j);
    EXPECT_LT(std::fabs(with_prior.Length(b) / truth[b] - 1), std::fabs(plain.Length(b) / truth[b] - 1) + 1e-9);
    EXPECT_GT(with_prior.bones[b].prior_weight, 0.0);
  }
}

// Under heavy noise the de-biased c_i = L_i^2 - v_i are right-skewed, and cutting the
// same share off both ends biases L short; BoneLengthOptions::trim_correction
// removes that bias.
TEST(EstimateBoneLengthsDebiased, TheTrimCorrectionRemovesTheTrimsBiasUnderHeavyNoise) {
  const Rig rig = NoiseTestRig();
  const auto truth = DefaultBoneLengths(1.7);
  const auto tri = NoisyTriangulations(rig, truth, 12.0, 600);
  BoneLengthOptions count_trim, model;
  count_trim.prior_relative_sd = model.prior_relative_sd = 0;
  model.trim_correction = true;
  const BoneLengths a = EstimateBoneLengthsDebiased(tri, count_trim), b = EstimateBoneLengthsDebiased(tri, model);
  const std::vector<int> limbs = {BoneOfJoint(kRElbow), BoneOfJoint(kLElbow), BoneOfJoint(kRWrist),
                                  BoneOfJoint(kLWrist), BoneOfJoint(kRKnee),  BoneOfJoint(kLKnee),
                                  BoneOfJoint(kRAnkle), BoneOfJoint(kLAnkle)};
  double ea = 0, eb = 0;
  for (int k : limbs) {
    ea += (a.Length(k) / truth[k] - 1) / limbs.size();
    eb += (b.Length(k) / truth[k] - 1) / limbs.size();
  }
  EXPECT_LT(ea, -0.01) << "the count trim's bias this option exists to remove";
  EXPECT_LT(std::fabs(eb), 0.5 * std::fabs(ea)) << ea << " vs " << eb;
}

// BoneLengthOptions::dispersion_se: where the noise model is right the standard
// errors are unchanged; where it understates the noise (here every joint's
// residuals scaled down 100x, as if the noise were a tenth of what it is) the
// model's standard errors shrink 10x and the dispersion brings part of that back.
// Only part: the model's variance of a sample, 4 L^2 v + 2 v^2, is the bound for
// noise along the bone; isotropic noise scatters the samples a third as much, and
// here (the bones mostly across the depth) about a fifth, so an honest model's
// standard error is never raised.
TEST(EstimateBoneLengthsDebiased, TheStandardErrorGrowsWhenTheSamplesScatterMoreThanTheModelSays) {
  const Rig rig = NoiseTestRig();
  const auto truth = DefaultBoneLengths(1.7);
  const auto honest = NoisyTriangulations(rig, truth, 3.0, 300);
  auto understated = honest;
  for (auto& t : understated)
    for (double& r : t.rss) r /= 100.0;
  BoneLengthOptions model, dispersion;
  model.prior_relative_sd = dispersion.prior_relative_sd = 0;
  model.dispersion_se = false;
  model.shoulder_span = dispersion.shoulder_span = false;
  const BoneLengths a = EstimateBoneLengthsDebiased(honest, model), b = EstimateBoneLengthsDebiased(honest, dispersion);
  const BoneLengths c = EstimateBoneLengthsDebiased(understated, model),
                    d = EstimateBoneLengthsDebiased(understated, dispersion);
  for (int j : {kRElbow, kLElbow, kRWrist, kLWrist, kRKnee, kLKnee, kRAnkle, kLAnkle}) {
    const int k = BoneOfJoint(j);
    ASSERT_GT(a.bones[k].data_se_m, 0) << "bone " << k;
    EXPECT_EQ(b.bones[k].data_se_m, a.bones[k].data_se_m) << "bone " << k;
    EXPECT_EQ(b.bones[k].data_m, a.bones[k].data_m) << "bone " << k;
    EXPECT_LT(c.bones[k].data_se_m, 0.15 * a.bones[k].data_se_m) << "bone " << k;
    EXPECT_GT(d.bones[k].data_se_m, 3.0 * c.bones[k].data_se_m) << "bone " << k;
    EXPECT_GT(d.bones[k].data_se_m, 0.3 * a.bones[k].data_se_m) << "bone " << k;
    EXPECT_LT(d.bones[k].data_se_m, a.bones[k].data_se_m) << "bone " << k;
  }
}

// BoneLengthOptions::shoulder_span: with a noisy neck keypoint (12 px against 3 px
// for the rest) the shoulder bones' own estimates scatter; half the shoulder span
// does not depend on the neck.
TEST(EstimateBoneLengthsDebiased, TheShoulderSpanIgnoresANoisyNeck) {
  const Rig rig = NoiseTestRig();
  const auto truth = DefaultBoneLengths(1.7);
  BoneLengthOptions own, span;
  own.prior_relative_sd = span.prior_relative_sd = 0;
  own.shoulder_span = false;
  double err_own = 0, err_span = 0;
  int n = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto tri = NoisyTriangulations(rig, truth, 3.0, 120, seed, 12.0);
    const BoneLengths a = EstimateBoneLengthsDebiased(tri, own), b = EstimateBoneLengthsDebiased(tri, span);
    for (int j : {kRShoulder, kLShoulder}) {
      const int k = BoneOfJoint(j);
      err_own += std::fabs(a.Length(k) / truth[k] - 1);
      err_span += std::fabs(b.Length(k) / truth[k] - 1);
      EXPECT_LT(b.bones[k].data_se_m, a.bones[k].data_se_m) << "seed " << seed;
      EXPECT_TRUE(b.bones[k].shoulder_span);
      EXPECT_FALSE(a.bones[k].shoulder_span);
      ++n;
    }
  }
  err_own /= n;
  err_span /= n;
  EXPECT_LT(err_span, 0.6 * err_own) << err_own << " vs " << err_span;
  EXPECT_LT(err_span, 0.03);
}

// The standard error of the generic proportions as one observation of the pool.
double GenericRatioSe(const BoneLengthOptions& o) {
  return std::sqrt(o.prior_relative_sd * o.prior_relative_sd - o.population_relative_sd * o.population_relative_sd);
}

// The population prior (FitOptions::bone_population_prior): with nobody else it is
// the generic prior exactly; with others it moves the face bones to their
// proportions, and the body bones too unless population_body_relative_sd is 0.
TEST(BonePopulationPrior, WithNoOtherPeopleItIsTheGenericPrior) {
  const Rig rig = NoiseTestRig();
  const auto tri = NoisyTriangulations(rig, DefaultBoneLengths(1.7), 3.0, 120);
  const BoneLengthOptions o;
  const BonePopulationPrior none = EstimateBonePopulationPrior({}, o);
  EXPECT_EQ(none.people, 0);
  const double generic_se = GenericRatioSe(o);
  for (int b = 0; b < kNumBones; ++b) {
    EXPECT_DOUBLE_EQ(none.ratio[b], 1.0);
    EXPECT_NEAR(none.ratio_se[b], generic_se, 1e-12);
  }
  const BoneLengths a = EstimateBoneLengthsDebiased(tri, o), b = EstimateBoneLengthsDebiased(tri, o, &none);
  for (int k = 0; k < kNumBones; ++k) EXPECT_EQ(a.Length(k), b.Length(k)) << k;
}

TEST(BonePopulationPrior, PoolsTheOtherPeoplesFaceProportions) {
  const Rig rig = NoiseTestRig();
  // A head 25 % larger than the generic proportions, on everyone.
  auto truth = DefaultBoneLengths(1.7);
  for (int b = 0; b < kNumBones; ++b)
    if (IsFaceBone(b) && kBones[b].child != kNose) truth[b] *= 1.25;
  // symmetric_data off and on (the default): on, each other person's left and right
  // face bones are one estimate and count once in the pool, so it pulls less.
  for (bool symmetric : {false, true}) {
    SCOPED_TRACE(symmetric ? "symmetric data" : "left and right apart");
    BoneLengthOptions data_opt;
    data_opt.trim_correction = true;  // as FitPeople makes the others' estimates
    data_opt.symmetric_data = symmetric;
    std::vector<BoneLengths> others;
    for (unsigned seed : {11u, 12u, 13u})
      others.push_back(EstimateBoneLengthsDebiased(NoisyTriangulations(rig, truth, 3.0, 300, seed), data_opt));
    const BonePopulationPrior pop = EstimateBonePopulationPrior({&others[0], &others[1], &others[2]}, data_opt);
    EXPECT_EQ(pop.people, 3);
    const auto tri = NoisyTriangulations(rig, truth, 3.0, 300, 14);
    BoneLengthOptions o;
    o.population_body_relative_sd = 0;  // the body bones keep the generic prior
    o.symmetric_data = symmetric;
    const BoneLengths generic = EstimateBoneLengthsDebiased(tri, o), pooled = EstimateBoneLengthsDebiased(tri, o, &pop);
    double err_generic = 0, err_pooled = 0;
    for (int j : {kREye, kLEye, kREar, kLEar}) {
      const int b = BoneOfJoint(j);
      EXPECT_GT(pop.ratio[b], 1.1) << "bone " << b << ": the others' heads are 25 % larger";
      EXPECT_LT(pop.ratio_se[b], GenericRatioSe(o)) << b;
      err_generic += std::fabs(generic.Length(b) / truth[b] - 1) / 4;
      err_pooled += std::fabs(pooled.Length(b) / truth[b] - 1) / 4;
    }
    // Apart 18 % -> 9.5 %, symmetric 17.6 % -> 10.7 %: the pool shrinks towards the
    // generic proportions, and the person's own (count-trimmed, short) data still has
    // some weight.
    EXPECT_LT(err_pooled, (symmetric ? 0.7 : 0.6) * err_generic) << err_pooled << " vs " << err_generic;
    for (int b = 0; b < kNumBones; ++b) {
      if (!IsFaceBone(b)) {
        EXPECT_EQ(pooled.Length(b), generic.Length(b)) << "body bone " << b;
      }
    }
  }
}

// BoneLengthOptions::symmetric_data: left and right are one length. Under 6 px noise
// each pair's two data estimates become one (with a smaller standard error), and the
// limbs' mean error falls (6 seeds: 3.67 -> 2.84 %); noise-free the lengths are exact.
TEST(EstimateBoneLengthsDebiased, SymmetricDataMakesEachPairOneEstimate) {
  const Rig rig = NoiseTestRig();
  const auto truth = DefaultBoneLengths(1.7);
  BoneLengthOptions apart, sym;
  apart.prior_relative_sd = sym.prior_relative_sd = 0;
  apart.symmetric_data = false;
  const std::vector<int> limbs = {kRElbow, kRWrist, kRHip, kRKnee, kRAnkle};
  double err_apart = 0, err_sym = 0;
  int n = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto tri = NoisyTriangulations(rig, truth, 6.0, 90, seed);
    const BoneLengths a = EstimateBoneLengthsDebiased(tri, apart), b = EstimateBoneLengthsDebiased(tri, sym);
    for (int j : limbs) {
      const int r = BoneOfJoint(j), l = BoneOfJoint(kJointMirror[j]);
      EXPECT_EQ(b.bones[r].data_m, b.bones[l].data_m) << "seed " << seed << " bone " << r;
      EXPECT_LT(b.bones[r].data_se_m, std::min(a.bones[r].data_se_m, a.bones[l].data_se_m));
      for (int k : {r, l}) {
        err_apart += std::fabs(a.Length(k) / truth[k] - 1);
        err_sym += std::fabs(b.Length(k) / truth[k] - 1);
        ++n;
      }
    }
  }
  EXPECT_LT(err_sym, 0.85 * err_apart) << err_apart / n << " vs " << err_sym / n;
  // A side without data of its own takes its mirror's length, prior blend and all.
  auto one_sided = NoisyTriangulations(rig, truth, 6.0, 90, 1);
  for (auto& t : one_sided) t.pose.valid[kLWrist] = false;
  BoneLengthOptions with_prior;
  const BoneLengths o = EstimateBoneLengthsDebiased(one_sided, with_prior);
  const int rw = BoneOfJoint(kRWrist), lw = BoneOfJoint(kLWrist);
  EXPECT_EQ(o.bones[lw].count, 0);
  EXPECT_EQ(o.Length(lw), o.Length(rw));
  EXPECT_EQ(o.bones[lw].prior_weight, o.bones[rw].prior_weight);
  EXPECT_GT(o.bones[rw].prior_weight, 0.0);
  const BoneLengths clean = EstimateBoneLengthsDebiased(NoisyTriangulations(rig, truth, 0.0, 30), sym);
  for (int j : limbs) {
    EXPECT_NEAR(clean.Length(BoneOfJoint(j)), truth[BoneOfJoint(j)], 1e-6) << JointName(j);
  }
}

// Everyone's arms 12 % longer than the generic proportions, under noise heavy enough
// that the prior carries weight: pooling the body bones (the default) brings the
// arms nearer the truth than the generic prior does.
TEST(BonePopulationPrior, PoolsTheOtherPeoplesBodyProportions) {
  const Rig rig = NoiseTestRig();
  auto truth = DefaultBoneLengths(1.7);
  const std::vector<int> arms = {BoneOfJoint(kRElbow), BoneOfJoint(kLElbow), BoneOfJoint(kRWrist),
                                 BoneOfJoint(kLWrist)};
  for (int b : arms) truth[b] *= 1.12;
  BoneLengthOptions data_opt;
  data_opt.trim_correction = true;
  std::vector<BoneLengths> others;
  for (unsigned seed : {21u, 22u, 23u, 24u})
    others.push_back(EstimateBoneLengthsDebiased(NoisyTriangulations(rig, truth, 10.0, 150, seed), data_opt));
  const BonePopulationPrior pop =
      EstimateBonePopulationPrior({&others[0], &others[1], &others[2], &others[3]}, data_opt);
  const auto tri = NoisyTriangulations(rig, truth, 10.0, 150, 25);
  BoneLengthOptions generic_body;
  generic_body.population_body_relative_sd = 0;
  const BoneLengths generic = EstimateBoneLengthsDebiased(tri, generic_body, &pop);
  const BoneLengths pooled = EstimateBoneLengthsDebiased(tri, BoneLengthOptions{}, &pop);
  double err_generic = 0, err_pooled = 0;
  for (int b : arms) {
    EXPECT_GT(pop.ratio[b], 1.04) << "bone " << b << ": the others' arms are 12 % longer";
    EXPECT_GT(generic.bones[b].prior_weight, 0.1) << b << ": the test needs a prior that matters";
    err_generic += std::fabs(generic.Length(b) / truth[b] - 1) / arms.size();
    err_pooled += std::fabs(pooled.Length(b) / truth[b] - 1) / arms.size();
  }
  // Measured 13.2 % -> 8.7 %: the person's own count-trimmed data is short.
  EXPECT_LT(err_pooled, 0.7 * err_generic) << err_pooled << " vs " << err_generic;
  for (int b = 0; b < kNumBones; ++b) {  // the face bones are pooled either way
    if (IsFaceBone(b)) {
      EXPECT_EQ(pooled.Length(b), generic.Length(b)) << "face bone " << b;
    }
  }
}

TEST(Kinematics, TemplatedForwardKinematicsMatchesApplyIncrement) {
  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) dirs[b] = RestDirection(b);
  const SkeletonState base =
      StateFromDirections(Eigen::Vector3d(1, 2, 1.5), Eigen::Matrix3d::Identity(), dirs);
  const auto lengths = DefaultBoneLengths();
  const Pose3D p0 = StatePose(base, lengths);
  for (int b = 0; b < kNumBones; ++b)
    EXPECT_NEAR((p0.joints[kBones[b].child] - p0.joints[kBones[b].parent]).normalized().dot(dirs[b]), 1,
                1e-12);
  std::array<double, kNumPoseParams> x;
  for (int i = 0; i < kNumPoseParams; ++i) x[i] = 0.05 * std::sin(1.7 * i + 0.3);
  std::array<std::array<double, 3>, kNumJoints> fk;
  ForwardKinematics(base.root, base.root_rotation, LocalRotations(base), lengths.data(), x.data(), &fk);
  const Pose3D p1 = StatePose(ApplyIncrement(base, x.data()), lengths);
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_NEAR((p1.joints[j] - Eigen::Vector3d(fk[j][0], fk[j][1], fk[j][2])).norm(), 0, 1e-12);
  for (int b = 0; b < kNumBones; ++b)  // bone lengths are fixed
    EXPECT_NEAR((p1.joints[kBones[b].child] - p1.joints[kBones[b].parent]).norm(), lengths[b], 1e-12);
}

}  // namespace
}  // namespace panopose
