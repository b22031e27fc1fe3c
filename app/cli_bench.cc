// `panopose bench synth`: render timings of the synthetic scene generator.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "app/cli.h"
#include "engine/synth/body.h"
#include "engine/synth/motion.h"
#include "engine/synth/presets.h"
#include "engine/synth/render.h"
#include "engine/synth/synth.h"

namespace panopose::cli {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct BenchArgs {
  int frames = 20;
  bool skip_full = false;
  std::string out;
};

// The random-walk preset with `people` walkers (cycled from its four).
synth::SceneSpec BenchScene(int width, int people, int frames) {
  Json j = synth::PresetJson("random-walk");
  synth::SpecOverrides o;
  o.width = width;
  o.frames = frames;
  synth::ApplyOverrides(o, &j);
  Json base = j["people"];
  j["people"] = Json::array();
  for (int i = 0; i < people; ++i) {
    Json p = base[i % base.size()];
    p["name"] = "p" + std::to_string(i);
    p["motion"]["start_s"] = 1.7 * i;
    j["people"].push_back(p);
  }
  return synth::SceneSpecFromJson(JsonCursor(j, "bench"), {});
}

int Run(const BenchArgs& a) {
  std::printf("panopose bench synth: %u hardware threads, OpenCV %s, %d frames per cell\n",
              std::thread::hardware_concurrency(), CV_VERSION, a.frames);
  std::printf("render time per camera frame (ms): people ray-cast + background copy, both cores\n\n");
  const int widths[] = {960, 1920, 3840};
  const int counts[] = {1, 2, 4, 6};
  std::printf("| resolution | background (s, once) |");
  for (int c : counts) std::printf(" %d people |", c);
  std::printf("\n|---|---|");
  for (size_t i = 0; i < 4; ++i) std::printf("---|");
  std::printf("\n");
  for (int w : widths) {
    double bg_s = 0;
    std::vector<double> ms;
    for (int c : counts) {
      const synth::SceneSpec spec = BenchScene(w, c, a.frames);
      const Rig rig = synth::MakeSceneRig(spec, false);
      const auto poses = synth::ComputeSceneMotion(spec);
      const synth::StaticScene scene = synth::BuildStaticScene(spec);
      auto t = Clock::now();
      const synth::BackgroundImage bg =
          synth::RenderBackground(scene, rig.cameras[0], w <= 2048 ? 2 : 1);
      if (c == counts[0]) bg_s = Since(t);
      const synth::CameraRays rays = synth::MakeCameraRays(rig.cameras[0]);
      synth::FrameBuffers fb;
      t = Clock::now();
      for (int f = 0; f < spec.frames; ++f) {
        std::vector<synth::PersonGeometry> geo;
        for (size_t i = 0; i < spec.people.size(); ++i)
          geo.push_back(synth::BuildPersonGeometry(poses[f][i], synth::MakeBodyShape(spec.people[i]),
                                                   spec.people[i]));
        synth::RenderFrame(bg, rays, geo, true, &fb);
      }
      ms.push_back(1000.0 * Since(t) / spec.frames);
    }
    std::printf("| %dx%d | %.2f |", w, w / 2, bg_s);
    for (double m : ms) std::printf(" %.1f |", m);
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!a.skip_full) {
    namespace fs = std::filesystem;
    const fs::path out = a.out.empty() ? fs::temp_directory_path() / "panopose-bench-synth" : fs::path(a.out);
    fs::remove_all(out);
    const synth::SceneSpec spec = BenchScene(1920, 4, 300);
    synth::SynthOptions opt;
    opt.include_evaluation_camera = false;
    const auto s = synth::GenerateScene(spec, Json::object(), out, opt);
    std::printf("\nfull run: 300 frames, 4 people, 2 cameras, 1920x960, videos + GT + masks + "
                "detections: %.1f s wall (background %.1f s, frames %.1f s)\n",
                s.seconds_total, s.seconds_background, s.seconds_frames);
    synth::SynthOptions opt3;
    fs::remove_all(out);
    const auto s3 = synth::GenerateScene(spec, Json::object(), out, opt3);
    std::printf("same with the evaluation camera (3 cameras): %.1f s wall\n", s3.seconds_total);
    if (a.out.empty()) fs::remove_all(out);
  }
  return 0;
}

}  // namespace

void RegisterBenchSynth(CLI::App& app, Registry& reg) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* sub = BenchCommand(app)->add_subcommand("synth", "Synthetic scene render timings");
  sub->add_option("--frames", a->frames, "Frames per table cell")->check(CLI::PositiveNumber);
  sub->add_flag("--skip-full", a->skip_full, "Skip the full 300-frame run");
  sub->add_option("--out", a->out, "Keep the full run's output here");
  reg.Add(sub, [a]() { return Run(*a); });
}

}  // namespace panopose::cli
