// The built-in top-down person detector: for each proposal, a crop centred on it
// (a gnomonic view on equirect images, an affine square on perspective ones), the
// BlazePose landmark model, optionally a second pass on the crop MediaPipe would
// track with (from the model's own body-centre and scale points), then the 33
// landmarks as the 18 joints and the segmentation as a mask, both mapped back to
// source pixels. Duplicate people (one person found from two proposals) are
// suppressed.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/data/detections.h"
#include "engine/detect/blazepose.h"
#include "engine/detect/crop_view.h"
#include "engine/detect/dnn_models.h"
#include "engine/detect/proposals.h"

namespace panopose {

struct PersonDetectorOptions {
  double crop_scale = 1.25;     // crop side = crop_scale x the proposal's larger side
  int refine_passes = 1;        // extra passes on the landmark-derived crop
  double min_pose_score = 0.5;  // BlazePose's person-presence probability
  double mask_threshold = 0.5;
  double duplicate_distance = 0.15;  // mean joint distance / person size below: same person
  double max_half_fov_deg = 70.0;    // gnomonic crops wider than this are clamped
  BlazePoseToCocoOptions joints;
};

struct DetectedPerson {
  Pose2D pose;        // source pixels
  WrappedMask mask;   // source pixels (may be empty)
  double score = 0.0;
  std::string source;  // the proposal's
};

// Per-stage wall time, accumulated (milliseconds).
struct DetectTimings {
  double crop_ms = 0, landmark_ms = 0, map_back_ms = 0;
  int crops = 0;
};

class PersonDetector {
 public:
  PersonDetector(const std::filesystem::path& landmark_model, const PersonDetectorOptions& options);

  std::vector<DetectedPerson> DetectEquirect(const cv::Mat& image, const std::vector<AngularBox>& proposals,
                                             DetectTimings* timings = nullptr);
  std::vector<DetectedPerson> DetectPerspective(const cv::Mat& image, const std::vector<PixelBox>& proposals,
                                                DetectTimings* timings = nullptr);
  // One crop (the caller built it); no refinement. Joints in source pixels.
  std::optional<DetectedPerson> DetectInCrop(const cv::Mat& image, const CropView& crop, DetectTimings* timings);

 private:
  // Renders `crop`, runs the landmark model, adds the times to `timings`.
  BlazePoseResult RunLandmarks(const cv::Mat& image, const CropView& crop, DetectTimings* timings);
  std::optional<DetectedPerson> Finish(const BlazePoseResult& r, const CropView& crop, DetectTimings* timings);
  std::vector<DetectedPerson> RemoveDuplicates(std::vector<DetectedPerson> people, double wrap_width) const;
  BlazePoseLandmarker landmarker_;
  PersonDetectorOptions options_;
};

// Duplicates (mean distance of the shared joints, at least 4, below
// `duplicate_distance` x the kept person's size) removed; the best person is kept:
// the highest score, or with `prefer_more_joints` the most joints, then the score.
// `wrap_width` > 0: x wraps (equirect).
std::vector<DetectedPerson> RemoveDuplicatePeople(std::vector<DetectedPerson> people, double duplicate_distance,
                                                  double wrap_width, bool prefer_more_joints = false);

// Any crop pose model (OpenPose, ONNX heatmaps) on gnomonic crops of an equirect
// image: people mapped back to equirect pixels (source = `sources[i]` of their
// crop), those with a score below `min_score` dropped, duplicates removed (people
// seen in two overlapping crops).
std::vector<DetectedPerson> DetectWithCropModel(CropPoseModel& model, const cv::Mat& image,
                                                const std::vector<GnomonicCrop>& crops,
                                                const std::vector<std::string>& sources, double min_score,
                                                double duplicate_distance, DetectTimings* timings = nullptr);

// The gnomonic crop that frames an angular box (centre bearing; half-FOV so that
// the box's larger side times `scale` fills the crop).
GnomonicCrop CropForAngularBox(const EquirectCamera& camera, const AngularBox& box, double scale,
                               double max_half_fov, int size);

// The frame's detections as the later stages take them: one segment per person
// with a mask (its pose attached), people without a mask as loose poses.
FrameDetections ToFrameDetections(const std::vector<DetectedPerson>& people);

}  // namespace panopose
