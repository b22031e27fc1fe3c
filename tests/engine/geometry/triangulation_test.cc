#include "engine/geometry/triangulation.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/camera/equirect_camera.h"
#include "engine/core/angles.h"

namespace panopose {
namespace {

Ray RayTo(const Eigen::Vector3d& origin, const Eigen::Vector3d& target) {
  Ray r;
  r.origin = origin;
  r.direction = (target - origin).normalized();
  return r;
}

TEST(TriangulateRays, ExactOnNoiseFreeRays) {
  const Eigen::Vector3d p(0.7, 3.1, 1.2);
  const std::vector<Eigen::Vector3d> cams = {{-1.8, 0, 1.4}, {1.8, 0, 1.4}, {0, -2, 1.5}};
  for (size_t n = 2; n <= 3; ++n) {
    std::vector<Ray> rays;
    for (size_t i = 0; i < n; ++i) rays.push_back(RayTo(cams[i], p));
    const auto t = TriangulateRays(rays);
    ASSERT_TRUE(t.ok()) << ToString(t.status);
    EXPECT_NEAR((t.point - p).norm(), 0, 1e-9);
    for (size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(t.depths[i], (p - cams[i]).norm(), 1e-9);
      EXPECT_NEAR(t.residuals[i], 0, 1e-9);
    }
    EXPECT_GT(t.max_angle_deg, 10);
  }
}

TEST(TriangulateRays, StableWithNoise) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, DegToRad(0.2));
  const Eigen::Vector3d a(-1.8, 0, 1.4), b(1.8, 0, 1.4);
  double sum_err = 0;
  const int trials = 500;
  for (int i = 0; i < trials; ++i) {
    const Eigen::Vector3d p(std::uniform_real_distribution<double>(-3, 3)(rng),
                            std::uniform_real_distribution<double>(2, 6)(rng), 1.0);
    std::vector<Ray> rays = {RayTo(a, p), RayTo(b, p)};
    for (auto& r : rays) {
      r.direction += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      r.direction.normalize();
    }
    const auto t = TriangulateRays(rays);
    ASSERT_TRUE(t.ok());
    sum_err += (t.point - p).norm();
  }
  // 0.2 deg of noise at 2-6 m with a 3.6 m baseline: a few cm on average.
  EXPECT_LT(sum_err / trials, 0.06);
  EXPECT_GT(sum_err / trials, 0.001);  // the noise did reach the result
}

TEST(TriangulateRays, DegenerateCasesAreFlaggedNeverNaN) {
  const Eigen::Vector3d a(-1.8, 0, 1.4), b(1.8, 0, 1.4);
  // Parallel rays (a point at infinity).
  Ray r1{a, Eigen::Vector3d(0, 1, 0)}, r2{b, Eigen::Vector3d(0, 1, 0)};
  auto t = TriangulateRays({r1, r2});
  EXPECT_EQ(t.status, TriangulationStatus::kParallel);
  EXPECT_TRUE(t.point.allFinite());
  // A point on the baseline between the cameras: anti-parallel rays.
  t = TriangulateRays({RayTo(a, {0, 0, 1.4}), RayTo(b, {0, 0, 1.4})});
  EXPECT_EQ(t.status, TriangulationStatus::kParallel);
  EXPECT_TRUE(t.point.allFinite());
  // Behind a camera: rays diverge; the closest point lies behind both origins.
  t = TriangulateRays({RayTo(a, a + Eigen::Vector3d(-1, -1, 0)), RayTo(b, b + Eigen::Vector3d(1, -1, 0))});
  EXPECT_EQ(t.status, TriangulationStatus::kBehindCamera);
  EXPECT_TRUE(t.point.allFinite());
  // One ray, or a zero direction.
  EXPECT_EQ(TriangulateRays({r1}).status, TriangulationStatus::kTooFewRays);
  Ray bad{b, Eigen::Vector3d::Zero()};
  t = TriangulateRays({r1, bad});
  EXPECT_EQ(t.status, TriangulationStatus::kTooFewRays);
  EXPECT_TRUE(t.point.allFinite());
}

TEST(TriangulateAzimuths, Figure2ExactTau) {
  Stereo360RigOptions o;
  o.baseline_m = 3.6;
  const Rig rig = MakeStereo360Rig(o);
  const RigCamera& a = rig.cameras[0];
  const RigCamera& b = rig.cameras[1];
  const Eigen::Vector3d person(0.5, 2.0, 0.9);
  // Azimuths as eq. 1 gives them from each image.
  const auto pa = a.ProjectWorld(person), pb = b.ProjectWorld(person);
  const auto& cam = static_cast<const EquirectCamera&>(*a.model);
  const double ta = cam.XToAzimuth(pa->x()), tb = cam.XToAzimuth(pb->x());
  const auto t = TriangulateAzimuths(a, ta, b, tb);
  ASSERT_TRUE(t.ok()) << ToString(t.status);
  EXPECT_NEAR((t.point - person.head<2>()).norm(), 0, 1e-9);
  EXPECT_NEAR(t.tau_a, (person.head<2>() - a.position.head<2>()).norm(), 1e-9);
  EXPECT_NEAR(t.tau_b, (person.head<2>() - b.position.head<2>()).norm(), 1e-9);
  // Hand-computed: a at (-1.8, 0), person at (0.5, 2): tau_a = hypot(2.3, 2).
  EXPECT_NEAR(t.tau_a, std::hypot(2.3, 2.0), 1e-9);
  EXPECT_NEAR(t.tau_b, std::hypot(1.3, 2.0), 1e-9);
}

TEST(TriangulateAzimuths, DegenerateCases) {
  const Eigen::Vector2d a(-1.8, 0), b(1.8, 0);
  // On the baseline between the cameras: each looks at the other.
  auto t = TriangulateFloorRays(a, {1, 0}, b, {-1, 0});
  EXPECT_EQ(t.status, TriangulationStatus::kOnBaseline);
  EXPECT_NEAR(t.tau_a, 1.8, 1e-12);
  // Both looking the same way along the baseline line (person beyond b).
  t = TriangulateFloorRays(a, {1, 0}, b, {1, 0});
  EXPECT_EQ(t.status, TriangulationStatus::kParallel);
  // Parallel rays (person at infinity).
  t = TriangulateFloorRays(a, {0, 1}, b, {0, 1});
  EXPECT_EQ(t.status, TriangulationStatus::kParallel);
  EXPECT_TRUE(std::isfinite(t.tau_a) && std::isfinite(t.tau_b));
  // Intersection behind camera a.
  t = TriangulateFloorRays(a, {-1, -1}, b, {-1, 1});
  EXPECT_EQ(t.status, TriangulationStatus::kBehindCamera);
  // Nearly parallel, far away: clamped to the range.
  t = TriangulateFloorRays(a, {0.001, 1}, b, {-0.001, 1}, {0.01, 50});
  EXPECT_EQ(t.status, TriangulationStatus::kParallel);
  EXPECT_LE(t.tau_a, 50);
  // Zero direction.
  t = TriangulateFloorRays(a, {0, 0}, b, {0, 1});
  EXPECT_FALSE(t.ok());
  EXPECT_TRUE(t.point.allFinite());
}

}  // namespace
}  // namespace panopose
