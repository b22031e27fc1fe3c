// The cmu-bvh preset renders from the real clips with consistent ground truth.
#include <gtest/gtest.h>

#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "tests/test_util.h"

namespace panopose::synth {
namespace {

TEST(SynthCmuPreset, RendersWithVisiblePeople) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  Json j = PresetJson("cmu-bvh", data);
  SpecOverrides o;
  o.width = 256;
  o.frames = 10;
  ApplyOverrides(o, &j);
  const SceneSpec spec = SceneSpecFromJson(JsonCursor(j, "preset cmu-bvh"), {});
  panopose::test::TempDir dir;
  SynthOptions opt;
  opt.write_videos = false;
  GenerateScene(spec, j, dir.path(), opt);
  const Json gt = ReadJsonFile(dir / "ground_truth/cam_a/joints2d.json");
  int visible = 0;
  for (const Json& f : gt["frames"])
    for (const Json& p : f["people"])
      for (const Json& jt : p["joints"]) visible += jt[2].get<int>() == 2;
  EXPECT_GT(visible, 10 * 3 * 6);
  const Json people = ReadJsonFile(dir / "ground_truth/people.json");
  ASSERT_EQ(people["people"].size(), 3u);
  EXPECT_EQ(people["people"][0]["motion"], "bvh");
}

}  // namespace
}  // namespace panopose::synth
