// User-supplied networks run through cv::dnn on square crops (gnomonic views of the
// equirect frame, so the seam and the equirect distortion are gone):
//
//  - OpenPoseNet: the OpenPose COCO model (pose_deploy_linevec.prototxt +
//    pose_iter_440000.caffemodel, the paper's detector), or any Caffe/ONNX model with
//    its output layout: one blob N x 57 x H x W, channels 0..18 the heatmaps (18
//    COCO-18 joints + background), 19..56 the PAFs (engine/detect/openpose_decoder.h).
//    Bottom-up: several people per crop.
//  - HeatmapPoseNet: a top-down ONNX keypoint model whose first output is
//    N x K x H x W heatmaps, K = 17 (COCO order: nose, left/right eye, left/right ear,
//    shoulders, elbows, wrists, hips, knees, ankles, left before right) or K = 18
//    (COCO-18, OpenPose's order); one person per crop, each joint at its channel's
//    maximum (confidence = the maximum; below `min_confidence`: missing).
//  - OnnxBoxDetector: an ONNX person detector whose first output holds rows
//    (x1, y1, x2, y2, score[, class]) in network-input pixels (any shape whose last
//    dimension is 5 or 6); rows with class != person_class or score < min_score are
//    dropped.
// Inputs: blob = (pixel - mean) * scale, resized to input_size x input_size, RGB
// when swap_rb (OpenPose: BGR, (x - 128) / 256). Output maps are taken to span the
// crop (cell (i + 0.5) * crop / map - 0.5 in crop pixels).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "engine/data/pose2d.h"
#include "engine/detect/openpose_decoder.h"
#include "engine/detect/proposals.h"

namespace panopose {

struct DnnInput {
  int size = 368;
  double scale = 1.0 / 256.0;
  double mean = 128.0;
  bool swap_rb = false;
};

// A pose model on square crops; people in crop pixels.
class CropPoseModel {
 public:
  virtual ~CropPoseModel() = default;
  virtual int input_size() const = 0;
  virtual bool bottom_up() const = 0;  // may find several people per crop
  virtual std::vector<Pose2D> Run(const cv::Mat& crop) = 0;  // BGR CV_8UC3
};

// A blob's shape for messages, e.g. "1 x 57 x 46 x 46" ("empty" when it has none).
std::string ShapeOf(const cv::Mat& m);

// The hint of a missing OpenPose file: where to get it and what to set.
std::string OpenPoseModelHint();

struct OpenPoseNetOptions {
  std::filesystem::path prototxt, caffemodel;  // Caffe; or
  std::filesystem::path onnx;                  // an ONNX model with the same output
  DnnInput input;                              // OpenPose's defaults
  OpenPoseDecodeOptions decode;
};

class OpenPoseNet final : public CropPoseModel {
 public:
  // Throws Error with OpenPoseModelHint() when a file is missing, naming the file
  // when OpenCV cannot read it.
  explicit OpenPoseNet(const OpenPoseNetOptions& options);
  int input_size() const override { return options_.input.size; }
  bool bottom_up() const override { return true; }
  std::vector<Pose2D> Run(const cv::Mat& crop) override;
  // The raw maps of the last Run, resized to the crop (for drawing and tests).
  const std::vector<cv::Mat1f>& heatmaps() const { return heatmaps_; }
  const std::vector<cv::Mat1f>& pafs() const { return pafs_; }

 private:
  OpenPoseNetOptions options_;
  std::string name_;  // the model file(s), for messages
  cv::dnn::Net net_;
  std::vector<cv::Mat1f> heatmaps_, pafs_;
};

struct HeatmapPoseOptions {
  std::filesystem::path onnx;
  DnnInput input{256, 1.0 / 255.0, 0.0, true};
  double min_confidence = 0.1;
};

class HeatmapPoseNet final : public CropPoseModel {
 public:
  explicit HeatmapPoseNet(const HeatmapPoseOptions& options);
  int input_size() const override { return options_.input.size; }
  bool bottom_up() const override { return false; }
  // One person (score = mean confidence of the present joints), or none when fewer
  // than 4 joints are present.
  std::vector<Pose2D> Run(const cv::Mat& crop) override;

 private:
  HeatmapPoseOptions options_;
  cv::dnn::Net net_;
};

struct OnnxBoxDetectorOptions {
  std::filesystem::path onnx;
  DnnInput input{320, 1.0 / 255.0, 0.0, true};
  int person_class = 0;
  double min_score = 0.5;
  double nms_iou = 0.45;
};

class OnnxBoxDetector final : public BoxDetector {
 public:
  explicit OnnxBoxDetector(const OnnxBoxDetectorOptions& options);
  std::vector<PixelBox> Detect(const cv::Mat& image) override;
  const char* name() const override { return "onnx"; }

 private:
  OnnxBoxDetectorOptions options_;
  cv::dnn::Net net_;
};

}  // namespace panopose
