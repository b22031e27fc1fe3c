#include "engine/detect/blazepose.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/detect/model_files.h"

namespace panopose {
namespace {

double Sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

}  // namespace

// BlazePose: 0 nose, 2 left eye, 5 right eye, 7 left ear, 8 right ear, 11/12 left/
// right shoulder, 13/14 elbows, 15/16 wrists, 23/24 hips, 25/26 knees, 27/28 ankles.
const std::array<int, kNumJoints> kCoco18FromBlazePose = {0,  -1, 12, 14, 16, 11, 13, 15, 24,
                                                          26, 28, 23, 25, 27, 5,  2,  8,  7};

Pose2D BlazePoseToCoco18(const BlazePoseResult& r, const BlazePoseToCocoOptions& options) {
  Pose2D p;
  p.score = r.pose_score;
  auto joint = [&](int k) {
    Keypoint2D out;
    const BlazePoseLandmark& l = r.landmarks[k];
    if (l.presence <= options.min_presence || l.visibility <= options.min_visibility) return out;
    out.px = l.px;
    out.confidence = std::max(l.visibility, 1e-3);
    return out;
  };
  for (int j = 0; j < kNumJoints; ++j)
    if (kCoco18FromBlazePose[j] >= 0) p.joints[j] = joint(kCoco18FromBlazePose[j]);
  const Keypoint2D& rs = p.joints[kRShoulder];
  const Keypoint2D& ls = p.joints[kLShoulder];
  if (rs.present() && ls.present()) {
    p.joints[kNeck].px = 0.5 * (rs.px + ls.px);
    p.joints[kNeck].confidence = std::min(rs.confidence, ls.confidence);
  }
  return p;
}

BlazePoseLandmarker::BlazePoseLandmarker(const std::filesystem::path& onnx_file) {
  RequireModelFile(onnx_file, "BlazePose landmark", FetchModelsHint());
  try {
    net_ = cv::dnn::readNetFromONNX(onnx_file.string());
  } catch (const cv::Exception& e) {
    throw Error(onnx_file.string() + ": OpenCV cannot read this ONNX model (" + e.msg +
                "). Re-run scripts/fetch_models.sh to convert it again.");
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  outputs_ = {"Identity", "Identity_1", "Identity_2"};
}

BlazePoseResult BlazePoseLandmarker::Run(const cv::Mat& crop) {
  if (crop.type() != CV_8UC3 || crop.rows != kBlazePoseInput || crop.cols != kBlazePoseInput)
    throw Error("BlazePoseLandmarker::Run: expected a 256x256 BGR crop");
  const cv::Mat blob = cv::dnn::blobFromImage(crop, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false);
  net_.setInput(blob);
  std::vector<cv::Mat> outs;
  net_.forward(outs, outputs_);
  BlazePoseResult r;
  const float* lm = outs[0].ptr<float>();
  // Landmark coordinates are in input pixels with the image's top-left corner at 0
  // (edges, not centres): shift by half a pixel to our centre convention.
  for (int i = 0; i < kBlazePoseLandmarks; ++i) {
    r.landmarks[i].px = {lm[5 * i] - 0.5, lm[5 * i + 1] - 0.5};
    r.landmarks[i].visibility = Sigmoid(lm[5 * i + 3]);
    r.landmarks[i].presence = Sigmoid(lm[5 * i + 4]);
  }
  r.body_centre = {lm[5 * 33] - 0.5, lm[5 * 33 + 1] - 0.5};
  r.body_scale_point = {lm[5 * 34] - 0.5, lm[5 * 34 + 1] - 0.5};
  r.pose_score = outs[1].ptr<float>()[0];
  const cv::Mat seg(kBlazePoseInput, kBlazePoseInput, CV_32F, outs[2].ptr<float>());
  cv::Mat1f prob;
  cv::exp(-seg, prob);
  prob = 1.0 / (1.0 + prob);
  r.segmentation = prob;
  return r;
}

}  // namespace panopose
