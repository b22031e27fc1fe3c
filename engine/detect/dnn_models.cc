#include "engine/detect/dnn_models.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/detect/model_files.h"
#include "engine/io/import_keypoints.h"

namespace panopose {
namespace {

cv::Mat Blob(const cv::Mat& image, const DnnInput& in) {
  if (image.empty() || image.type() != CV_8UC3) throw Error("pose model: expected a BGR crop (CV_8UC3)");
  return cv::dnn::blobFromImage(image, in.scale, cv::Size(in.size, in.size), cv::Scalar(in.mean, in.mean, in.mean),
                                in.swap_rb, false);
}

cv::dnn::Net ReadOnnx(const std::filesystem::path& file, const std::string& what, const std::string& how) {
  RequireModelFile(file, what, how);
  try {
    cv::dnn::Net net = cv::dnn::readNetFromONNX(file.string());
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    return net;
  } catch (const cv::Exception& e) {
    throw Error(file.string() + ": OpenCV cannot read this ONNX model (" + e.msg + ")");
  }
}

// Channel c of a 4D blob (batch 0) as a map.
cv::Mat1f Plane(const cv::Mat& blob, int c) {
  return cv::Mat1f(blob.size[2], blob.size[3], const_cast<float*>(blob.ptr<float>(0, c)));
}

}  // namespace

std::string ShapeOf(const cv::Mat& m) {
  std::string s;
  for (int i = 0; i < m.dims; ++i) s += (i ? " x " : "") + std::to_string(m.size[i]);
  return s.empty() ? "empty" : s;
}

std::string OpenPoseModelHint() {
  return "The OpenPose COCO model is not distributed with panopose: get pose_deploy_linevec.prototxt and "
         "pose_iter_440000.caffemodel with the OpenPose project's models/getModels.sh (they land in "
         "models/pose/coco/), copy them into the project (e.g. <project dir>/models/), and set "
         "settings.detect.openpose_prototxt and settings.detect.openpose_caffemodel to their paths relative "
         "to the project file (or pass --openpose-prototxt/--openpose-caffemodel).";
}

OpenPoseNet::OpenPoseNet(const OpenPoseNetOptions& options) : options_(options) {
  if (options.onnx.empty()) {
    RequireModelFile(options.prototxt, "OpenPose COCO prototxt", OpenPoseModelHint());
    RequireModelFile(options.caffemodel, "OpenPose COCO caffemodel", OpenPoseModelHint());
    name_ = options.prototxt.string() + " / " + options.caffemodel.string();
    try {
      net_ = cv::dnn::readNetFromCaffe(options.prototxt.string(), options.caffemodel.string());
    } catch (const cv::Exception& e) {
      throw Error(name_ + ": OpenCV cannot read this Caffe model (" + e.msg + ")");
    }
    if (net_.empty()) throw Error(name_ + ": OpenCV read an empty Caffe network");
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  } else {
    name_ = options.onnx.string();
    net_ = ReadOnnx(options.onnx, "OpenPose-layout ONNX", "Set settings.detect.onnx_pose_model to an existing file.");
  }
}

std::vector<Pose2D> OpenPoseNet::Run(const cv::Mat& crop) {
  net_.setInput(Blob(crop, options_.input));
  cv::Mat out;
  try {
    out = net_.forward();
  } catch (const cv::Exception& e) {
    throw Error(name_ + ": the network failed on a " + std::to_string(options_.input.size) + "x" +
                std::to_string(options_.input.size) + " input (" + e.msg + ")");
  }
  if (out.dims != 4 || out.size[0] < 1 || out.size[1] != kOpenPoseChannels || out.size[2] < 2 || out.size[3] < 2)
    throw Error(name_ + ": output is " + ShapeOf(out) +
                "; the OpenPose COCO layout is N x 57 x H x W (19 heatmaps + 38 PAFs)");
  // OpenPose decodes at the input resolution: maps upsampled (bicubic) to the crop.
  const cv::Size size(crop.cols, crop.rows);
  heatmaps_.assign(kOpenPoseHeatmaps, cv::Mat1f());
  pafs_.assign(kOpenPosePafs, cv::Mat1f());
  for (int c = 0; c < kOpenPoseChannels; ++c) {
    cv::Mat1f& dst = c < kOpenPoseHeatmaps ? heatmaps_[c] : pafs_[c - kOpenPoseHeatmaps];
    cv::resize(Plane(out, c), dst, size, 0, 0, cv::INTER_CUBIC);
  }
  OpenPoseDecodeOptions d = options_.decode;
  if (d.prior_height <= 0) d.prior_height = size.height;
  return DecodeOpenPose(heatmaps_, pafs_, d);
}

HeatmapPoseNet::HeatmapPoseNet(const HeatmapPoseOptions& options)
    : options_(options),
      net_(ReadOnnx(options.onnx, "ONNX keypoint", "Set settings.detect.onnx_pose_model to an existing file.")) {}

std::vector<Pose2D> HeatmapPoseNet::Run(const cv::Mat& crop) {
  net_.setInput(Blob(crop, options_.input));
  cv::Mat out;
  try {
    out = net_.forward();
  } catch (const cv::Exception& e) {
    throw Error(options_.onnx.string() + ": the network failed (" + e.msg + ")");
  }
  if (out.dims != 4 || out.size[0] < 1 || (out.size[1] != 17 && out.size[1] != 18))
    throw Error(options_.onnx.string() + ": output is " + ShapeOf(out) +
                "; a keypoint model must give N x 17 x H x W (COCO order) or N x 18 x H x W (COCO-18) heatmaps");
  const int k = out.size[1];
  const double sx = static_cast<double>(crop.cols) / out.size[3], sy = static_cast<double>(crop.rows) / out.size[2];
  Pose2D p;
  for (int c = 0; c < k; ++c) {
    const int j = k == 18 ? c : -1;
    int joint = j;
    if (k == 17)
      for (int q = 0; q < kNumJoints; ++q)
        if (kCoco18FromCoco17[q] == c) joint = q;
    const cv::Mat1f h = Plane(out, c);
    double mx;
    cv::Point at;
    cv::minMaxLoc(h, nullptr, &mx, nullptr, &at);
    if (!(mx > options_.min_confidence)) continue;
    // Sub-pixel: parabola through the neighbours on each axis.
    auto offset = [](double l, double m, double r) {
      const double den = l - 2 * m + r;
      return den < 0 ? std::clamp(0.5 * (l - r) / den, -0.5, 0.5) : 0.0;
    };
    const double ox = at.x > 0 && at.x + 1 < h.cols ? offset(h(at.y, at.x - 1), mx, h(at.y, at.x + 1)) : 0.0;
    const double oy = at.y > 0 && at.y + 1 < h.rows ? offset(h(at.y - 1, at.x), mx, h(at.y + 1, at.x)) : 0.0;
    p.joints[joint].px = {(at.x + ox + 0.5) * sx - 0.5, (at.y + oy + 0.5) * sy - 0.5};
    p.joints[joint].confidence = std::min(mx, 1.0);
  }
  if (k == 17 && p.joints[kRShoulder].present() && p.joints[kLShoulder].present()) {
    p.joints[kNeck].px = 0.5 * (p.joints[kRShoulder].px + p.joints[kLShoulder].px);
    p.joints[kNeck].confidence = std::min(p.joints[kRShoulder].confidence, p.joints[kLShoulder].confidence);
  }
  double sum = 0;
  int n = 0;
  for (const auto& j : p.joints)
    if (j.present()) sum += j.confidence, ++n;
  if (n < 4) return {};
  p.score = sum / n;
  return {p};
}

OnnxBoxDetector::OnnxBoxDetector(const OnnxBoxDetectorOptions& options)
    : options_(options),
      net_(ReadOnnx(options.onnx, "ONNX person detector", "Set settings.detect.onnx_detector to an existing file.")) {}

std::vector<PixelBox> OnnxBoxDetector::Detect(const cv::Mat& image) {
  net_.setInput(Blob(image, options_.input));
  cv::Mat out;
  try {
    out = net_.forward();
  } catch (const cv::Exception& e) {
    throw Error(options_.onnx.string() + ": the network failed (" + e.msg + ")");
  }
  const int cols = out.dims >= 1 ? out.size[out.dims - 1] : 0;
  if (out.dims < 2 || (cols != 5 && cols != 6) || out.depth() != CV_32F)
    throw Error(options_.onnx.string() + ": output is " + ShapeOf(out) +
                "; a person detector must give rows of (x1, y1, x2, y2, score[, class]) (last dimension 5 or 6)");
  const size_t rows = out.total() / cols;
  const float* p = out.ptr<float>();
  const double sx = static_cast<double>(image.cols) / options_.input.size;
  const double sy = static_cast<double>(image.rows) / options_.input.size;
  std::vector<PixelBox> boxes;
  for (size_t r = 0; r < rows; ++r, p += cols) {
    if (cols == 6 && std::lround(p[5]) != options_.person_class) continue;
    if (!(p[4] >= options_.min_score)) continue;
    PixelBox b;
    b.x = p[0] * sx;
    b.y = p[1] * sy;
    b.w = (p[2] - p[0]) * sx;
    b.h = (p[3] - p[1]) * sy;
    b.score = p[4];
    if (!(b.w > 0 && b.h > 0)) continue;
    boxes.push_back(b);
  }
  return SuppressOverlaps(std::move(boxes), options_.nms_iou);
}

}  // namespace panopose
