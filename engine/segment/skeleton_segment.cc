#include "engine/segment/skeleton_segment.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/skeleton/skeleton_def.h"

namespace panopose {

std::optional<WrappedMask> SegmentFromPose(const Pose2D& pose, int image_width, int image_height,
                                           const SkeletonSegmentOptions& o) {
  if (image_width <= 0 || image_height <= 0) return std::nullopt;
  auto ok = [&](int j) { return pose.joints[j].confidence > o.min_confidence; };
  int present = 0, ref = -1;
  for (int j = 0; j < kNumJoints; ++j)
    if (ok(j)) {
      ++present;
      if (ref < 0) ref = j;
    }
  if (ok(kNeck)) ref = kNeck;
  if (present < o.min_joints) return std::nullopt;
  // Unwrap every x about the reference joint: a seam-crossing person becomes one blob.
  const double ref_x = pose.joints[ref].px.x();
  std::vector<cv::Point2d> p(kNumJoints);
  double ymin = 1e300, ymax = -1e300;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!ok(j)) continue;
    p[j] = {ref_x + WrapSymmetric(pose.joints[j].px.x() - ref_x, image_width), pose.joints[j].px.y()};
    ymin = std::min(ymin, p[j].y);
    ymax = std::max(ymax, p[j].y);
  }
  auto dist = [&](int a, int b) { return (ok(a) && ok(b)) ? cv::norm(p[a] - p[b]) : 0.0; };
  double scale = std::max({dist(kNeck, kRHip), dist(kNeck, kLHip), dist(kRShoulder, kLShoulder),
                           (ymax - ymin) / 3.0, 4.0});
  const double limb = std::max(2.0, o.limb_width * scale);
  const double margin = scale;
  double xmin = 1e300, xmax = -1e300;
  for (int j = 0; j < kNumJoints; ++j)
    if (ok(j)) {
      xmin = std::min(xmin, p[j].x);
      xmax = std::max(xmax, p[j].x);
    }
  const int ox = static_cast<int>(std::floor(xmin - margin));
  const int oy = static_cast<int>(std::floor(ymin - margin));
  const int cw = static_cast<int>(std::ceil(xmax + margin)) - ox + 1;
  const int ch = static_cast<int>(std::ceil(ymax + margin + o.foot_extend * scale)) - oy + 1;
  cv::Mat1b canvas(ch, cw, uchar(0));
  auto local = [&](const cv::Point2d& q) {
    return cv::Point(static_cast<int>(std::lround(q.x - ox)), static_cast<int>(std::lround(q.y - oy)));
  };
  const int thick = std::max(1, static_cast<int>(std::lround(limb)));
  for (const Bone& b : kBones) {
    if (!ok(b.parent) || !ok(b.child)) continue;
    if (b.child >= kREye) continue;  // the face is covered by the head disc
    cv::line(canvas, local(p[b.parent]), local(p[b.child]), 255, thick, cv::LINE_8);
  }
  // Torso: shoulders and hips, padded.
  std::vector<cv::Point> torso;
  for (int j : {kRShoulder, kLShoulder, kLHip, kRHip})
    if (ok(j)) torso.push_back(local(p[j]));
  if (torso.size() >= 3) {
    std::vector<cv::Point> hull;
    cv::convexHull(torso, hull);
    cv::fillConvexPoly(canvas, hull, 255);
    cv::polylines(canvas, hull, true, 255, std::max(1, static_cast<int>(o.torso_pad * scale * 2)));
  }
  // Head disc on the nose (or the neck, raised).
  const int head_r = std::max(1, static_cast<int>(std::lround(o.head_radius * scale)));
  if (ok(kNose)) cv::circle(canvas, local(p[kNose]), head_r, 255, cv::FILLED);
  else if (ok(kNeck)) cv::circle(canvas, local(p[kNeck] - cv::Point2d(0, head_r)), head_r, 255, cv::FILLED);
  // Feet.
  for (int j : {kRAnkle, kLAnkle})
    if (ok(j))
      cv::line(canvas, local(p[j]), local(p[j] + cv::Point2d(0, o.foot_extend * scale)), 255, thick);
  // Clip rows to the image, cap the width at one turn, and crop tight.
  const int y_begin = std::max(0, -oy), y_end = std::min(ch, image_height - oy);
  if (y_end <= y_begin) return std::nullopt;
  cv::Mat1b rows = canvas.rowRange(y_begin, y_end);
  if (rows.cols > image_width) rows = rows.colRange(0, image_width);
  const cv::Rect box = cv::boundingRect(rows);
  if (box.area() == 0) return std::nullopt;
  WrappedMask m;
  m.image_width = image_width;
  m.image_height = image_height;
  m.x0 = static_cast<int>(WrapPositive(ox + box.x, image_width));
  m.y0 = oy + y_begin + box.y;
  m.crop = rows(box).clone();
  return m;
}

}  // namespace panopose
