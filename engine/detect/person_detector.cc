#include "engine/detect/person_detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/core/angles.h"

namespace panopose {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The person's size in source pixels: the larger side of the present joints' box.
double PoseSize(const Pose2D& p, double wrap_width) {
  double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18;
  Eigen::Vector2d ref;
  bool first = true;
  for (const auto& k : p.joints) {
    if (!k.present()) continue;
    double x = k.px.x();
    if (first) ref = k.px, first = false;
    if (wrap_width > 0) x = ref.x() + WrapSymmetric(x - ref.x(), wrap_width);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, k.px.y()), y1 = std::max(y1, k.px.y());
  }
  return first ? 0.0 : std::max(x1 - x0, y1 - y0);
}

// The landmark model on `*crop`, then up to `passes` re-crops around the body it
// found (MediaPipe's tracking crop); a re-crop is kept only while its pose score
// stays >= min_score. `run(crop)` renders and runs the model; `refine(result, crop)`
// builds the next crop.
template <class Crop, class Run, class Refine>
BlazePoseResult LandmarkWithRefinement(Crop* crop, int passes, double min_score, Run run, Refine refine) {
  BlazePoseResult r = run(*crop);
  for (int pass = 0; pass < passes && r.pose_score >= min_score; ++pass) {
    Crop refined = refine(r, *crop);
    BlazePoseResult r2 = run(refined);
    if (r2.pose_score < min_score) break;
    r = std::move(r2);
    *crop = std::move(refined);
  }
  return r;
}

// A pose found in `crop` mapped back to source pixels: joints that do not map
// (outside the crop's view) are left missing.
Pose2D PoseToSource(const Pose2D& in_crop, const CropView& crop) {
  Pose2D out;
  out.score = in_crop.score;
  for (int j = 0; j < kNumJoints; ++j) {
    const Keypoint2D& k = in_crop.joints[j];
    if (!k.present()) continue;
    const auto s = crop.ToSource(k.px);
    if (!s) continue;
    out.joints[j].px = *s;
    out.joints[j].confidence = k.confidence;
  }
  return out;
}

}  // namespace

GnomonicCrop CropForAngularBox(const EquirectCamera& camera, const AngularBox& box, double scale,
                               double max_half_fov, int size) {
  const double elev = 0.5 * (box.elevation_top + box.elevation_bottom);
  const Eigen::Vector3d f = AzimuthElevationToBearing(box.azimuth, elev);
  const Eigen::Vector3d r(-std::sin(box.azimuth), -std::cos(box.azimuth), 0.0);
  const Eigen::Vector3d u = r.cross(f);
  double ext = 1e-3;
  const int n = 6;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double az = box.azimuth - box.half_width + 2 * box.half_width * t;
    const double el = box.elevation_bottom + (box.elevation_top - box.elevation_bottom) * t;
    for (const auto& [a, e] : {std::pair{az, box.elevation_top}, std::pair{az, box.elevation_bottom},
                               std::pair{box.azimuth - box.half_width, el}, std::pair{box.azimuth + box.half_width, el}}) {
      const Eigen::Vector3d b = AzimuthElevationToBearing(a, e);
      const double z = b.dot(f);
      if (z <= 1e-6) {
        ext = 1e6;
        continue;
      }
      ext = std::max({ext, std::abs(b.dot(r) / z), std::abs(b.dot(u) / z)});
    }
  }
  const double half_fov = std::min(std::atan(scale * ext), max_half_fov);
  return GnomonicCrop(camera, box.azimuth, elev, half_fov, size);
}

PersonDetector::PersonDetector(const std::filesystem::path& landmark_model, const PersonDetectorOptions& options)
    : landmarker_(landmark_model), options_(options) {}

std::optional<DetectedPerson> PersonDetector::Finish(const BlazePoseResult& r, const CropView& crop,
                                                     DetectTimings* timings) {
  if (r.pose_score < options_.min_pose_score) return std::nullopt;
  const auto t0 = Clock::now();
  DetectedPerson d;
  d.score = r.pose_score;
  Pose2D in_crop = BlazePoseToCoco18(r, options_.joints);
  in_crop.score = r.pose_score;
  d.pose = PoseToSource(in_crop, crop);
  d.mask = crop.MaskToSource(r.segmentation, options_.mask_threshold);
  if (timings) timings->map_back_ms += Ms(t0, Clock::now());
  return d;
}

BlazePoseResult PersonDetector::RunLandmarks(const cv::Mat& image, const CropView& crop, DetectTimings* timings) {
  const auto t0 = Clock::now();
  const cv::Mat c = crop.Render(image);
  const auto t1 = Clock::now();
  BlazePoseResult r = landmarker_.Run(c);
  const auto t2 = Clock::now();
  if (timings) timings->crop_ms += Ms(t0, t1), timings->landmark_ms += Ms(t1, t2), ++timings->crops;
  return r;
}

std::optional<DetectedPerson> PersonDetector::DetectInCrop(const cv::Mat& image, const CropView& crop,
                                                           DetectTimings* timings) {
  return Finish(RunLandmarks(image, crop, timings), crop, timings);
}

std::vector<DetectedPerson> PersonDetector::DetectEquirect(const cv::Mat& image,
                                                           const std::vector<AngularBox>& proposals,
                                                           DetectTimings* timings) {
  const EquirectCamera cam(image.cols, image.rows);
  const double max_fov = options_.max_half_fov_deg * kDeg;
  std::vector<DetectedPerson> people;
  for (const AngularBox& box : proposals) {
    GnomonicCrop crop = CropForAngularBox(cam, box, options_.crop_scale, max_fov, kBlazePoseInput);
    const BlazePoseResult r = LandmarkWithRefinement(
        &crop, options_.refine_passes, options_.min_pose_score,
        [&](const GnomonicCrop& cr) { return RunLandmarks(image, cr, timings); },
        [&](const BlazePoseResult& res, const GnomonicCrop& cr) {
          // MediaPipe's tracking crop: centred on the body centre, side 2 x scale distance.
          const Eigen::Vector3d centre = cr.CropToBearing(res.body_centre);
          const double half_px = options_.crop_scale * (res.body_scale_point - res.body_centre).norm();
          // Angular half-size: measured at the new centre from the crop's focal length.
          const double half_fov = std::min(std::atan(half_px / cr.focal_px()), max_fov);
          const double az = std::atan2(-centre.y(), centre.x());
          const double el = std::atan2(centre.z(), std::hypot(centre.x(), centre.y()));
          return GnomonicCrop(cam, az, el, std::max(half_fov, 2 * kDeg), kBlazePoseInput);
        });
    auto d = Finish(r, crop, timings);
    if (!d) continue;
    d->source = box.source;
    people.push_back(std::move(*d));
  }
  return RemoveDuplicates(std::move(people), image.cols);
}

std::vector<DetectedPerson> PersonDetector::DetectPerspective(const cv::Mat& image,
                                                              const std::vector<PixelBox>& proposals,
                                                              DetectTimings* timings) {
  std::vector<DetectedPerson> people;
  for (const PixelBox& box : proposals) {
    AffineCrop crop(box.Centre(), options_.crop_scale * std::max(box.w, box.h), kBlazePoseInput, image.cols,
                    image.rows);
    const BlazePoseResult r = LandmarkWithRefinement(
        &crop, options_.refine_passes, options_.min_pose_score,
        [&](const AffineCrop& cr) { return RunLandmarks(image, cr, timings); },
        [&](const BlazePoseResult& res, const AffineCrop& cr) {
          const Eigen::Vector2d centre = *cr.ToSource(res.body_centre);
          const double scale = kBlazePoseInput / (options_.crop_scale * std::max(box.w, box.h));
          const double side = 2 * options_.crop_scale * (res.body_scale_point - res.body_centre).norm() / scale;
          return AffineCrop(centre, std::max(side, 8.0), kBlazePoseInput, image.cols, image.rows);
        });
    auto d = Finish(r, crop, timings);
    if (!d) continue;
    d->source = "box";
    people.push_back(std::move(*d));
  }
  return RemoveDuplicates(std::move(people), 0.0);
}

std::vector<DetectedPerson> PersonDetector::RemoveDuplicates(std::vector<DetectedPerson> people,
                                                             double wrap_width) const {
  return RemoveDuplicatePeople(std::move(people), options_.duplicate_distance, wrap_width);
}

std::vector<DetectedPerson> RemoveDuplicatePeople(std::vector<DetectedPerson> people, double duplicate_distance,
                                                  double wrap_width, bool prefer_more_joints) {
  std::stable_sort(people.begin(), people.end(), [&](const DetectedPerson& a, const DetectedPerson& b) {
    if (prefer_more_joints && a.pose.NumPresent() != b.pose.NumPresent())
      return a.pose.NumPresent() > b.pose.NumPresent();
    return a.score > b.score;
  });
  std::vector<DetectedPerson> kept;
  for (auto& p : people) {
    bool dup = false;
    for (const auto& k : kept) {
      double sum = 0;
      int n = 0;
      for (int j = 0; j < kNumJoints; ++j) {
        if (!p.pose.joints[j].present() || !k.pose.joints[j].present()) continue;
        Eigen::Vector2d d = p.pose.joints[j].px - k.pose.joints[j].px;
        if (wrap_width > 0) d.x() = WrapSymmetric(d.x(), wrap_width);
        sum += d.norm();
        ++n;
      }
      const double size = std::max(PoseSize(k.pose, wrap_width), 1.0);
      if (n >= 4 && sum / n < duplicate_distance * size) dup = true;
    }
    if (!dup) kept.push_back(std::move(p));
  }
  return kept;
}

std::vector<DetectedPerson> DetectWithCropModel(CropPoseModel& model, const cv::Mat& image,
                                                const std::vector<GnomonicCrop>& crops,
                                                const std::vector<std::string>& sources, double min_score,
                                                double duplicate_distance, DetectTimings* timings) {
  std::vector<DetectedPerson> people;
  for (size_t i = 0; i < crops.size(); ++i) {
    const GnomonicCrop& crop = crops[i];
    const auto t0 = Clock::now();
    const cv::Mat c = crop.Render(image);
    const auto t1 = Clock::now();
    const std::vector<Pose2D> found = model.Run(c);
    const auto t2 = Clock::now();
    for (const Pose2D& in_crop : found) {
      if (in_crop.score < min_score) continue;
      DetectedPerson d;
      d.score = in_crop.score;
      d.source = i < sources.size() ? sources[i] : "crop";
      d.pose = PoseToSource(in_crop, crop);
      if (d.pose.NumPresent() > 0) people.push_back(std::move(d));
    }
    if (timings) timings->crop_ms += Ms(t0, t1), timings->landmark_ms += Ms(t1, t2), ++timings->crops;
    if (timings) timings->map_back_ms += Ms(t2, Clock::now());
  }
  return RemoveDuplicatePeople(std::move(people), duplicate_distance, image.cols, model.bottom_up());
}

FrameDetections ToFrameDetections(const std::vector<DetectedPerson>& people) {
  FrameDetections f;
  for (const auto& p : people) {
    if (!p.mask.empty()) {
      Segment s;
      s.mask = p.mask;
      s.score = p.score;
      s.pose = p.pose;
      f.segments.push_back(std::move(s));
    } else {
      f.poses.push_back(p.pose);
    }
  }
  return f;
}

}  // namespace panopose
