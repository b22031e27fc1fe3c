// `panopose synth`: render a synthetic stereo-360 scene with ground truth.
#include <cstdio>
#include <iostream>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "app/cli.h"
#include "engine/core/error.h"
#include "engine/synth/presets.h"
#include "engine/synth/scene_spec.h"
#include "engine/synth/synth.h"

namespace panopose::cli {
namespace {

struct SynthArgs {
  std::string scene, preset, out, contact_sheet;
  bool list = false, frames_png = false, no_detections = false, no_videos = false, quiet = false;
  int width = 0, frames = 0, seed = -1, contact_frame = 60, tile = 480;
  std::string noise;
};

// Loads a spec from a file or a preset name, with overrides applied.
synth::SceneSpec LoadSpec(const SynthArgs& a, const std::string& source, Json* json) {
  namespace fs = std::filesystem;
  synth::SpecOverrides o;
  o.width = a.width;
  o.frames = a.frames;
  o.seed = a.seed;
  o.detector_noise = a.noise;
  // --preset always names a preset; a positional is a file when it is one (or
  // looks like one), else a preset name (a directory of that name is not a spec).
  const bool file = a.preset.empty() && !source.empty() &&
                    (fs::is_regular_file(source) || source.find(".json") != std::string::npos);
  if (file) {
    *json = ReadJsonFile(source);
    synth::ApplyOverrides(o, json);
    return synth::SceneSpecFromJson(JsonCursor(*json, source), fs::path(source).parent_path());
  }
  *json = synth::PresetJson(source, synth::FindSharedDataDir());
  synth::ApplyOverrides(o, json);
  return synth::SceneSpecFromJson(JsonCursor(*json, "preset " + source), {});
}

int Run(const SynthArgs& a) {
  if (a.list) {
    for (const auto& p : synth::ListPresets())
      std::printf("%-16s %s\n", p.name.c_str(), p.description.c_str());
    return 0;
  }
  if (!a.contact_sheet.empty()) {
    std::vector<std::pair<std::string, synth::SceneSpec>> scenes;
    for (const auto& p : synth::ListPresets()) {
      if (p.needs_shared_data && synth::FindSharedDataDir().empty()) {
        std::cerr << "skipping " << p.name << " (no ../shared/data)\n";
        continue;
      }
      Json j;
      scenes.emplace_back(p.name, LoadSpec(a, p.name, &j));
    }
    const cv::Mat sheet = synth::RenderContactSheet(scenes, a.contact_frame, a.tile, 2);
    std::vector<int> params;
    if (a.contact_sheet.size() > 4 && a.contact_sheet.substr(a.contact_sheet.size() - 4) == ".jpg")
      params = {cv::IMWRITE_JPEG_QUALITY, 88};
    if (!cv::imwrite(a.contact_sheet, sheet, params)) throw Error(a.contact_sheet + ": cannot write");
    std::cout << "wrote " << a.contact_sheet << " (" << sheet.cols << "x" << sheet.rows << ")\n";
    return 0;
  }
  const std::string source = !a.preset.empty() ? a.preset : a.scene;
  if (source.empty()) throw Error("synth: give a scene file or --preset NAME (see --list-presets)");
  if (a.out.empty()) throw Error("synth: --out DIR is required");
  Json json;
  const synth::SceneSpec spec = LoadSpec(a, source, &json);
  synth::SynthOptions opt;
  opt.write_frames = a.frames_png;
  opt.write_detections = !a.no_detections;
  opt.write_videos = !a.no_videos;
  int last = -1;
  if (!a.quiet)
    opt.progress = [&last](double f, const std::string& stage) {
      const int pct = static_cast<int>(f * 100);
      if (pct / 5 != last / 5) {
        std::fprintf(stderr, "\r%3d%% %s   ", pct, stage.c_str());
        last = pct;
      }
    };
  const synth::SynthSummary s = synth::GenerateScene(spec, json, a.out, opt);
  if (!a.quiet) std::fprintf(stderr, "\n");
  std::printf("%s: %d frames, %d cameras, %d people at %dx%d in %.1f s (background %.1f s, frames %.1f s)\n",
              spec.name.c_str(), s.frames, s.cameras, s.people, spec.width, spec.height,
              s.seconds_total, s.seconds_background, s.seconds_frames);
  if (!s.project_file.empty()) std::printf("project: %s\n", s.project_file.string().c_str());
  return 0;
}

}  // namespace

void RegisterSynth(CLI::App& app, Registry& reg) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand(
      "synth", "Render a synthetic stereo-360 scene (videos, ground truth, simulated detections)");
  sub->add_option("scene", a->scene, "Scene spec (.json) or a preset name");
  sub->add_option("--preset", a->preset, "Built-in preset (see --list-presets)");
  sub->add_option("--out", a->out, "Output directory");
  sub->add_flag("--list-presets", a->list, "List the built-in presets");
  sub->add_option("--width", a->width, "Override the image width (height = width / 2)")
      ->check(CLI::Range(32, 16384));
  sub->add_option("--frames", a->frames, "Override the number of frames")->check(CLI::PositiveNumber);
  sub->add_option("--seed", a->seed, "Override the seed")->check(CLI::NonNegativeNumber);
  sub->add_option("--noise", a->noise, "Override the detector noise preset")
      ->check(CLI::IsMember({"clean", "openpose-like", "hard"}));
  sub->add_flag("--png-frames", a->frames_png, "Also write every frame as PNG");
  sub->add_flag("--no-detections", a->no_detections, "Skip the simulated detections");
  sub->add_flag("--no-videos", a->no_videos, "Skip the videos");
  sub->add_flag("--quiet", a->quiet, "No progress output");
  sub->add_option("--contact-sheet", a->contact_sheet,
                  "Render one frame of every preset into a grid image (PNG or .jpg) and exit");
  sub->add_option("--contact-frame", a->contact_frame, "Frame shown in the contact sheet");
  sub->add_option("--tile", a->tile, "Contact sheet tile width in pixels");
  reg.Add(sub, [a]() { return Run(*a); });
}

}  // namespace panopose::cli
