#include "engine/detect/proposals.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/detect/crop_view.h"
#include "engine/detect/model_files.h"

namespace panopose {
AngularBox AngularBoxFromPixels(const EquirectCamera& camera, const PixelBox& box) {
  const double W = camera.width(), H = camera.height();
  AngularBox a;
  const double left = box.x * 2 * kPi / W - kPi;
  a.half_width = 0.5 * box.w * 2 * kPi / W;
  a.azimuth = WrapSymmetric(left + a.half_width, 2 * kPi);
  a.elevation_top = kPi / 2 - box.y * kPi / H;
  a.elevation_bottom = kPi / 2 - (box.y + box.h) * kPi / H;
  a.score = box.score;
  return a;
}

PixelBox PixelsFromAngularBox(const EquirectCamera& camera, const AngularBox& a) {
  const double W = camera.width(), H = camera.height();
  PixelBox b;
  double x = (a.azimuth - a.half_width + kPi) * W / (2 * kPi);
  x = std::fmod(x, W);
  if (x < 0) x += W;
  b.x = x;
  b.w = 2 * a.half_width * W / (2 * kPi);
  b.y = (kPi / 2 - a.elevation_top) * H / kPi;
  b.h = (a.elevation_top - a.elevation_bottom) * H / kPi;
  b.score = a.score;
  return b;
}

double AngularIou(const AngularBox& a, const AngularBox& b) {
  const double d = std::abs(WrapSymmetric(a.azimuth - b.azimuth, 2 * kPi));
  const double ix = std::max(0.0, std::min(a.half_width, b.half_width + d) -
                                      std::max(-a.half_width, d - b.half_width));
  const double iy = std::max(0.0, std::min(a.elevation_top, b.elevation_top) -
                                      std::max(a.elevation_bottom, b.elevation_bottom));
  const double inter = ix * iy;
  const double area_a = 2 * a.half_width * (a.elevation_top - a.elevation_bottom);
  const double area_b = 2 * b.half_width * (b.elevation_top - b.elevation_bottom);
  const double uni = area_a + area_b - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double PixelIou(const PixelBox& a, const PixelBox& b) {
  const double ix = std::max(0.0, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double iy = std::max(0.0, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double inter = ix * iy, uni = a.w * a.h + b.w * b.h - inter;
  return uni > 0 ? inter / uni : 0.0;
}

template <typename Box, typename Iou>
static std::vector<Box> Suppress(std::vector<Box> boxes, double max_iou, Iou iou) {
  std::stable_sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.score > b.score; });
  std::vector<Box> kept;
  for (const Box& b : boxes) {
    bool overlaps = false;
    for (const Box& k : kept) overlaps = overlaps || iou(b, k) > max_iou;
    if (!overlaps) kept.push_back(b);
  }
  return kept;
}

std::vector<AngularBox> SuppressOverlaps(std::vector<AngularBox> boxes, double max_iou) {
  return Suppress(std::move(boxes), max_iou, AngularIou);
}
std::vector<PixelBox> SuppressOverlaps(std::vector<PixelBox> boxes, double max_iou) {
  return Suppress(std::move(boxes), max_iou, PixelIou);
}

// --- Darknet -----------------------------------------------------------------

DarknetPersonDetector::DarknetPersonDetector(const DarknetOptions& options) : options_(options) {
  const std::string how = "Give the Darknet .cfg and .weights files of a person detector in the "
                          "detector settings (e.g. Yolo-Fastest 1.1 body).";
  RequireModelFile(options.cfg, "Darknet config", how);
  RequireModelFile(options.weights, "Darknet weights", how);
  try {
    net_ = cv::dnn::readNetFromDarknet(options.cfg, options.weights);
  } catch (const cv::Exception& e) {
    throw Error(options.cfg + " / " + options.weights + ": OpenCV cannot read this Darknet model (" +
                e.msg + ")");
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  outputs_ = net_.getUnconnectedOutLayersNames();
}

std::vector<PixelBox> DarknetPersonDetector::Detect(const cv::Mat& image) {
  const cv::Mat blob = cv::dnn::blobFromImage(image, 1.0 / 255.0, cv::Size(options_.input_size, options_.input_size),
                                              cv::Scalar(), true, false);
  net_.setInput(blob);
  std::vector<cv::Mat> outs;
  net_.forward(outs, outputs_);
  std::vector<PixelBox> boxes;
  for (const cv::Mat& o : outs) {
    for (int r = 0; r < o.rows; ++r) {
      const float* p = o.ptr<float>(r);
      const int cls = 5 + options_.person_class;
      if (cls >= o.cols) continue;
      const double score = p[cls];  // OpenCV's region layer already multiplies by objectness
      if (score < options_.min_score) continue;
      PixelBox b;
      b.w = p[2] * image.cols;
      b.h = p[3] * image.rows;
      b.x = p[0] * image.cols - 0.5 * b.w;
      b.y = p[1] * image.rows - 0.5 * b.h;
      b.score = score;
      boxes.push_back(b);
    }
  }
  return SuppressOverlaps(std::move(boxes), options_.nms_iou);
}

std::optional<AngularBox> AngularBoxInView(const GnomonicCrop& view, const PixelBox& b) {
  const double view_size = view.size();
  // A box cut by the view's left or right edge is left to the neighbouring view
  // (views overlap), unless it is too wide for any one view.
  const double margin = 2.0;
  const bool cut = b.x < margin || b.x + b.w > view_size - margin;
  if (cut && b.w < 0.5 * view_size) return std::nullopt;
  const double az = view.azimuth();
  // The box's outline, sampled, mapped to bearings; its angular extent.
  double dmin = 1e9, dmax = -1e9, top = -1e9, bottom = 1e9;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    for (const Eigen::Vector2d& q :
         {Eigen::Vector2d(b.x + t * b.w - 0.5, b.y - 0.5), Eigen::Vector2d(b.x + t * b.w - 0.5, b.y + b.h - 0.5),
          Eigen::Vector2d(b.x - 0.5, b.y + t * b.h - 0.5), Eigen::Vector2d(b.x + b.w - 0.5, b.y + t * b.h - 0.5)}) {
      const Eigen::Vector3d d = view.CropToBearing(q);
      const double theta = std::atan2(-d.y(), d.x());
      const double phi = std::atan2(d.z(), std::hypot(d.x(), d.y()));
      const double rel = WrapSymmetric(theta - az, 2 * kPi);
      dmin = std::min(dmin, rel), dmax = std::max(dmax, rel);
      top = std::max(top, phi), bottom = std::min(bottom, phi);
    }
  }
  AngularBox a;
  a.azimuth = WrapSymmetric(az + 0.5 * (dmin + dmax), 2 * kPi);
  a.half_width = 0.5 * (dmax - dmin);
  a.elevation_top = top;
  a.elevation_bottom = bottom;
  a.score = b.score;
  return a;
}

std::vector<AngularBox> DetectInEquirectViews(BoxDetector& detector, const cv::Mat& equirect,
                                              const EquirectViewsOptions& options) {
  const EquirectCamera cam(equirect.cols, equirect.rows);
  std::vector<AngularBox> all;
  const double fov = options.half_fov_deg * kPi / 180.0;
  for (int v = 0; v < options.views; ++v) {
    const double az = WrapSymmetric(2 * kPi * v / options.views, 2 * kPi);
    const GnomonicCrop view(cam, az, options.elevation_deg * kPi / 180.0, fov, options.view_size);
    const cv::Mat img = view.Render(equirect);
    for (const PixelBox& b : detector.Detect(img)) {
      auto a = AngularBoxInView(view, b);
      if (!a) continue;
      a->source = detector.name();
      all.push_back(*a);
    }
  }
  return SuppressOverlaps(std::move(all), options.merge_iou);
}

}  // namespace panopose
