// `panopose detect <project>`: the built-in detector over a project's videos, and
// `panopose bench detect`: per-stage timing, people counts and an overlay contact
// sheet on frames of a real 360 video.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/cli.h"
#include "engine/core/error.h"
#include "engine/detect/detect_job.h"
#include "engine/video/video_reader.h"

namespace panopose::cli {
namespace {

// Command-line flags override the project's settings.detect (only the flags given).
struct DetectorFlags {
  std::string variant = "full", model, darknet_cfg, darknet_weights, pose_model, openpose_prototxt,
              openpose_caffemodel, onnx_pose_model, onnx_detector, maskrcnn_graph, maskrcnn_pbtxt;
  bool no_background = false;
  int refine = 1;
  double min_score = 0.5;
  CLI::App* sub = nullptr;

  void Add(CLI::App* s) {
    sub = s;
    sub->add_option("--pose-model", pose_model, "Pose model: blazepose, openpose-caffe or onnx (default: the project's)")
        ->check(CLI::IsMember({"blazepose", "openpose-caffe", "onnx"}));
    sub->add_option("--variant", variant, "BlazePose landmark model: lite, full or heavy")
        ->check(CLI::IsMember({"lite", "full", "heavy"}));
    sub->add_option("--landmark-model", model, "A converted landmark .onnx (default: the one in the cache)");
    sub->add_option("--openpose-prototxt", openpose_prototxt, "OpenPose COCO pose_deploy_linevec.prototxt");
    sub->add_option("--openpose-caffemodel", openpose_caffemodel, "OpenPose COCO pose_iter_440000.caffemodel");
    sub->add_option("--onnx-pose-model", onnx_pose_model, "ONNX keypoint model (see docs/detection.md)");
    sub->add_option("--onnx-detector", onnx_detector, "ONNX person detector (boxes; adds the onnx proposer)");
    sub->add_option("--darknet-cfg", darknet_cfg, "Darknet person detector .cfg (e.g. Yolo-Fastest 1.1 body)");
    sub->add_option("--darknet-weights", darknet_weights, "Darknet person detector .weights");
    sub->add_option("--maskrcnn-graph", maskrcnn_graph,
                    "Mask R-CNN TensorFlow frozen_inference_graph.pb (adds the maskrcnn proposer; its masks are the segments)");
    sub->add_option("--maskrcnn-pbtxt", maskrcnn_pbtxt, "The text graph for it from OpenCV's tf_text_graph_mask_rcnn.py");
    sub->add_flag("--no-background", no_background, "Do not use the static-camera background model");
    sub->add_option("--refine", refine, "Extra landmark passes on the landmark-derived crop")->check(CLI::Range(0, 3));
    sub->add_option("--min-score", min_score, "Minimum BlazePose person score")->check(CLI::Range(0.0, 1.0));
  }
  bool Given(const char* flag) const { return sub->count(flag) > 0; }
  // Paths from the command line are relative to the working directory.
  static std::string Abs(const std::string& p) { return std::filesystem::absolute(p).string(); }
  void Apply(DetectSettings* s) const {
    auto add_proposer = [&](const char* name) {
      if (std::find(s->proposers.begin(), s->proposers.end(), name) == s->proposers.end()) s->proposers.push_back(name);
    };
    if (Given("--pose-model")) s->pose_model = pose_model;
    if (Given("--variant")) s->blazepose_variant = variant;
    if (Given("--landmark-model")) s->blazepose_model = Abs(model);
    if (Given("--openpose-prototxt")) s->openpose_prototxt = Abs(openpose_prototxt);
    if (Given("--openpose-caffemodel")) s->openpose_caffemodel = Abs(openpose_caffemodel);
    if (Given("--onnx-pose-model")) s->onnx_pose_model = Abs(onnx_pose_model);
    if (Given("--onnx-detector")) s->onnx_detector = Abs(onnx_detector), add_proposer("onnx");
    if (Given("--darknet-cfg") || Given("--darknet-weights")) {
      if (darknet_cfg.empty() || darknet_weights.empty()) throw Error("--darknet-cfg and --darknet-weights go together");
      s->darknet_cfg = Abs(darknet_cfg);
      s->darknet_weights = Abs(darknet_weights);
      add_proposer("darknet");
    }
    if (Given("--maskrcnn-graph")) s->maskrcnn_graph = Abs(maskrcnn_graph), add_proposer("maskrcnn");
    if (Given("--maskrcnn-pbtxt")) s->maskrcnn_pbtxt = Abs(maskrcnn_pbtxt);
    if (no_background) s->proposers.erase(std::remove(s->proposers.begin(), s->proposers.end(), "background"),
                                          s->proposers.end());
    if (Given("--refine")) s->refine_passes = refine;
    if (Given("--min-score")) s->min_pose_score = min_score;
  }
  FrameDetectorOptions Options(DetectSettings s, const Project* project) const {
    Apply(&s);
    if (project)
      return DetectorOptionsFromSettings(s, [&](const std::filesystem::path& p) { return project->Resolve(p); },
                                         project->file.string());
    return DetectorOptionsFromSettings(s, [](const std::filesystem::path& p) { return p; }, "command line");
  }
};

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void RegisterDetectCommand(CLI::App& app, Registry& reg) {
  struct Args {
    std::string project, out;
    int first = 0, end = -1, step = 1;
    bool restart = false, no_update = false, quiet = false;
    std::vector<std::string> cameras;
    DetectorFlags det;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "detect", "Detect people and their 2D joints in the project's videos (built-in detector); resumable");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--out", a->out, "Output directory (default: <project dir>/detections)");
  sub->add_option("--first", a->first, "First project frame")->check(CLI::NonNegativeNumber);
  sub->add_option("--end", a->end, "End project frame (exclusive; default: the video's end)");
  sub->add_option("--step", a->step, "Process every n-th frame")->check(CLI::PositiveNumber);
  sub->add_option("--camera", a->cameras, "Only these cameras (repeatable)");
  sub->add_flag("--restart", a->restart, "Recompute frames already written (default: resume)");
  sub->add_flag("--no-update", a->no_update, "Do not add the written detections to the project");
  sub->add_flag("--quiet", a->quiet, "No progress output");
  a->det.Add(sub);
  reg.Add(sub, [a]() {
    Project project = LoadProject(a->project);
    DetectJobOptions o;
    o.detector = a->det.Options(project.settings.detect, &project);
    o.output_dir = a->out;
    o.first_frame = a->first;
    o.end_frame = a->end;
    o.step = a->step;
    o.resume = !a->restart;
    o.update_project = !a->no_update;
    o.cameras = a->cameras;
    const auto start = std::chrono::steady_clock::now();
    const DetectJobSummary s = RunDetectJob(&project, o, [&](const DetectProgress& p) {
      if (a->quiet) return;
      const double el = Ms(start, std::chrono::steady_clock::now()) / 1000.0;
      std::fprintf(stderr, "\rdetect %s: %d/%d frames (frame %d, %s %d people) %.0f s   ", p.camera.c_str(), p.done,
                   p.total, p.frame, p.skipped ? "resumed," : "", p.people, el);
      if (p.done == p.total) std::fprintf(stderr, "\n");
    });
    const StageTimings& t = s.timings;
    std::cout << "frames written " << s.frames_written << ", already done " << s.frames_skipped << "\n";
    if (t.frames > 0)
      std::printf("per frame: decode %.1f ms, background %.1f ms, person detectors %.1f ms, crops %.1f ms, landmarks %.1f ms, "
                  "map back %.1f ms, write %.1f ms; %.2f people/frame\n",
                  t.decode_ms / t.frames, t.background_ms / t.frames, t.darknet_ms / t.frames, t.crop_ms / t.frames,
                  t.landmark_ms / t.frames, t.map_back_ms / t.frames, t.write_ms / t.frames,
                  static_cast<double>(t.people) / t.frames);
    for (const auto& c : s.skipped_cameras) std::cout << c << " skipped: not an equirect camera\n";
    for (const auto& src : s.sources)
      std::cout << src.camera << " " << ToString(src.format) << " " << src.path.string() << "\n";
    return 0;
  });
}

void RegisterBenchDetect(CLI::App& app, Registry& reg) {
  struct Args {
    std::string video, sheet;
    int width = 1920, frames = 10, samples = 25, repeat = 1;
    DetectorFlags det;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = BenchCommand(app)->add_subcommand(
      "detect", "Built-in detector on frames of a 360 video: people per frame, ms per stage, contact sheet");
  sub->add_option("--video", a->video, "Equirect video")->required();
  sub->add_option("--width", a->width, "Resize frames to this width (height = width / 2)");
  sub->add_option("--frames", a->frames, "Frames, evenly spread through the clip")->check(CLI::PositiveNumber);
  sub->add_option("--samples", a->samples, "Background-model sample frames");
  sub->add_option("--repeat", a->repeat, "Runs per frame (timing)")->check(CLI::PositiveNumber);
  sub->add_option("--sheet", a->sheet, "Write an overlay contact sheet (PNG)");
  a->det.Add(sub);
  reg.Add(sub, [a]() {
    VideoReader reader(a->video);
    const int count = reader.info().frame_count;
    const cv::Size size(a->width, a->width / 2);
    auto read = [&](int f) {
      cv::Mat m, r;
      std::string err;
      if (!reader.Read(f, &m, &err)) throw Error(a->video + ": frame " + std::to_string(f) + ": " + err);
      cv::resize(m, r, size, 0, 0, cv::INTER_LINEAR);
      return r;
    };
    std::vector<cv::Mat> samples;
    FrameDetectorOptions opt = a->det.Options(DetectSettings{}, nullptr);
    if (opt.use_background)
      for (int i = 0; i < a->samples; ++i) samples.push_back(read(static_cast<int>((count - 1LL) * i / (a->samples - 1))));
    EquirectFrameDetector det(opt, samples);
    StageTimings t;
    std::vector<cv::Mat> tiles;
    std::cout << "frame  time_s  people  proposals\n";
    for (int i = 0; i < a->frames; ++i) {
      const int f = static_cast<int>((count - 1LL) * (i + 0.5) / a->frames);
      const cv::Mat frame = read(f);
      std::vector<DetectedPerson> people;
      std::vector<AngularBox> proposals;
      for (int r = 0; r < a->repeat; ++r) people = det.Detect(frame, &t, &proposals);
      std::printf("%5d  %6.2f  %6zu  %9zu\n", f, f / std::max(1.0, reader.info().fps), people.size(), proposals.size());
      if (!a->sheet.empty()) {
        cv::Mat overlay = frame.clone();
        DrawDetections(&overlay, people, proposals);
        cv::Mat small;
        cv::resize(overlay, small, cv::Size(960, 480), 0, 0, cv::INTER_AREA);
        char label[64];
        std::snprintf(label, sizeof(label), "frame %d (t=%.1fs): %zu people", f, f / reader.info().fps, people.size());
        cv::putText(small, label, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3);
        cv::putText(small, label, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1);
        tiles.push_back(small);
      }
    }
    const int n = std::max(1, t.frames);
    std::printf("\n%dx%d, %d runs, per frame (ms): background %.1f | darknet %.1f | crops %.1f | landmarks %.1f "
                "| map back %.1f | total %.1f | %.2f crops, %.2f people\n",
                size.width, size.height, t.frames, t.background_ms / n, t.darknet_ms / n, t.crop_ms / n,
                t.landmark_ms / n, t.map_back_ms / n,
                (t.background_ms + t.darknet_ms + t.crop_ms + t.landmark_ms + t.map_back_ms) / n,
                static_cast<double>(t.crops) / n, static_cast<double>(t.people) / n);
    if (!tiles.empty()) {
      const int cols = 2, rows = (static_cast<int>(tiles.size()) + 1) / 2;
      cv::Mat sheet(rows * 480, cols * 960, CV_8UC3, cv::Scalar(0, 0, 0));
      for (size_t i = 0; i < tiles.size(); ++i)
        tiles[i].copyTo(sheet(cv::Rect(static_cast<int>(i % cols) * 960, static_cast<int>(i / cols) * 480, 960, 480)));
      if (!cv::imwrite(a->sheet, sheet)) throw Error(a->sheet + ": cannot write the contact sheet");
      std::cout << "contact sheet: " << a->sheet << "\n";
    }
    return 0;
  });
}

}  // namespace

void RegisterDetect(CLI::App& app, Registry& reg) {
  RegisterDetectCommand(app, reg);
  RegisterBenchDetect(app, reg);
}

}  // namespace panopose::cli
