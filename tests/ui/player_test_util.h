// A small synthetic project for the Player tests: the demo's preset (random-walk,
// 4 people) at 480x240 and 40 frames, generated once per test process into a temp
// folder (about a second), with videos, COCO segments and OpenPose joints.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/scene_spec.h"
#include "engine/synth/synth.h"
#include "tests/ui/ui_test_util.h"

namespace panopose::test {

constexpr int kSmallFrames = 40;

// The folder is removed when the test process exits (each ctest test is a process of
// its own, and every one of them used to leave its megabyte behind in /tmp).
struct SmallSynthFolder {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("panopose-ui-small-" + std::to_string(::getpid()));
  ~SmallSynthFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

inline std::filesystem::path SmallSynthProject() {
  static const SmallSynthFolder folder;
  static const std::filesystem::path project = [] {
    const std::filesystem::path& dir = folder.dir;
    std::filesystem::remove_all(dir);
    Json j = synth::PresetJson("random-walk");
    synth::SpecOverrides o;
    o.width = 480;
    o.frames = kSmallFrames;
    synth::ApplyOverrides(o, &j);
    const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "small"), {});
    synth::SynthOptions opt;
    opt.write_masks = false;
    opt.include_evaluation_camera = false;
    return synth::GenerateScene(spec, j, dir, opt).project_file;
  }();
  return project;
}

// Deterministic GUI options (1280x720) that open the small project at `frame`.
inline ui::GuiOptions SmallPlayerOptions(int frame = 0) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions(1280, 720);
  o.project = SmallSynthProject();
  o.frame = frame;
  return o;
}

// A copy of the small project in `dir` (relative paths rebased by SaveProject), for
// tests that write results next to it.
inline std::filesystem::path CopySmallProject(const std::filesystem::path& dir,
                                              const std::filesystem::path& skeletons = {},
                                              const std::string& name = "copy.panopose.json") {
  Project p = LoadProject(SmallSynthProject());
  p.results.skeletons = skeletons;
  const std::filesystem::path file = dir / name;
  SaveProject(&p, file);
  return file;
}

}  // namespace panopose::test
