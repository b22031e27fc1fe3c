#include "engine/synth/synth.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/io/coco_rle.h"
#include "engine/io/openpose_json.h"
#include "engine/io/video_writer.h"
#include "engine/session/project.h"
#include "engine/synth/body.h"
#include "engine/synth/detections.h"
#include "engine/synth/ground_truth.h"
#include "engine/synth/motion.h"
#include "engine/synth/render.h"
#include "engine/synth/rng.h"

namespace panopose::synth {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Rounds for compact, platform-stable JSON.
double R(double v, double q) { return std::round(v / q) * q; }

std::string FrameName(int frame, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d.%s", frame, ext);
  return buf;
}

void WriteJson(const fs::path& file, const Json& j) {
  std::ofstream out(file, std::ios::binary);
  out << j.dump() << "\n";
  if (!out) throw Error(file.string() + ": cannot write");
}

Json BoxJson(int x0, int y0, int x1, int y1) { return Json::array({x0, y0, x1, y1}); }

Json ColourJson(const Colour& c) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", static_cast<int>(std::lround(c.r * 255)),
                static_cast<int>(std::lround(c.g * 255)), static_cast<int>(std::lround(c.b * 255)));
  return buf;
}

struct CameraOutput {
  Json joints2d_frames = Json::array();
  Json coco_images = Json::array();
  Json coco_annotations = Json::array();
};

}  // namespace

Rig MakeSceneRig(const SceneSpec& spec, bool include_evaluation_camera) {
  Stereo360RigOptions o;
  o.baseline_m = spec.rig.baseline_m;
  o.height_m = spec.rig.height_m;
  o.width = spec.width;
  o.height = spec.height;
  if (include_evaluation_camera) o.evaluation_position = spec.rig.evaluation_position;
  o.evaluation_yaw_deg = spec.rig.evaluation_yaw_deg;
  return MakeStereo360Rig(o);
}

SynthSummary GenerateScene(const SceneSpec& spec, const Json& spec_json, const fs::path& out,
                           const SynthOptions& opt) {
  const auto t_start = Clock::now();
  const auto progress = [&](double f, const std::string& what) {
    if (opt.progress) opt.progress(f, what);
  };
  const Rig rig = MakeSceneRig(spec, opt.include_evaluation_camera);
  const int n_cams = static_cast<int>(rig.cameras.size());
  const int n_people = static_cast<int>(spec.people.size());
  fs::create_directories(out / "videos");
  fs::create_directories(out / "ground_truth");
  WriteJson(out / "scene.json", spec_json);

  progress(0.0, "motion");
  const std::vector<std::vector<BodyPose>> poses = ComputeSceneMotion(spec);
  std::vector<BodyShape> shapes;
  std::vector<double> heights;
  for (const PersonSpec& p : spec.people) {
    shapes.push_back(MakeBodyShape(p));
    heights.push_back(p.height_m);
  }
  std::vector<std::vector<PersonGeometry>> geometry(spec.frames);
  for (int f = 0; f < spec.frames; ++f)
    for (int i = 0; i < n_people; ++i)
      geometry[f].push_back(BuildPersonGeometry(poses[f][i], shapes[i], spec.people[i]));

  progress(0.02, "background");
  const auto t_bg = Clock::now();
  const StaticScene scene = BuildStaticScene(spec);
  const int samples =
      opt.background_samples > 0 ? opt.background_samples : (spec.width <= 2048 ? 2 : 1);
  std::vector<BackgroundImage> backgrounds;
  for (const RigCamera& cam : rig.cameras) backgrounds.push_back(RenderBackground(scene, cam, samples));
  const auto t_frames = Clock::now();

  const NoiseModel noise = NoisePreset(spec.detector_noise);
  std::vector<CameraOutput> outputs(n_cams);
  std::vector<std::string> errors(n_cams);
  std::atomic<int> done{0};
  const auto worker = [&](int ci) {
    try {
      const RigCamera& cam = rig.cameras[ci];
      const CameraRays rays = MakeCameraRays(cam);
      const fs::path gt_dir = out / "ground_truth" / cam.name;
      const fs::path det_dir = out / "detections" / cam.name;
      fs::create_directories(gt_dir / "masks");
      if (opt.write_detections) fs::create_directories(det_dir / "openpose");
      if (opt.write_frames) fs::create_directories(out / "frames" / cam.name);
      std::unique_ptr<VideoFileWriter> video;
      if (opt.write_videos)
        video = std::make_unique<VideoFileWriter>(out / "videos" / (cam.name + ".mp4"),
                                                  cv::Size(spec.width, spec.height), spec.fps);
      FrameBuffers fb;
      cv::Mat scratch;
      CameraOutput& co = outputs[ci];
      int ann_id = 1;
      const std::vector<int> png_fast = {cv::IMWRITE_PNG_COMPRESSION, 1};
      for (int f = 0; f < spec.frames; ++f) {
        RenderFrame(backgrounds[ci], rays, geometry[f], !opt.parallel, &fb);
        const std::vector<GtPersonView> views =
            ComputeGroundTruthViews(cam, rays, fb, poses[f], geometry[f], heights);
        if (video) video->Write(fb.colour);
        if (opt.write_frames)
          cv::imwrite((out / "frames" / cam.name / FrameName(f, "png")).string(), fb.colour, png_fast);
        if (opt.write_masks)
          cv::imwrite((gt_dir / "masks" / FrameName(f, "png")).string(), fb.ids, png_fast);
        Json people = Json::array();
        for (const GtPersonView& v : views) {
          Json joints = Json::array();
          for (const GtJoint2D& j : v.joints) joints.push_back({R(j.x, 1e-3), R(j.y, 1e-3), j.v});
          Json pj = {{"id", v.id}, {"joints", joints}, {"pixels", v.pixels}};
          pj["bbox"] = v.pixels > 0 ? BoxJson(v.x0, v.y0, v.x1, v.y1) : Json(nullptr);
          people.push_back(pj);
        }
        co.joints2d_frames.push_back({{"frame", f}, {"people", people}});
        if (opt.write_detections) {
          const SimulatedDetections det = SimulateDetections(
              noise, views, fb.ids, HashKeys({spec.seed, 0xde7ecULL, static_cast<uint64_t>(ci),
                                              static_cast<uint64_t>(f)}),
              &scratch);
          WriteOpenPoseFrame(det_dir / "openpose" / OpenPoseFileName(cam.name, f), det.people);
          co.coco_images.push_back({{"id", f},
                                    {"frame", f},
                                    {"width", spec.width},
                                    {"height", spec.height},
                                    {"file_name", cam.name + "/" + FrameName(f, "png")}});
          for (const SimulatedSegment& s : det.segments) {
            const int bw = s.x1 >= s.x0 ? s.x1 - s.x0 + 1 : spec.width - s.x0 + s.x1 + 1;
            co.coco_annotations.push_back(
                {{"id", ann_id++},
                 {"image_id", f},
                 {"category_id", 1},
                 {"segmentation", RleToJson(s.rle)},
                 {"area", s.rle.Area()},
                 {"bbox", {s.x0, s.y0, bw, s.y1 - s.y0 + 1}},
                 {"iscrowd", 0},
                 {"score", R(s.score, 1e-4)},
                 {"panopose_wrapped_box", BoxJson(s.x0, s.y0, s.x1, s.y1)},
                 {"panopose_gt_ids", s.gt_ids}});
          }
        }
        ++done;
      }
      if (video) video->Close();
      WriteJson(gt_dir / "joints2d.json",
                {{"schema", "panopose.synth.joints2d"},
                 {"version", 1},
                 {"camera", cam.name},
                 {"width", spec.width},
                 {"height", spec.height},
                 {"joint_order", "COCO-18 (OpenPose)"},
                 {"visibility", "2 visible, 1 self-occluded, 0 occluded or not imaged"},
                 {"bbox", "[x0, y0, x1, y1] inclusive pixels; x0 > x1 wraps the seam"},
                 {"masks", "masks/NNNNNN.png: 8-bit, 0 background, id + 1"},
                 {"frames", co.joints2d_frames}});
      if (opt.write_detections)
        WriteJson(det_dir / "segments.json",
                  {{"info",
                    {{"description", "panopose synthetic instance segments (" + spec.detector_noise +
                                         ")"},
                     {"camera", cam.name},
                     {"seam", "a mask crossing the seam is one annotation; bbox x + w may exceed "
                              "the width (wraps)"}}},
                   {"images", co.coco_images},
                   {"annotations", co.coco_annotations},
                   {"categories", {{{"id", 1}, {"name", "person"}}}}});
    } catch (const std::exception& e) {
      errors[ci] = e.what();
      done += spec.frames;  // unblock progress
    }
  };
  if (opt.parallel) {
    std::vector<std::thread> threads;
    for (int ci = 0; ci < n_cams; ++ci) threads.emplace_back(worker, ci);
    const int total = n_cams * spec.frames;
    while (done.load() < total) {
      progress(0.05 + 0.9 * done.load() / total, "frames");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& t : threads) t.join();
  } else {
    for (int ci = 0; ci < n_cams; ++ci) {
      worker(ci);
      progress(0.05 + 0.9 * (ci + 1) / n_cams, "frames");
    }
  }
  for (const std::string& e : errors)
    if (!e.empty()) throw Error(e);
  const auto t_end_frames = Clock::now();

  // 3D ground truth and the people.
  Json frames = Json::array();
  for (int f = 0; f < spec.frames; ++f) {
    Json people = Json::array();
    for (int i = 0; i < n_people; ++i) {
      Json joints = Json::array();
      for (const auto& j : poses[f][i].joints) joints.push_back({R(j.x(), 1e-5), R(j.y(), 1e-5), R(j.z(), 1e-5)});
      people.push_back({{"id", i}, {"joints", joints}});
    }
    frames.push_back({{"frame", f}, {"time_s", R(f / spec.fps, 1e-6)}, {"people", people}});
  }
  WriteJson(out / "ground_truth" / "joints3d.json",
            {{"schema", "panopose.synth.joints3d"},
             {"version", 1},
             {"units", "metres, world +Z up, floor z = 0"},
             {"joint_order", "COCO-18 (OpenPose)"},
             {"fps", spec.fps},
             {"frames", frames}});
  Json people = Json::array();
  for (int i = 0; i < n_people; ++i) {
    const PersonSpec& p = spec.people[i];
    Json bones = Json::array();
    for (const Bone& b : kBones) {
      double sum = 0;
      for (int f = 0; f < spec.frames; ++f) sum += (poses[f][i].joints[b.child] - poses[f][i].joints[b.parent]).norm();
      bones.push_back({{"parent", JointName(b.parent)}, {"child", JointName(b.child)},
                       {"mean_length_m", R(sum / spec.frames, 1e-5)}});
    }
    people.push_back({{"id", i},
                      {"name", p.name},
                      {"mask_value", i + 1},
                      {"height_m", p.height_m},
                      {"motion", p.motion.kind},
                      {"colours",
                       {{"top", ColourJson(p.top)},
                        {"bottom", ColourJson(p.bottom)},
                        {"skin", ColourJson(p.skin)},
                        {"hair", ColourJson(p.hair)}}},
                      {"bones", bones}});
  }
  WriteJson(out / "ground_truth" / "people.json",
            {{"schema", "panopose.synth.people"}, {"version", 1}, {"people", people}});

  SynthSummary summary;
  if (opt.write_project) {
    Project proj;
    proj.name = spec.name;
    proj.rig = rig;
    proj.fps = spec.fps;
    proj.frame_count = spec.frames;
    for (const RigCamera& c : rig.cameras) {
      if (opt.write_videos) proj.videos.push_back({c.name, fs::path("videos") / (c.name + ".mp4"), 0});
      if (opt.write_detections) {
        proj.detections.push_back({c.name, DetectionFormat::kOpenPoseJson,
                                   fs::path("detections") / c.name / "openpose"});
        proj.detections.push_back({c.name, DetectionFormat::kCocoJson,
                                   fs::path("detections") / c.name / "segments.json"});
      }
    }
    proj.ground_truth = "ground_truth";
    SaveProject(&proj, out / "scene.panopose.json");
    summary.project_file = out / "scene.panopose.json";
  }
  progress(1.0, "done");
  summary.frames = spec.frames;
  summary.cameras = n_cams;
  summary.people = n_people;
  summary.seconds_background = Seconds(t_bg, t_frames);
  summary.seconds_frames = Seconds(t_frames, t_end_frames);
  summary.seconds_total = Seconds(t_start, Clock::now());
  return summary;
}

}  // namespace panopose::synth

#include <opencv2/imgproc.hpp>

namespace panopose::synth {

cv::Mat RenderPreviewFrame(const SceneSpec& spec_in, int camera, int frame, int background_samples) {
  SceneSpec spec = spec_in;
  spec.frames = std::max(spec.frames, frame + 1);
  const Rig rig = MakeSceneRig(spec, true);
  if (camera < 0 || camera >= static_cast<int>(rig.cameras.size()))
    throw Error("preview: camera index " + std::to_string(camera) + " out of range");
  const auto poses = ComputeSceneMotion(spec);
  std::vector<PersonGeometry> geo;
  for (size_t i = 0; i < spec.people.size(); ++i)
    geo.push_back(BuildPersonGeometry(poses[frame][i], MakeBodyShape(spec.people[i]), spec.people[i]));
  const StaticScene scene = BuildStaticScene(spec);
  const int samples = background_samples > 0 ? background_samples : (spec.width <= 2048 ? 2 : 1);
  const BackgroundImage bg = RenderBackground(scene, rig.cameras[camera], samples);
  FrameBuffers fb;
  RenderFrame(bg, MakeCameraRays(rig.cameras[camera]), geo, true, &fb);
  return fb.colour;
}

cv::Mat RenderContactSheet(const std::vector<std::pair<std::string, SceneSpec>>& scenes, int frame,
                           int tile_width, int columns) {
  const int tile_h = tile_width / 2;
  const int rows = (static_cast<int>(scenes.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * tile_h, columns * tile_width, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t i = 0; i < scenes.size(); ++i) {
    SceneSpec spec = scenes[i].second;
    spec.width = tile_width * 2;  // render at 2x, downsample: cheap antialiasing
    spec.height = tile_width;
    cv::Mat img = RenderPreviewFrame(spec, 0, frame), small;
    cv::resize(img, small, cv::Size(tile_width, tile_h), 0, 0, cv::INTER_AREA);
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    small.copyTo(sheet(cv::Rect(c * tile_width, r * tile_h, tile_width, tile_h)));
    const cv::Point org(c * tile_width + 8, r * tile_h + 24);
    cv::putText(sheet, scenes[i].first, org, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 4,
                cv::LINE_AA);
    cv::putText(sheet, scenes[i].first, org, cv::FONT_HERSHEY_SIMPLEX, 0.7,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return sheet;
}

}  // namespace panopose::synth
