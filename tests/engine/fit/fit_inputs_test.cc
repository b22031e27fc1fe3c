#include "engine/fit/fit_inputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/skeleton/skeleton_def.h"

namespace panopose {
namespace {

// A person-shaped mask `height` px tall whose segmentation lost the thin limbs: the
// torso and head as a filled box, nothing where the arms and legs are.
WrappedMask TorsoOnlyMask(int x0, int y0, int height) {
  WrappedMask m;
  m.image_width = 480, m.image_height = 240;
  m.x0 = x0, m.y0 = y0;
  m.crop = cv::Mat1b(height, height / 2, uchar(0));
  cv::rectangle(m.crop, cv::Rect(height / 8, 0, height / 4, height / 2), cv::Scalar(255), cv::FILLED);
  return m;
}

// Its skeleton: nose, neck and hips on the mask; elbows, wrists, knees and ankles
// `off` px beside the torso box, where the lost limbs were. 4 of 12 joints inside.
Pose2D SkeletonBesideTheLimbs(const WrappedMask& m, int off) {
  Pose2D p;
  const double h = m.crop.rows, left = m.x0 + h / 8, right = m.x0 + h / 8 + h / 4 - 1;
  auto set = [&](int j, double x, double y) { p.joints[j] = {Eigen::Vector2d(x, m.y0 + y), 0.9}; };
  const double mid = std::round((left + right) / 2);
  set(kNose, mid, 0.05 * h), set(kNeck, mid, 0.15 * h);
  set(kRHip, left + 1, 0.4 * h), set(kLHip, right - 1, 0.4 * h);
  set(kRElbow, left - off, 0.2 * h), set(kLElbow, right + off, 0.2 * h);
  set(kRWrist, left - off, 0.3 * h), set(kLWrist, right + off, 0.3 * h);
  set(kRKnee, left - off, 0.35 * h), set(kLKnee, right + off, 0.35 * h);
  set(kRAnkle, left - off, 0.45 * h), set(kLAnkle, right + off, 0.45 * h);
  return p;
}

// AttachPosesToSegments: a small mask (a low-resolution video or a far person) whose
// limbs the segmentation lost still gets its skeleton when the limb joints lie within
// 2 px of it; a large mask does not (on the 1920-column bed that cost single people
// up to 91 mm), nor does a joint 4 px out.
TEST(AttachPosesToSegments, ASmallMaskTakesASkeletonWhoseLimbsAreJustOutsideIt) {
  for (const auto& [height, off, attached] :
       std::vector<std::tuple<int, int, bool>>{{40, 2, true}, {40, 4, false}, {80, 2, false}}) {
    CameraDetections cam;
    cam.frames.resize(1);
    FrameDetections& fd = cam.frames[0];
    fd.segments.push_back(Segment{TorsoOnlyMask(100, 60, height), 1.0, std::nullopt});
    const Pose2D pose = SkeletonBesideTheLimbs(fd.segments[0].mask, off);
    int inside = 0;
    for (const auto& k : pose.joints) inside += k.present() && fd.segments[0].mask.Contains(k.px.x(), k.px.y());
    ASSERT_EQ(pose.NumPresent(), 12);
    ASSERT_EQ(inside, 4) << "head and torso on the mask, the eight limb joints off it";
    fd.poses.push_back(pose);
    EXPECT_EQ(AttachPosesToSegments(&cam), attached ? 1 : 0) << height << " px, " << off << " px out";
    EXPECT_EQ(fd.segments[0].pose.has_value(), attached);
    EXPECT_EQ(fd.poses.size(), attached ? 0u : 1u);
  }
}

// The first round (joints on the mask itself) still decides between two segments: a
// skeleton on one small mask is not given to its neighbour.
TEST(AttachPosesToSegments, TheMaskThatHoldsTheJointsWinsOverANeighbourWithinTheRadius) {
  CameraDetections cam;
  cam.frames.resize(1);
  FrameDetections& fd = cam.frames[0];
  WrappedMask a = TorsoOnlyMask(100, 60, 40), b = TorsoOnlyMask(100, 60, 40);
  a.crop.setTo(255);
  b.x0 = a.x0 + a.crop.cols + 1;  // b starts 2 px right of a's last column
  b.crop.setTo(255);
  fd.segments.push_back(Segment{b, 1.0, std::nullopt});
  fd.segments.push_back(Segment{a, 1.0, std::nullopt});
  Pose2D p;
  for (int j = 0; j < kNumJoints; ++j) p.joints[j] = {Eigen::Vector2d(a.x0 + 5 + j % 10, a.y0 + 2 * j), 0.9};
  fd.poses.push_back(p);
  EXPECT_EQ(AttachPosesToSegments(&cam), 1);
  EXPECT_TRUE(fd.segments[1].pose.has_value());
  EXPECT_FALSE(fd.segments[0].pose.has_value());
}

}  // namespace
}  // namespace panopose
