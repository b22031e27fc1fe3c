// The OpenPose PAF decoder on maps rendered from known people: exact recovery.
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/detect/openpose_decoder.h"

namespace panopose {
namespace {

// A standing person in map pixels: joint offsets from the hip centre, times `scale`.
Pose2D Standing(Eigen::Vector2d origin, double scale) {
  static const double kOffsets[kNumJoints][2] = {
      {0, -20}, {0, -14}, {-6, -14}, {-8, -7}, {-9, 0},  {6, -14}, {8, -7},    {9, 0},     {-4, 0},
      {-4, 9},  {-4, 18}, {4, 0},    {4, 9},   {4, 18},  {-2, -22}, {2, -22}, {-4, -21}, {4, -21}};
  Pose2D p;
  for (int j = 0; j < kNumJoints; ++j) {
    p.joints[j].px = origin + scale * Eigen::Vector2d(kOffsets[j][0], kOffsets[j][1]);
    p.joints[j].confidence = 1.0;
  }
  return p;
}

void Drop(Pose2D* p, std::initializer_list<int> joints) {
  for (int j : joints) p->joints[j] = Keypoint2D{};
}

std::vector<Pose2D> Decode(const std::vector<Pose2D>& truth, cv::Size size, OpenPoseDecodeOptions o = {}) {
  std::vector<cv::Mat1f> h, p;
  RenderOpenPoseMaps(truth, size, 1.5, 1.0, &h, &p);
  return DecodeOpenPose(h, p, o);
}

// Every truth person is decoded once with exactly its present joints at their
// positions (within `tol`), and nobody else is.
void ExpectRecovered(const std::vector<Pose2D>& truth, const std::vector<Pose2D>& got, double tol,
                     const std::vector<Pose2D>& expected_override = {}, double min_confidence = 0.99) {
  const std::vector<Pose2D>& want = expected_override.empty() ? truth : expected_override;
  ASSERT_EQ(got.size(), want.size());
  std::vector<bool> used(got.size(), false);
  for (size_t t = 0; t < want.size(); ++t) {
    int best = -1;
    double best_d = 1e18;
    for (size_t g = 0; g < got.size(); ++g) {
      if (used[g]) continue;
      double d = 0;
      for (int j = 0; j < kNumJoints; ++j)
        if (want[t].joints[j].present() && got[g].joints[j].present())
          d += (want[t].joints[j].px - got[g].joints[j].px).norm();
      if (d < best_d) best_d = d, best = static_cast<int>(g);
    }
    ASSERT_GE(best, 0);
    used[best] = true;
    for (int j = 0; j < kNumJoints; ++j) {
      SCOPED_TRACE("person " + std::to_string(t) + " joint " + std::to_string(j));
      ASSERT_EQ(got[best].joints[j].present(), want[t].joints[j].present());
      if (!want[t].joints[j].present()) continue;
      EXPECT_NEAR(got[best].joints[j].px.x(), want[t].joints[j].px.x(), tol);
      EXPECT_NEAR(got[best].joints[j].px.y(), want[t].joints[j].px.y(), tol);
      EXPECT_GT(got[best].joints[j].confidence, min_confidence);
    }
  }
}

TEST(OpenPoseDecoder, LimbTableIsTheCocoTree) {
  // 17 tree limbs + 2 redundant; every PAF channel used exactly once.
  std::vector<int> used(kOpenPosePafs, 0);
  for (const auto& l : kOpenPoseCocoLimbs) ++used[l.paf_x], ++used[l.paf_y];
  for (int c = 0; c < kOpenPosePafs; ++c) EXPECT_EQ(used[c], 1) << c;
  EXPECT_EQ(kOpenPoseCocoLimbs[6].a, kNeck);
  EXPECT_EQ(kOpenPoseCocoLimbs[6].b, kRHip);
  EXPECT_EQ(kOpenPoseCocoLimbs[6].paf_x, 0);  // net_output channel 19
}

TEST(OpenPoseDecoder, LimbTableMatchesOpenPosesNetOutputChannels) {
  // OpenPose's COCO body-part pairs and their PAF channels in net_output (heatmaps
  // first, so PAF channel = 19 + OpenPose's POSE_MAP_INDEX), as in OpenCV's openpose sample.
  const int pairs[19][2] = {{1, 2},  {1, 5},   {2, 3},   {3, 4},  {5, 6},   {6, 7},   {1, 8},
                            {8, 9},  {9, 10},  {1, 11},  {11, 12}, {12, 13}, {1, 0},  {0, 14},
                            {14, 16}, {0, 15}, {15, 17}, {2, 16}, {5, 17}};
  const int channels[19][2] = {{31, 32}, {39, 40}, {33, 34}, {35, 36}, {41, 42}, {43, 44}, {19, 20},
                               {21, 22}, {23, 24}, {25, 26}, {27, 28}, {29, 30}, {47, 48}, {49, 50},
                               {53, 54}, {51, 52}, {55, 56}, {37, 38}, {45, 46}};
  for (int k = 0; k < kOpenPoseLimbs; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(kOpenPoseCocoLimbs[k].a, pairs[k][0]);
    EXPECT_EQ(kOpenPoseCocoLimbs[k].b, pairs[k][1]);
    EXPECT_EQ(kOpenPoseHeatmaps + kOpenPoseCocoLimbs[k].paf_x, channels[k][0]);
    EXPECT_EQ(kOpenPoseHeatmaps + kOpenPoseCocoLimbs[k].paf_y, channels[k][1]);
  }
}

TEST(OpenPoseDecoder, PeaksAreExactAtIntegerAndSubPixelCentres) {
  cv::Mat1f h(40, 60, 0.0f);
  for (int y = 0; y < h.rows; ++y)
    for (int x = 0; x < h.cols; ++x) {
      const double a = std::exp(-((x - 10.0) * (x - 10.0) + (y - 12.0) * (y - 12.0)) / (2 * 2.0));
      const double b = 0.7 * std::exp(-((x - 40.3) * (x - 40.3) + (y - 25.8) * (y - 25.8)) / (2 * 2.0));
      h(y, x) = static_cast<float>(std::max(a, b));
    }
  const auto peaks = FindHeatmapPeaks(h, 0.1);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].px.x(), 10.0, 1e-9);
  EXPECT_NEAR(peaks[0].px.y(), 12.0, 1e-9);
  EXPECT_NEAR(peaks[1].px.x(), 40.3, 1e-4);
  EXPECT_NEAR(peaks[1].px.y(), 25.8, 1e-4);
  EXPECT_LT(peaks[1].score, peaks[0].score);
  // A plateau gives one peak, not four.
  cv::Mat1f flat(10, 10, 0.0f);
  flat(cv::Rect(4, 4, 2, 2)) = 0.5f;
  EXPECT_EQ(FindHeatmapPeaks(flat, 0.1).size(), 1u);
  EXPECT_TRUE(FindHeatmapPeaks(flat, 0.6).empty());
}

TEST(OpenPoseDecoder, TwoPeopleExactly) {
  const std::vector<Pose2D> truth = {Standing({30, 50}, 2), Standing({90, 52}, 2)};
  ExpectRecovered(truth, Decode(truth, {130, 100}), 1e-9);
}

TEST(OpenPoseDecoder, ThreeOverlappingPeopleExactly) {
  // P0's left wrist lies on P1's torso, P1's right wrist on P0's; P2 (larger, nearer)
  // overlaps P1's left arm.
  const std::vector<Pose2D> truth = {Standing({40, 50}, 2), Standing({62, 55}, 2), Standing({100, 70}, 3)};
  const auto got = Decode(truth, {140, 130});
  ExpectRecovered(truth, got, 1e-9);
}

TEST(OpenPoseDecoder, SubPixelPeopleWithinATenthOfAPixel) {
  const std::vector<Pose2D> truth = {Standing({30.4, 50.7}, 2.1), Standing({80.25, 49.5}, 1.9)};
  // Peaks between pixels: the sampled maximum is below 1.
  ExpectRecovered(truth, Decode(truth, {120, 100}), 0.1, {}, 0.85);
}

TEST(OpenPoseDecoder, MissingJointsStayMissingAndOrphansAreNotAttached) {
  Pose2D a = Standing({40, 50}, 2);
  Drop(&a, {kLWrist, kLKnee, kLAnkle, kREye});
  Pose2D b = Standing({100, 50}, 2);
  Drop(&b, {kRKnee});  // its right ankle is then an orphan: no limb reaches it
  Pose2D b_expected = b;
  Drop(&b_expected, {kRAnkle});
  const auto got = Decode({a, b}, {140, 100});
  ExpectRecovered({a, b}, got, 1e-9, {a, b_expected});
}

TEST(OpenPoseDecoder, ThresholdsDropWeakPeople) {
  const std::vector<Pose2D> truth = {Standing({40, 50}, 2)};
  std::vector<cv::Mat1f> h, p;
  RenderOpenPoseMaps(truth, {80, 100}, 1.5, 1.0, &h, &p);
  for (auto& m : h) m *= 0.3;  // peaks 0.3: found, but the mean score falls below a raised bar
  EXPECT_EQ(DecodeOpenPose(h, p).size(), 1u);
  OpenPoseDecodeOptions strict;
  strict.min_mean_score = 1.5;
  EXPECT_TRUE(DecodeOpenPose(h, p, strict).empty());
  OpenPoseDecodeOptions high_peaks;
  high_peaks.peak_threshold = 0.5;
  EXPECT_TRUE(DecodeOpenPose(h, p, high_peaks).empty());
  // PAFs pointing the wrong way connect nothing.
  for (auto& m : p) m *= -1.0;
  EXPECT_TRUE(DecodeOpenPose(h, p).empty());
}

// Hand-made maps for the matching rules: Gaussian peaks and a PAF band along row y.
struct Maps {
  std::vector<cv::Mat1f> h, p;
  Maps(int w, int hgt) {
    for (int i = 0; i < kOpenPoseHeatmaps; ++i) h.emplace_back(hgt, w, 0.0f);
    for (int i = 0; i < kOpenPosePafs; ++i) p.emplace_back(hgt, w, 0.0f);
  }
  void Peak(int joint, double x, double y, double value) {
    cv::Mat1f& m = h[joint];
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.cols; ++c)
        m(r, c) = std::max(m(r, c), static_cast<float>(value * std::exp(-((c - x) * (c - x) + (r - y) * (r - y)) / 4.5)));
  }
  void Paf(int limb, int y, int x0, int x1, double ux, double uy) {
    for (int r = y - 1; r <= y + 1; ++r)
      for (int c = x0; c <= x1; ++c) p[kOpenPoseCocoLimbs[limb].paf_x](r, c) = ux, p[kOpenPoseCocoLimbs[limb].paf_y](r, c) = uy;
  }
};

OpenPoseDecodeOptions Loose() {
  OpenPoseDecodeOptions o;
  o.min_joints = 2;
  o.min_mean_score = 0.0;
  return o;
}

TEST(OpenPoseDecoder, EachCandidateJoinsAtMostOneLimbOfAType) {
  // Two necks in line with one right shoulder, the PAF of limb 0 (neck -> right
  // shoulder) along the whole row: both pairs score alike, the shoulder is used once.
  Maps m(60, 40);
  m.Peak(kNeck, 10, 20, 0.9);
  m.Peak(kNeck, 30, 20, 0.8);
  m.Peak(kRShoulder, 45, 20, 0.9);
  m.Paf(0, 20, 0, 59, 1, 0);
  const auto people = DecodeOpenPose(m.h, m.p, Loose());
  ASSERT_EQ(people.size(), 1u);
  EXPECT_TRUE(people[0].joints[kRShoulder].present());
  EXPECT_NEAR(people[0].joints[kNeck].px.x(), 30, 1e-6);  // the nearer neck (distance prior)
}

TEST(OpenPoseDecoder, DistancePriorPrefersTheNearerPartner) {
  // A neck and two right shoulders on a PAF row; the far one has the stronger peak and
  // comes first, but |B - A| > H / 2 costs it the match.
  Maps m(100, 60);
  m.Peak(kNeck, 10, 30, 0.9);
  m.Peak(kRShoulder, 40, 30, 0.8);
  m.Peak(kRShoulder, 90, 30, 0.95);
  m.Paf(0, 30, 0, 99, 1, 0);
  const auto people = DecodeOpenPose(m.h, m.p, Loose());
  ASSERT_EQ(people.size(), 1u);
  EXPECT_NEAR(people[0].joints[kRShoulder].px.x(), 40, 1e-6);
}

TEST(OpenPoseDecoder, ShoulderEarLimbsNeverStartAPerson) {
  Pose2D p;
  p.joints[kRShoulder] = {Eigen::Vector2d(20, 30), 1.0};
  p.joints[kREar] = {Eigen::Vector2d(24, 12), 1.0};
  std::vector<cv::Mat1f> h, f;
  RenderOpenPoseMaps({p}, {50, 50}, 1.5, 1.0, &h, &f);
  EXPECT_TRUE(DecodeOpenPose(h, f, Loose()).empty());
  // The same two joints joined by a tree limb (neck -> right shoulder) make a person.
  Pose2D q;
  q.joints[kNeck] = {Eigen::Vector2d(20, 30), 1.0};
  q.joints[kRShoulder] = {Eigen::Vector2d(8, 30), 1.0};
  RenderOpenPoseMaps({q}, {50, 50}, 1.5, 1.0, &h, &f);
  EXPECT_EQ(DecodeOpenPose(h, f, Loose()).size(), 1u);
}

TEST(OpenPoseDecoder, PeopleSharingAJointTypeAreNeverMerged) {
  // X = {neck, right shoulder}; Y = {neck, nose, right eye, right ear}. A PAF for the
  // redundant limb right shoulder -> right ear joins X's shoulder to Y's ear: the two
  // both have a neck, so they must stay two people.
  Pose2D x, y;
  x.joints[kNeck] = {Eigen::Vector2d(20, 40), 1.0};
  x.joints[kRShoulder] = {Eigen::Vector2d(10, 40), 1.0};
  y.joints[kNeck] = {Eigen::Vector2d(60, 40), 1.0};
  y.joints[kNose] = {Eigen::Vector2d(60, 30), 1.0};
  y.joints[kREye] = {Eigen::Vector2d(57, 26), 1.0};
  y.joints[kREar] = {Eigen::Vector2d(52, 27), 1.0};
  Maps m(80, 60);
  RenderOpenPoseMaps({x, y}, {80, 60}, 1.5, 1.0, &m.h, &m.p);
  const Eigen::Vector2d a = x.joints[kRShoulder].px, b = y.joints[kREar].px, u = (b - a).normalized();
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 80; ++c) {
      const Eigen::Vector2d v = Eigen::Vector2d(c, r) - a;
      if (v.dot(u) < 0 || v.dot(u) > (b - a).norm() || std::abs(v.x() * u.y() - v.y() * u.x()) > 1.0) continue;
      m.p[kOpenPoseCocoLimbs[17].paf_x](r, c) = static_cast<float>(u.x());
      m.p[kOpenPoseCocoLimbs[17].paf_y](r, c) = static_cast<float>(u.y());
    }
  const auto people = DecodeOpenPose(m.h, m.p, Loose());
  ASSERT_EQ(people.size(), 2u);
  for (const Pose2D& p : people) ASSERT_TRUE(p.joints[kNeck].present());
  EXPECT_NE(people[0].joints[kNeck].px.x(), people[1].joints[kNeck].px.x());
  // Two fragments without a shared joint type are merged by the same limb.
  Pose2D z = y;
  z.joints[kNeck] = Keypoint2D{};
  RenderOpenPoseMaps({x, z}, {80, 60}, 1.5, 1.0, &m.h, &m.p);
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 80; ++c) {
      const Eigen::Vector2d v = Eigen::Vector2d(c, r) - a;
      if (v.dot(u) < 0 || v.dot(u) > (b - a).norm() || std::abs(v.x() * u.y() - v.y() * u.x()) > 1.0) continue;
      m.p[kOpenPoseCocoLimbs[17].paf_x](r, c) = static_cast<float>(u.x());
      m.p[kOpenPoseCocoLimbs[17].paf_y](r, c) = static_cast<float>(u.y());
    }
  const auto merged = DecodeOpenPose(m.h, m.p, Loose());
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].NumPresent(), 5);
}

TEST(OpenPoseDecoder, RejectsWrongChannelCounts) {
  std::vector<cv::Mat1f> h(19, cv::Mat1f(10, 10, 0.0f)), p(37, cv::Mat1f(10, 10, 0.0f));
  EXPECT_THROW(DecodeOpenPose(h, p), Error);
  p.emplace_back(10, 12, 0.0f);
  EXPECT_THROW(DecodeOpenPose(h, p), Error);
}

}  // namespace
}  // namespace panopose
