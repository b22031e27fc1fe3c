#include "engine/detect/mask_rcnn.h"

#include <algorithm>
#include <cmath>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/detect/crop_view.h"
#include "engine/detect/model_files.h"

namespace panopose {
namespace {

// Bilinear sample of an h x w plane at (u, v) (cell centres at integers), clamped
// to the border.
float SampleClamped(const float* plane, int h, int w, double u, double v) {
  u = std::clamp(u, 0.0, static_cast<double>(w - 1));
  v = std::clamp(v, 0.0, static_cast<double>(h - 1));
  const int u0 = std::min(static_cast<int>(u), w - 1), v0 = std::min(static_cast<int>(v), h - 1);
  const int u1 = std::min(u0 + 1, w - 1), v1 = std::min(v0 + 1, h - 1);
  const double fu = u - u0, fv = v - v0;
  const double top = plane[v0 * w + u0] * (1 - fu) + plane[v0 * w + u1] * fu;
  const double bottom = plane[v1 * w + u0] * (1 - fu) + plane[v1 * w + u1] * fu;
  return static_cast<float>(top * (1 - fv) + bottom * fv);
}

}  // namespace

std::string MaskRcnnModelHint() {
  return "Mask R-CNN is not distributed with panopose: get a TensorFlow object-detection-zoo Mask R-CNN "
         "(e.g. mask_rcnn_inception_v2_coco_2018_01_28: frozen_inference_graph.pb), write its text graph "
         "with OpenCV's samples/dnn/tf_text_graph_mask_rcnn.py, copy both into the project (e.g. "
         "<project dir>/models/), and set settings.detect.maskrcnn_graph and settings.detect.maskrcnn_pbtxt "
         "to their paths relative to the project file, with \"maskrcnn\" in settings.detect.proposers.";
}

MaskRcnnDetector::MaskRcnnDetector(const MaskRcnnOptions& options) : options_(options) {
  RequireModelFile(options.graph, "Mask R-CNN graph", MaskRcnnModelHint());
  if (!options.pbtxt.empty()) RequireModelFile(options.pbtxt, "Mask R-CNN text graph", MaskRcnnModelHint());
  file_ = options.graph.string() + (options.pbtxt.empty() ? "" : " / " + options.pbtxt.string());
  try {
    net_ = cv::dnn::readNetFromTensorflow(options.graph.string(), options.pbtxt.string());
  } catch (const cv::Exception& e) {
    throw Error(file_ + ": OpenCV cannot read this TensorFlow graph (" + e.msg + ")");
  }
  if (net_.empty()) throw Error(file_ + ": OpenCV read no layers from this TensorFlow graph");
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

std::vector<PixelBox> MaskRcnnDetector::Detect(const cv::Mat& image) {
  std::vector<PixelBox> boxes;
  for (const MaskedBox& m : DetectWithMasks(image)) boxes.push_back(m.box);
  return boxes;
}

std::vector<MaskedBox> MaskRcnnDetector::DetectWithMasks(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC3) throw Error("Mask R-CNN: expected a BGR image (CV_8UC3)");
  const DnnInput& in = options_.input;
  net_.setInput(cv::dnn::blobFromImage(image, in.scale, cv::Size(in.size, in.size),
                                       cv::Scalar(in.mean, in.mean, in.mean), in.swap_rb, false));
  std::vector<cv::Mat> outs;
  try {
    net_.forward(outs, std::vector<cv::String>{"detection_out_final", "detection_masks"});
  } catch (const cv::Exception& e) {
    throw Error(file_ + ": the network failed; a Mask R-CNN graph must have the outputs detection_out_final and "
                "detection_masks (" + e.msg + ")");
  }
  const cv::Mat& det = outs[0];
  const cv::Mat& masks = outs[1];
  if (det.depth() != CV_32F || det.total() % 7 != 0)
    throw Error(file_ + ": detection_out_final is " + ShapeOf(det) +
                "; expected rows of 7 (image id, class, score, left, top, right, bottom)");
  const size_t rows = det.total() / 7;
  if (rows > 0 && (masks.depth() != CV_32F || masks.dims != 4 || static_cast<size_t>(masks.size[0]) < rows))
    throw Error(file_ + ": detection_masks is " + ShapeOf(masks) + "; expected " + std::to_string(rows) +
                " x classes x h x w for " + std::to_string(rows) + " detections");
  const int classes = rows > 0 ? masks.size[1] : 0, mh = rows > 0 ? masks.size[2] : 0,
            mw = rows > 0 ? masks.size[3] : 0;
  const float* p = det.ptr<float>();
  std::vector<MaskedBox> found;
  for (size_t r = 0; r < rows; ++r, p += 7) {
    const int cls = static_cast<int>(std::lround(p[1]));
    if (cls != options_.person_class || !(p[2] >= options_.min_score)) continue;
    if (cls < 0 || cls >= classes)
      throw Error(file_ + ": detection " + std::to_string(r) + " has class " + std::to_string(cls) +
                  " but detection_masks has " + std::to_string(classes) + " class planes");
    const double x1 = std::clamp<double>(p[3], 0, 1) * image.cols, y1 = std::clamp<double>(p[4], 0, 1) * image.rows;
    const double x2 = std::clamp<double>(p[5], 0, 1) * image.cols, y2 = std::clamp<double>(p[6], 0, 1) * image.rows;
    if (!(x2 - x1 >= 1 && y2 - y1 >= 1)) continue;
    MaskedBox m;
    m.box = {x1, y1, x2 - x1, y2 - y1, p[2]};
    m.mask = cv::Mat1f(image.rows, image.cols, 0.f);
    // The plane covers the box: cell (u, v) is centred at x1 + (u + 0.5) (x2 - x1) / w.
    const float* plane = masks.ptr<float>(static_cast<int>(r), cls);
    const int px0 = static_cast<int>(std::floor(x1)), px1 = std::min(image.cols, static_cast<int>(std::ceil(x2)));
    const int py0 = static_cast<int>(std::floor(y1)), py1 = std::min(image.rows, static_cast<int>(std::ceil(y2)));
    for (int y = py0; y < py1; ++y) {
      const double cy = y + 0.5;
      if (cy < y1 || cy > y2) continue;
      const double v = (cy - y1) / (y2 - y1) * mh - 0.5;
      for (int x = px0; x < px1; ++x) {
        const double cx = x + 0.5;
        if (cx < x1 || cx > x2) continue;
        m.mask(y, x) = SampleClamped(plane, mh, mw, (cx - x1) / (x2 - x1) * mw - 0.5, v);
      }
    }
    found.push_back(std::move(m));
  }
  // Greedy suppression of overlapping boxes (the zoo's graphs do their own NMS; other
  // graphs may not).
  std::stable_sort(found.begin(), found.end(), [](const MaskedBox& a, const MaskedBox& b) {
    return a.box.score > b.box.score;
  });
  std::vector<MaskedBox> kept;
  for (auto& m : found) {
    bool overlaps = false;
    for (const auto& k : kept) overlaps = overlaps || PixelIou(m.box, k.box) > options_.nms_iou;
    if (!overlaps) kept.push_back(std::move(m));
  }
  return kept;
}

std::vector<EquirectMaskedBox> DetectMasksInEquirectViews(MaskRcnnDetector& detector, const cv::Mat& equirect,
                                                          const EquirectViewsOptions& options) {
  const EquirectCamera cam(equirect.cols, equirect.rows);
  std::vector<EquirectMaskedBox> all;
  const double fov = DegToRad(options.half_fov_deg);
  for (int v = 0; v < options.views; ++v) {
    const double az = WrapSymmetric(2 * kPi * v / options.views, 2 * kPi);
    const GnomonicCrop view(cam, az, DegToRad(options.elevation_deg), fov, options.view_size);
    const cv::Mat img = view.Render(equirect);
    for (const MaskedBox& m : detector.DetectWithMasks(img)) {
      auto a = AngularBoxInView(view, m.box);
      if (!a) continue;
      a->source = detector.name();
      EquirectMaskedBox e;
      e.box = *a;
      e.mask = view.MaskToSource(m.mask, detector.options().mask_threshold);
      if (e.mask.empty() || e.mask.Area() == 0) continue;
      all.push_back(std::move(e));
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const EquirectMaskedBox& a, const EquirectMaskedBox& b) { return a.box.score > b.box.score; });
  std::vector<EquirectMaskedBox> kept;
  for (auto& e : all) {
    bool dup = false;
    for (const auto& k : kept) dup = dup || AngularIou(e.box, k.box) >= options.merge_iou;
    if (!dup) kept.push_back(std::move(e));
  }
  return kept;
}

}  // namespace panopose
