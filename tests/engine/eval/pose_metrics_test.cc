#include "engine/eval/pose_metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "engine/camera/equirect_camera.h"

namespace panopose {
namespace {

Pose3D SomePose(double shift = 0) {
  Pose3D p;
  for (int j = 0; j < kNumJoints; ++j) {
    p.joints[j] = Eigen::Vector3d(0.1 * j, std::sin(j), 1 + 0.05 * j * j / 10.0 + shift);
    p.valid[j] = true;
  }
  return p;
}

TEST(PoseErrors, HandComputedMpjpe) {
  const Pose3D gt = SomePose();
  Pose3D est = gt;
  est.joints[kNeck].x() += 0.18;  // 180 mm on one joint of 18 -> 10 mm mean
  const PoseErrors e = ComputePoseErrors({est}, {gt});
  EXPECT_NEAR(e.mpjpe_mm, 10.0, 1e-9);
  EXPECT_NEAR(e.per_joint_mm[kNeck], 180.0, 1e-9);
  EXPECT_EQ(e.joints, 18);
  est.valid[kNeck] = false;  // invalid joints are not scored
  EXPECT_NEAR(ComputePoseErrors({est}, {gt}).mpjpe_mm, 0.0, 1e-12);
}

TEST(PoseErrors, ProcrustesRemovesSimilarity) {
  const Pose3D gt = SomePose();
  Pose3D est;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int j = 0; j < kNumJoints; ++j) {
    est.joints[j] = 1.3 * r * gt.joints[j] + Eigen::Vector3d(0.5, -2, 1);
    est.valid[j] = true;
  }
  const PoseErrors e = ComputePoseErrors({est}, {gt});
  EXPECT_GT(e.mpjpe_mm, 100);
  EXPECT_NEAR(e.pa_mpjpe_mm, 0.0, 1e-6);
}

TEST(PoseErrors, MaskRestrictsToCommonJoints) {
  const Pose3D gt = SomePose();
  Pose3D est = SomePose(0.01), other = gt;
  for (int j = 0; j < 9; ++j) other.valid[j] = false;
  est.joints[0].z() += 1.0;  // big error on a joint the mask drops
  const auto mask = IntersectValid({est}, {other});
  const PoseErrors e = ComputePoseErrors({est}, {gt}, &mask);
  EXPECT_EQ(e.joints, 9);
  EXPECT_NEAR(e.mpjpe_mm, 10.0, 1e-9);
}

TEST(ReprojectionErrors, RawAndDistanceNormalised) {
  RigCamera cam;
  cam.model = std::make_shared<EquirectCamera>(3600, 1800);
  Pose3D near, far;
  near.joints[kNeck] = Eigen::Vector3d(2, 0, 0), near.valid[kNeck] = true;
  far.joints[kNeck] = Eigen::Vector3d(6, 0, 0), far.valid[kNeck] = true;
  Pose2D ref_near, ref_far;
  const Eigen::Vector2d pn = *cam.ProjectWorld(near.joints[kNeck]);
  ref_near.joints[kNeck] = {pn + Eigen::Vector2d(6, 0), 1};  // 6 px at 2 m
  ref_far.joints[kNeck] = {pn + Eigen::Vector2d(-2, 0), 1};  // 2 px at 6 m (same direction)
  const auto r = ComputeReprojectionErrors(cam, {near, far}, {ref_near, ref_far});
  EXPECT_EQ(r.joints, 2);
  EXPECT_NEAR(r.mean_px, 4.0, 1e-9);
  // d_mean = 4: 6 * 2/4 + 2 * 6/4 = 3 + 3 -> 3 px per joint.
  EXPECT_NEAR(r.normalised_px, 3.0, 1e-9);
  // Across the seam: reference just left of the seam, estimate just right.
  Pose3D behind;
  behind.joints[kNeck] = Eigen::Vector3d(-3, 0.001, 0), behind.valid[kNeck] = true;
  Pose2D ref;
  ref.joints[kNeck] = {*cam.ProjectWorld(Eigen::Vector3d(-3, -0.001, 0)), 1};
  EXPECT_LT(ComputeReprojectionErrors(cam, {behind}, {ref}).mean_px, 1.0);
}

}  // namespace
}  // namespace panopose
