// The turn hypothesis (FitOptions::turn_check, docs/fitting.md "Turn hypothesis"),
// end to end on the synth outdoor-4 preset (default seed, 90 frames, openpose-like
// noise, ground-truth association as `panopose fit`): person 1, about 9-10 m from
// the cameras, is fitted facing ~50 degrees away from the truth for the whole clip
// without it (the temporal terms hold the first frames' wrong facing); with it, the
// frames whose naive shoulders disagree are solved again from the turned skeleton.
#include <gtest/gtest.h>

#include "engine/eval/pose_metrics.h"
#include "engine/fit/fit_inputs.h"
#include "engine/fit/skeleton_fitter.h"
#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

TEST(FitTurnHypothesis, Outdoor4FarPersonFacesTheRightWay) {
  test::TempDir dir;
  Json j = synth::PresetJson("outdoor-4");
  synth::SpecOverrides o;
  o.frames = 90;
  synth::ApplyOverrides(o, &j);
  const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset outdoor-4"), {});
  synth::SynthOptions so;
  so.write_videos = false;
  so.write_masks = false;
  const synth::SynthSummary s = synth::GenerateScene(spec, j, dir.path(), so);
  const Project project = LoadProject(s.project_file);
  const GroundTruth gt = LoadGroundTruth(project);
  const LoadedObservations obs = LoadProjectObservations(project, &gt);
  ASSERT_GE(obs.people.size(), 2u);
  const PersonObservations& person = obs.people[1];
  ASSERT_EQ(person.person_id, 1);

  auto mpjpe = [&](bool turn, int* turned) {
    FitOptions opt = FitOptions::FromSettings(project.settings);
    opt.turn_check = turn;
    opt.bidirectional = false;  // the hypothesis alone (the backward pass meets turns too)
    const PersonFit fit = FitPerson(project.rig, person, opt);
    *turned = 0;
    for (const FitFrame& f : fit.frames) *turned += f.turned;
    return ComputePoseErrors(FittedPoses(fit), gt.joints3d[1]).mpjpe_mm;
  };
  int turned_off = 0, turned_on = 0;
  const double off = mpjpe(false, &turned_off), on = mpjpe(true, &turned_on);
  // Measured (Dec 22 2026): off 80.4 mm, on 50.4 mm (naive 109.7 mm).
  EXPECT_EQ(turned_off, 0);
  EXPECT_GE(turned_on, 1);
  EXPECT_LT(on, 0.8 * off) << on << " vs " << off;
  EXPECT_LT(on, 65) << on;
  std::printf("outdoor-4 person 1: turn hypothesis off %.1f mm, on %.1f mm (%d frames turned)\n", off, on, turned_on);
}

}  // namespace
}  // namespace panopose
