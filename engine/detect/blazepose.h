// The MediaPipe BlazePose landmark model (pose_landmark_{lite,full,heavy}, from the
// npm package @mediapipe/pose@0.5.1675469404, Apache-2.0), converted to ONNX by
// tools/models/tflite_to_onnx.py and run in OpenCV's cv::dnn.
//
// Input: a 256x256 crop with the person centred and upright, RGB scaled to [0, 1]
// (we pass BGR crops; the blob swaps channels). Outputs used: 33 landmarks (x, y in
// crop pixels, z, visibility and presence logits), the pose-presence score, and a
// 256x256 person-segmentation logit map.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "engine/data/pose2d.h"

namespace panopose {

constexpr int kBlazePoseLandmarks = 33;
constexpr int kBlazePoseInput = 256;

struct BlazePoseLandmark {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // crop pixels, centres at integers
  double visibility = 0.0;  // probability (sigmoid of the logit)
  double presence = 0.0;    // probability the landmark lies inside the crop
};

struct BlazePoseResult {
  std::array<BlazePoseLandmark, kBlazePoseLandmarks> landmarks;
  // The two auxiliary points MediaPipe tracks with: the body centre (hip midpoint)
  // and a point whose distance to it is half the body's size (crop pixels).
  Eigen::Vector2d body_centre = Eigen::Vector2d::Zero(), body_scale_point = Eigen::Vector2d::Zero();
  double pose_score = 0.0;  // probability that the crop holds a person
  cv::Mat1f segmentation;   // 256x256 person probability
};

// For each COCO-18 joint, the BlazePose landmark (-1: the neck, from the shoulders).
extern const std::array<int, kNumJoints> kCoco18FromBlazePose;

struct BlazePoseToCocoOptions {
  double min_visibility = 0.0;  // confidence = visibility; at or below: missing
  double min_presence = 0.3;    // landmarks predicted outside the crop are missing
};
// The 18 joints in crop pixels (confidence = visibility); score = pose_score.
Pose2D BlazePoseToCoco18(const BlazePoseResult& r, const BlazePoseToCocoOptions& options);

class BlazePoseLandmarker {
 public:
  // Throws Error with FetchModelsHint() when the file is missing, or naming the
  // file when OpenCV cannot read it.
  explicit BlazePoseLandmarker(const std::filesystem::path& onnx_file);
  // `crop`: 256x256 BGR (CV_8UC3).
  BlazePoseResult Run(const cv::Mat& crop);

 private:
  cv::dnn::Net net_;
  std::vector<std::string> outputs_;
};

}  // namespace panopose
