// Full-size renders: every preset's first frames at 1920x960, and the demo project.
#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/session/project.h"
#include "engine/synth/demo.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "tests/test_util.h"

namespace panopose::synth {
namespace {

TEST(SynthFullSize, ProceduralPresetsRenderAt1920) {
  for (const PresetInfo& p : ListPresets()) {
    if (p.needs_shared_data) continue;
    Json j = PresetJson(p.name);
    SpecOverrides o;
    o.frames = 6;
    ApplyOverrides(o, &j);
    const SceneSpec spec = SceneSpecFromJson(JsonCursor(j, "preset " + p.name), {});
    panopose::test::TempDir dir;
    const SynthSummary s = GenerateScene(spec, j, dir.path());
    EXPECT_EQ(s.frames, 6);
    const Project proj = LoadProject(s.project_file);
    EXPECT_EQ(proj.rig.cameras[0].model->width(), 1920) << p.name;
    const Json gt = ReadJsonFile(dir / "ground_truth/cam_a/joints2d.json");
    int visible = 0;
    for (const Json& pp : gt["frames"][5]["people"])
      for (const Json& jt : pp["joints"]) visible += jt[2].get<int>() == 2;
    EXPECT_GT(visible, 0) << p.name;
  }
}

TEST(SynthFullSize, DemoProjectIsCreatedOnceAtomically) {
  panopose::test::TempDir cache;
  ::setenv("PANOPOSE_CACHE_DIR", cache.path().c_str(), 1);
  int calls = 0;
  const auto project = EnsureDemoProject([&](double, const std::string&) { ++calls; });
  EXPECT_TRUE(std::filesystem::exists(project));
  EXPECT_GT(calls, 0);
  const Project p = LoadProject(project);
  EXPECT_EQ(p.frame_count, kDemoFrames);
  for (const auto& v : p.videos) EXPECT_TRUE(std::filesystem::exists(p.Resolve(v.path)));
  // No temporary directory is left behind, and a second call renders nothing.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(cache.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  calls = 0;
  EXPECT_EQ(EnsureDemoProject([&](double, const std::string&) { ++calls; }), project);
  EXPECT_EQ(calls, 0);
  ::unsetenv("PANOPOSE_CACHE_DIR");
}

}  // namespace
}  // namespace panopose::synth
