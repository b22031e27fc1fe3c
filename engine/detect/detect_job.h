// The `panopose detect` job: the built-in detector over a project's videos.
//
// Per camera and frame: proposals (background model of the static camera and/or a
// Darknet person detector on gnomonic views), BlazePose on a gnomonic crop per
// proposal, joints and masks mapped back to equirect pixels. Output, per camera,
// in the standard formats the importers read:
//   <out>/<camera>/openpose/<camera>_<12-digit frame>_keypoints.json  (COCO-18, v1.3)
//   <out>/<camera>/masks/<camera>_<12-digit frame>.png                (16-bit instance ids)
// Person i of a frame's JSON is instance id i + 1 of its PNG (people with a mask come
// first). Each frame's two files are written atomically, PNG last, so a frame whose
// PNG exists is done: a rerun resumes after the last finished frame.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/detect/background_proposer.h"
#include "engine/detect/dnn_models.h"
#include "engine/detect/mask_rcnn.h"
#include "engine/detect/model_files.h"
#include "engine/detect/person_detector.h"
#include "engine/detect/proposals.h"
#include "engine/session/project.h"
#include "engine/session/settings.h"

namespace panopose {

enum class PoseModelKind { kBlazePose, kOpenPose, kOnnxHeatmaps };

struct FrameDetectorOptions {
  PoseModelKind pose_model = PoseModelKind::kBlazePose;
  BlazePoseVariant variant = BlazePoseVariant::kFull;
  std::filesystem::path landmark_model;  // empty: the converted model in the cache
  bool use_background = true;
  int background_samples = 25;
  BackgroundProposerOptions background;
  std::optional<DarknetOptions> darknet;  // a user-supplied person detector
  std::optional<OnnxBoxDetectorOptions> onnx_detector;  // another one (ONNX boxes)
  // Mask R-CNN (the paper's segmenter): its boxes are proposals and its masks become
  // the people's segments (AttachMasks); it runs with OpenPose on views too, where it
  // gives the segments that OpenPose lacks.
  std::optional<MaskRcnnOptions> maskrcnn;
  // kOpenPose: the OpenPose COCO model (Caffe or ONNX); on `views` (tiles around the
  // horizon, no proposals needed) or on one gnomonic crop per proposal.
  OpenPoseNetOptions openpose;
  bool openpose_on_views = true;
  // kOnnxHeatmaps: a top-down ONNX keypoint model, one crop per proposal.
  HeatmapPoseOptions heatmap_pose;
  EquirectViewsOptions views;
  PersonDetectorOptions person;
  double proposal_merge_iou = 0.3;
};

struct StageTimings {
  double decode_ms = 0, background_ms = 0, darknet_ms = 0, crop_ms = 0, landmark_ms = 0, map_back_ms = 0,
         write_ms = 0;
  int frames = 0, crops = 0, people = 0;
};

// Proposals + landmarks for one equirect frame.
class EquirectFrameDetector {
 public:
  // `background_samples`: frames spread through the clip (empty: no background model).
  EquirectFrameDetector(const FrameDetectorOptions& options, const std::vector<cv::Mat>& background_samples);
  std::vector<DetectedPerson> Detect(const cv::Mat& frame, StageTimings* timings = nullptr,
                                     std::vector<AngularBox>* proposals = nullptr);

 private:
  FrameDetectorOptions options_;
  std::optional<PersonDetector> person_;  // BlazePose
  std::unique_ptr<CropPoseModel> model_;  // the other pose models
  std::optional<BackgroundProposer> background_;
  std::optional<DarknetPersonDetector> darknet_;
  std::optional<OnnxBoxDetector> onnx_detector_;
  std::optional<MaskRcnnDetector> maskrcnn_;
};

// Gives people the Mask R-CNN masks (the paper's segments): each mask, highest score
// first, goes to the person without one yet who has the most present joints inside
// it (at least 3 and at least half of that person's joints; x wraps at `width`),
// replacing the pose model's own mask; a mask no person takes becomes a person of its
// own with no joints (a segment for the tracker).
void AttachMasks(std::vector<DetectedPerson>* people, const std::vector<EquirectMaskedBox>& masks);

// The detector configured by a project's settings.detect. `resolve` turns a stored
// model path into a file (relative paths: against the project's directory); `where`
// names the settings in messages (the project file). Throws Error when a chosen
// model has no file set, saying what to set and where to get it.
FrameDetectorOptions DetectorOptionsFromSettings(
    const DetectSettings& settings, const std::function<std::filesystem::path(const std::filesystem::path&)>& resolve,
    const std::string& where);
// Throws Error (naming the file and how to get it) when a model file is missing.
void RequireDetectorModels(const FrameDetectorOptions& options);

struct DetectJobOptions {
  FrameDetectorOptions detector;
  std::filesystem::path output_dir;  // empty: <project dir>/detections
  int first_frame = 0, end_frame = -1;  // project frames [first, end); -1: to the end
  int step = 1;
  bool resume = true;          // skip frames already written
  bool update_project = true;  // add the written sources to the project and save it
  std::vector<std::string> cameras;  // empty: every camera with a video
};

struct DetectProgress {
  std::string camera;
  int frame = 0, done = 0, total = 0, people = 0;
  bool skipped = false;  // already on disk (resume)
};

struct DetectJobSummary {
  int frames_written = 0, frames_skipped = 0;
  StageTimings timings;
  std::vector<DetectionSource> sources;
  std::vector<std::string> skipped_cameras;  // not equirect (e.g. the evaluation camera)
};

// Throws Error with a message naming what is missing (video, model files).
DetectJobSummary RunDetectJob(Project* project, const DetectJobOptions& options,
                              const std::function<void(const DetectProgress&)>& progress);

// Draws people (mask tint, skeleton, proposals) onto a frame, for contact sheets.
void DrawDetections(cv::Mat* image, const std::vector<DetectedPerson>& people,
                    const std::vector<AngularBox>& proposals);

}  // namespace panopose
