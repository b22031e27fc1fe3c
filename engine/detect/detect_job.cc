#include "engine/detect/detect_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/paths.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/openpose_json.h"
#include "engine/video/video_reader.h"

namespace panopose {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::filesystem::path ModelPath(const FrameDetectorOptions& o) {
  return o.landmark_model.empty() ? BlazePoseModelPath(CacheDir(), o.variant) : o.landmark_model;
}

std::string MaskFileName(const std::string& camera, int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "_%012d.png", frame);
  return camera + buf;
}

}  // namespace

EquirectFrameDetector::EquirectFrameDetector(const FrameDetectorOptions& options,
                                             const std::vector<cv::Mat>& background_samples)
    : options_(options) {
  switch (options.pose_model) {
    case PoseModelKind::kBlazePose: person_.emplace(ModelPath(options), options.person); break;
    case PoseModelKind::kOpenPose: model_ = std::make_unique<OpenPoseNet>(options.openpose); break;
    case PoseModelKind::kOnnxHeatmaps: model_ = std::make_unique<HeatmapPoseNet>(options.heatmap_pose); break;
  }
  // OpenPose on the views needs no proposals: the proposers are not built.
  const bool needs_proposals = !(options.pose_model == PoseModelKind::kOpenPose && options.openpose_on_views);
  if (needs_proposals && options.use_background && background_samples.size() >= 3)
    background_.emplace(background_samples, options.background);
  if (needs_proposals && options.darknet) darknet_.emplace(*options.darknet);
  if (needs_proposals && options.onnx_detector) onnx_detector_.emplace(*options.onnx_detector);
  if (options.maskrcnn) maskrcnn_.emplace(*options.maskrcnn);
  if (needs_proposals && !background_ && !darknet_ && !onnx_detector_ && !maskrcnn_)
    throw Error("the built-in detector needs person proposals: enable the background model (needs a video) "
                "or give a person detector (Darknet, ONNX or Mask R-CNN)");
}

std::vector<DetectedPerson> EquirectFrameDetector::Detect(const cv::Mat& frame, StageTimings* t,
                                                          std::vector<AngularBox>* proposals_out) {
  std::vector<AngularBox> proposals;
  const bool on_views = options_.pose_model == PoseModelKind::kOpenPose && options_.openpose_on_views;
  auto t0 = Clock::now();
  if (background_ && !on_views) {
    auto b = background_->Process(frame);
    proposals.insert(proposals.end(), b.begin(), b.end());
  }
  auto t1 = Clock::now();
  for (BoxDetector* det : {static_cast<BoxDetector*>(darknet_ ? &*darknet_ : nullptr),
                           static_cast<BoxDetector*>(onnx_detector_ ? &*onnx_detector_ : nullptr)}) {
    if (!det || on_views) continue;
    auto d = DetectInEquirectViews(*det, frame, options_.views);
    // Detector boxes are tighter: prefer them where both found the same person.
    for (auto& b : d) b.score += 1.0;
    proposals.insert(proposals.end(), d.begin(), d.end());
  }
  std::vector<EquirectMaskedBox> masks;
  if (maskrcnn_) {
    masks = DetectMasksInEquirectViews(*maskrcnn_, frame, options_.views);
    if (!on_views)
      for (const auto& m : masks) {
        AngularBox b = m.box;
        b.score += 1.0;
        proposals.push_back(b);
      }
  }
  auto t2 = Clock::now();
  proposals = SuppressOverlaps(std::move(proposals), options_.proposal_merge_iou);
  DetectTimings dt;
  std::vector<DetectedPerson> people;
  if (person_) {
    people = person_->DetectEquirect(frame, proposals, &dt);
  } else {
    const EquirectCamera cam(frame.cols, frame.rows);
    std::vector<GnomonicCrop> crops;
    std::vector<std::string> sources;
    if (on_views) {
      for (int v = 0; v < options_.views.views; ++v) {
        crops.emplace_back(cam, WrapSymmetric(2 * kPi * v / options_.views.views, 2 * kPi),
                           DegToRad(options_.views.elevation_deg), DegToRad(options_.views.half_fov_deg),
                           model_->input_size());
        sources.push_back("view");
      }
    } else {
      for (const AngularBox& box : proposals) {
        crops.push_back(CropForAngularBox(cam, box, options_.person.crop_scale,
                                          DegToRad(options_.person.max_half_fov_deg), model_->input_size()));
        sources.push_back(box.source);
      }
    }
    const double min_score = model_->bottom_up() ? 0.0 : options_.person.min_pose_score;
    people = DetectWithCropModel(*model_, frame, crops, sources, min_score, options_.person.duplicate_distance, &dt);
  }
  if (maskrcnn_) AttachMasks(&people, masks);
  if (t) {
    t->background_ms += Ms(t0, t1);
    t->darknet_ms += Ms(t1, t2);
    t->crop_ms += dt.crop_ms;
    t->landmark_ms += dt.landmark_ms;
    t->map_back_ms += dt.map_back_ms;
    t->crops += dt.crops;
    t->people += static_cast<int>(people.size());
    ++t->frames;
  }
  if (proposals_out) *proposals_out = std::move(proposals);
  return people;
}

void AttachMasks(std::vector<DetectedPerson>* people, const std::vector<EquirectMaskedBox>& masks) {
  std::vector<bool> given(people->size(), false);
  std::vector<DetectedPerson> unclaimed;
  for (const EquirectMaskedBox& m : masks) {  // highest score first
    int best = -1, best_inside = 0;
    for (size_t i = 0; i < people->size(); ++i) {
      if (given[i]) continue;
      const Pose2D& pose = (*people)[i].pose;
      int inside = 0;
      for (const auto& k : pose.joints)
        if (k.present() && m.mask.Contains(k.px.x(), k.px.y())) ++inside;
      if (inside >= 3 && 2 * inside >= pose.NumPresent() && inside > best_inside) best = static_cast<int>(i), best_inside = inside;
    }
    if (best >= 0) {
      (*people)[best].mask = m.mask;
      given[best] = true;
    } else {
      DetectedPerson d;
      d.mask = m.mask;
      d.score = m.box.score;
      d.source = m.box.source;
      unclaimed.push_back(std::move(d));
    }
  }
  for (auto& d : unclaimed) people->push_back(std::move(d));
}

FrameDetectorOptions DetectorOptionsFromSettings(
    const DetectSettings& s, const std::function<std::filesystem::path(const std::filesystem::path&)>& resolve,
    const std::string& where) {
  FrameDetectorOptions o;
  auto file = [&](const std::string& value, const char* key, const std::string& why, const std::string& how) {
    if (value.empty())
      throw Error(where + ": settings.detect." + key + " is not set (" + why + "). " + how);
    return resolve(value);
  };
  auto has = [&](const char* name) {
    return std::find(s.proposers.begin(), s.proposers.end(), name) != s.proposers.end();
  };
  o.use_background = has("background");
  o.background_samples = s.background_samples;
  o.background.threshold = s.background_threshold;
  if (has("darknet")) {
    const std::string how = "Set it to a Darknet .cfg/.weights pair relative to the project file, e.g. Yolo-Fastest 1.1 body.";
    DarknetOptions d;
    d.cfg = file(s.darknet_cfg, "darknet_cfg", "proposers lists darknet", how).string();
    d.weights = file(s.darknet_weights, "darknet_weights", "proposers lists darknet", how).string();
    d.min_score = s.darknet_min_score;
    d.input_size = s.darknet_input_size;
    o.darknet = d;
  }
  if (has("onnx")) {
    OnnxBoxDetectorOptions d;
    d.onnx = file(s.onnx_detector, "onnx_detector", "proposers lists onnx",
                  "Set it to an ONNX person detector (output contract in docs/detection.md).");
    d.input.size = s.onnx_detector_input_size;
    d.min_score = s.onnx_detector_min_score;
    o.onnx_detector = d;
  }
  if (has("maskrcnn")) {
    MaskRcnnOptions m;
    m.graph = file(s.maskrcnn_graph, "maskrcnn_graph", "proposers lists maskrcnn", MaskRcnnModelHint());
    if (!s.maskrcnn_pbtxt.empty()) m.pbtxt = resolve(s.maskrcnn_pbtxt);
    m.input.size = s.maskrcnn_input_size;
    m.min_score = s.maskrcnn_min_score;
    m.mask_threshold = s.mask_threshold;
    o.maskrcnn = m;
  }
  o.views.views = s.views;
  o.views.half_fov_deg = s.view_half_fov_deg;
  o.views.elevation_deg = s.view_elevation_deg;
  o.person.crop_scale = s.crop_scale;
  o.person.min_pose_score = s.min_pose_score;
  o.person.refine_passes = s.refine_passes;
  o.person.mask_threshold = s.mask_threshold;
  o.variant = BlazePoseVariantFromString(s.blazepose_variant);
  if (!s.blazepose_model.empty()) o.landmark_model = resolve(s.blazepose_model);
  OpenPoseDecodeOptions decode;
  decode.peak_threshold = s.openpose_peak_threshold;
  decode.paf_threshold = s.openpose_paf_threshold;
  decode.min_joints = s.openpose_min_joints;
  decode.min_mean_score = s.openpose_min_mean_score;
  if (s.pose_model == "blazepose") {
    o.pose_model = PoseModelKind::kBlazePose;
  } else if (s.pose_model == "openpose-caffe") {
    o.pose_model = PoseModelKind::kOpenPose;
    o.openpose.prototxt = file(s.openpose_prototxt, "openpose_prototxt", "pose_model is openpose-caffe", OpenPoseModelHint());
    o.openpose.caffemodel =
        file(s.openpose_caffemodel, "openpose_caffemodel", "pose_model is openpose-caffe", OpenPoseModelHint());
    o.openpose.input.size = s.openpose_input_size;
    o.openpose.decode = decode;
    o.openpose_on_views = s.openpose_placement == "views";
  } else if (s.pose_model == "onnx") {
    const std::filesystem::path model =
        file(s.onnx_pose_model, "onnx_pose_model", "pose_model is onnx",
             "Set it to an ONNX keypoint model (output contract in docs/detection.md).");
    const DnnInput input{s.onnx_pose_input_size, s.onnx_pose_scale, s.onnx_pose_mean, true};
    if (s.onnx_pose_layout == "openpose") {
      o.pose_model = PoseModelKind::kOpenPose;
      o.openpose.onnx = model;
      o.openpose.input = input;
      o.openpose.input.swap_rb = false;  // OpenPose-trained models take BGR
      o.openpose.decode = decode;
      o.openpose_on_views = s.openpose_placement == "views";
    } else {
      o.pose_model = PoseModelKind::kOnnxHeatmaps;
      o.heatmap_pose.onnx = model;
      o.heatmap_pose.input = input;
      o.heatmap_pose.min_confidence = s.onnx_pose_min_confidence;
    }
  } else {
    throw Error(where + ": settings.detect.pose_model \"" + s.pose_model + "\" is not a pose model");
  }
  return o;
}

void RequireDetectorModels(const FrameDetectorOptions& o) {
  switch (o.pose_model) {
    case PoseModelKind::kBlazePose: RequireModelFile(ModelPath(o), "BlazePose landmark", FetchModelsHint()); break;
    case PoseModelKind::kOpenPose:
      if (o.openpose.onnx.empty()) {
        RequireModelFile(o.openpose.prototxt, "OpenPose COCO prototxt", OpenPoseModelHint());
        RequireModelFile(o.openpose.caffemodel, "OpenPose COCO caffemodel", OpenPoseModelHint());
      } else {
        RequireModelFile(o.openpose.onnx, "OpenPose-layout ONNX", "Check settings.detect.onnx_pose_model.");
      }
      break;
    case PoseModelKind::kOnnxHeatmaps:
      RequireModelFile(o.heatmap_pose.onnx, "ONNX keypoint", "Check settings.detect.onnx_pose_model.");
      break;
  }
  if (o.onnx_detector) RequireModelFile(o.onnx_detector->onnx, "ONNX person detector", "Check settings.detect.onnx_detector.");
  if (o.maskrcnn) {
    RequireModelFile(o.maskrcnn->graph, "Mask R-CNN graph", MaskRcnnModelHint());
    if (!o.maskrcnn->pbtxt.empty()) RequireModelFile(o.maskrcnn->pbtxt, "Mask R-CNN text graph", MaskRcnnModelHint());
  }
}

DetectJobSummary RunDetectJob(Project* project, const DetectJobOptions& options,
                              const std::function<void(const DetectProgress&)>& progress) {
  DetectJobSummary summary;
  const std::filesystem::path out =
      options.output_dir.empty() ? project->Resolve("detections") : project->Resolve(options.output_dir);
  if (project->videos.empty()) throw Error(project->file.string() + ": the project has no videos to detect people in");
  // Fail early, before any decoding, when the model is missing.
  RequireDetectorModels(options.detector);
  for (const VideoSource& video : project->videos) {
    if (!options.cameras.empty() &&
        std::find(options.cameras.begin(), options.cameras.end(), video.camera) == options.cameras.end())
      continue;
    // The built-in detector reads equirect frames; a pinhole (evaluation) camera is
    // skipped, or refused when asked for by name.
    const int cam_index = project->rig.Find(video.camera);
    if (cam_index >= 0 && project->rig.cameras[cam_index].model &&
        project->rig.cameras[cam_index].model->kind() != CameraModelKind::kEquirect) {
      if (!options.cameras.empty())
        throw Error(project->file.string() + ": camera " + video.camera +
                    " is not an equirect camera; the built-in detector runs on equirect cameras only");
      summary.skipped_cameras.push_back(video.camera);
      continue;
    }
    VideoReader reader(project->Resolve(video.path));
    const int count = reader.info().frame_count - video.time_offset_frames;
    const int end = options.end_frame < 0 ? count : std::min(options.end_frame, count);
    const auto pose_dir = out / video.camera / "openpose";
    const auto mask_dir = out / video.camera / "masks";
    std::filesystem::create_directories(pose_dir);
    std::filesystem::create_directories(mask_dir);
    std::vector<int> todo;
    for (int f = options.first_frame; f < end; f += std::max(1, options.step)) todo.push_back(f);
    int done = 0;
    std::vector<int> pending;
    for (int f : todo) {
      if (options.resume && std::filesystem::exists(mask_dir / MaskFileName(video.camera, f))) {
        ++summary.frames_skipped;
        if (progress) progress({video.camera, f, ++done, static_cast<int>(todo.size()), 0, true});
      } else {
        pending.push_back(f);
      }
    }
    if (!pending.empty()) {
      std::vector<cv::Mat> samples;
      const bool on_views =
          options.detector.pose_model == PoseModelKind::kOpenPose && options.detector.openpose_on_views;
      if (options.detector.use_background && !on_views) {
        const int n = std::max(3, options.detector.background_samples);
        for (int i = 0; i < n; ++i) {
          cv::Mat m;
          const int f = static_cast<int>((static_cast<long long>(count - 1) * i) / std::max(1, n - 1));
          if (reader.Read(f + video.time_offset_frames, &m)) samples.push_back(m.clone());
        }
      }
      EquirectFrameDetector detector(options.detector, samples);
      for (int f : pending) {
        auto t0 = Clock::now();
        cv::Mat frame;
        std::string error;
        if (!reader.Read(f + video.time_offset_frames, &frame, &error))
          throw Error(reader.file().string() + ": frame " + std::to_string(f) + ": " + error);
        summary.timings.decode_ms += Ms(t0, Clock::now());
        std::vector<DetectedPerson> people = detector.Detect(frame, &summary.timings);
        auto t1 = Clock::now();
        // People with masks first, so that person i <-> instance id i + 1.
        std::stable_partition(people.begin(), people.end(), [](const DetectedPerson& p) { return !p.mask.empty(); });
        std::vector<OpenPosePerson> op;
        for (const auto& p : people) {
          if (p.pose.NumPresent() == 0) continue;  // a Mask R-CNN segment nobody's joints fell in
          OpenPosePerson o;
          for (int j = 0; j < kNumJoints; ++j)
            o.body[j] = {p.pose.joints[j].px.x(), p.pose.joints[j].px.y(), p.pose.joints[j].confidence};
          op.push_back(o);
        }
        AtomicWriteOptions no_backup;
        no_backup.keep_backup = false;
        WriteFileAtomic(pose_dir / OpenPoseFileName(video.camera, f), OpenPoseFrameToJson(op).dump() + "\n", no_backup);
        WriteInstancePng(mask_dir / MaskFileName(video.camera, f), ToFrameDetections(people), frame.cols, frame.rows);
        summary.timings.write_ms += Ms(t1, Clock::now());
        ++summary.frames_written;
        if (progress) progress({video.camera, f, ++done, static_cast<int>(todo.size()), static_cast<int>(people.size()), false});
      }
    }
    // Stored relative to the project file when they lie below it.
    auto stored = [&](const std::filesystem::path& p) {
      std::error_code ec;
      const auto rel = std::filesystem::relative(p, std::filesystem::absolute(project->file).parent_path(), ec);
      return !ec && !rel.empty() && *rel.begin() != ".." ? rel : p;
    };
    summary.sources.push_back({video.camera, DetectionFormat::kOpenPoseJson, stored(pose_dir)});
    summary.sources.push_back({video.camera, DetectionFormat::kInstancePng, stored(mask_dir)});
  }
  if (options.update_project) {
    for (const auto& s : summary.sources) {
      bool present = false;
      for (const auto& d : project->detections) present = present || (d.camera == s.camera && d.format == s.format);
      if (!present) project->detections.push_back(s);
    }
    SaveProject(project, project->file);
  }
  return summary;
}

void DrawDetections(cv::Mat* image, const std::vector<DetectedPerson>& people, const std::vector<AngularBox>& proposals) {
  const EquirectCamera cam(image->cols, image->rows);
  const double w = image->cols;
  for (const auto& b : proposals) {
    const PixelBox p = PixelsFromAngularBox(cam, b);
    const cv::Scalar colour = b.source == "darknet" ? cv::Scalar(255, 200, 0) : cv::Scalar(160, 160, 160);
    for (double shift : {0.0, -w})
      cv::rectangle(*image, cv::Rect(static_cast<int>(p.x + shift), static_cast<int>(p.y), static_cast<int>(p.w),
                                     static_cast<int>(p.h)), colour, 1);
  }
  static const cv::Scalar kColours[] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 255}, {0, 255, 255}, {255, 128, 0}, {128, 0, 255}};
  for (size_t i = 0; i < people.size(); ++i) {
    const cv::Scalar c = kColours[i % 6];
    if (!people[i].mask.empty()) {
      const cv::Mat1b m = people[i].mask.ToFullImage();
      cv::Mat tint(image->size(), image->type(), c);
      cv::Mat blended;
      cv::addWeighted(*image, 0.6, tint, 0.4, 0, blended);
      blended.copyTo(*image, m);
    }
    const Pose2D& p = people[i].pose;
    for (const Bone& b : kBones) {
      const auto& a = p.joints[b.parent];
      const auto& e = p.joints[b.child];
      if (!a.present() || !e.present()) continue;
      if (std::abs(a.px.x() - e.px.x()) > w / 2) continue;  // across the seam: skip the line
      cv::line(*image, cv::Point2d(a.px.x(), a.px.y()), cv::Point2d(e.px.x(), e.px.y()), c, 2, cv::LINE_AA);
    }
    for (const auto& k : p.joints)
      if (k.present()) cv::circle(*image, cv::Point2d(k.px.x(), k.px.y()), 2, cv::Scalar(255, 255, 255), -1);
  }
}

}  // namespace panopose
