#include "engine/detect/detect_job.h"

#include <chrono>
#include <cstdio>

#include <opencv2/imgproc.hpp>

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
    : options_(options), person_(ModelPath(options), options.person) {
  if (options.use_background && background_samples.size() >= 3)
    background_.emplace(background_samples, options.background);
  if (options.darknet) darknet_.emplace(*options.darknet);
  if (!background_ && !darknet_)
    throw Error("the built-in detector needs person proposals: enable the background model (needs a video) "
                "or give a Darknet person detector");
}

std::vector<DetectedPerson> EquirectFrameDetector::Detect(const cv::Mat& frame, StageTimings* t,
                                                          std::vector<AngularBox>* proposals_out) {
  std::vector<AngularBox> proposals;
  auto t0 = Clock::now();
  if (background_) {
    auto b = background_->Process(frame);
    proposals.insert(proposals.end(), b.begin(), b.end());
  }
  auto t1 = Clock::now();
  if (darknet_) {
    auto d = DetectInEquirectViews(*darknet_, frame, options_.views);
    // Darknet boxes are tighter: prefer them where both found the same person.
    for (auto& b : d) b.score += 1.0;
    proposals.insert(proposals.end(), d.begin(), d.end());
  }
  auto t2 = Clock::now();
  proposals = SuppressOverlaps(std::move(proposals), options_.proposal_merge_iou);
  DetectTimings dt;
  std::vector<DetectedPerson> people = person_.DetectEquirect(frame, proposals, &dt);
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

DetectJobSummary RunDetectJob(Project* project, const DetectJobOptions& options,
                              const std::function<void(const DetectProgress&)>& progress) {
  DetectJobSummary summary;
  const std::filesystem::path out =
      options.output_dir.empty() ? project->Resolve("detections") : project->Resolve(options.output_dir);
  if (project->videos.empty()) throw Error(project->file.string() + ": the project has no videos to detect people in");
  // Fail early, before any decoding, when the model is missing.
  RequireModelFile(ModelPath(options.detector), "BlazePose landmark", FetchModelsHint());
  for (const VideoSource& video : project->videos) {
    if (!options.cameras.empty() &&
        std::find(options.cameras.begin(), options.cameras.end(), video.camera) == options.cameras.end())
      continue;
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
      if (options.detector.use_background) {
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
