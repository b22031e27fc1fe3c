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

// Facing (FitOptions::facing_weight, docs/fitting.md "Facing"), end to end on the
// synth occluded-crate preset, seed 3 (90 frames, openpose-like noise): the walker
// passes behind the crates side-on to the camera that still sees them, and without
// the facing term the fit takes the upper body turned by 180 degrees under the head
// (the near and the far shoulder exchanged) for many of those frames. The synthetic
// walker's nose is 11-14 cm in front of its shoulder line in every frame.
TEST(FitFacing, OccludedCrateWalkerKeepsItsShouldersUnderItsHead) {
  test::TempDir dir;
  Json j = synth::PresetJson("occluded-crate");
  synth::SpecOverrides o;
  o.frames = 90;
  o.seed = 3;
  synth::ApplyOverrides(o, &j);
  const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset occluded-crate"), {});
  synth::SynthOptions so;
  so.write_videos = false;
  so.write_masks = false;
  const synth::SynthSummary s = synth::GenerateScene(spec, j, dir.path(), so);
  const Project project = LoadProject(s.project_file);
  const GroundTruth gt = LoadGroundTruth(project);
  const LoadedObservations obs = LoadProjectObservations(project, &gt);
  ASSERT_EQ(obs.people.size(), 1u);
  const PersonObservations& person = obs.people[0];

  struct Result {
    double mpjpe = 0;
    int behind = 0;  // frames whose fitted nose is behind the fitted shoulder line
  };
  auto fit = [&](double weight) {
    FitOptions opt = FitOptions::FromSettings(project.settings);
    opt.facing_weight = weight;
    const PersonFit f = FitPerson(project.rig, person, opt);
    Result r;
    for (const FitFrame& fr : f.frames) {
      const Pose3D& p = fr.pose;
      if (!p.valid[kNose] || !p.valid[kRShoulder] || !p.valid[kLShoulder]) continue;
      const Eigen::Vector3d left = p.joints[kLShoulder] - p.joints[kRShoulder];
      const Eigen::Vector3d front(left.y(), -left.x(), 0.0);
      r.behind += (p.joints[kNose] - p.joints[kNeck]).dot(front) < 0;
    }
    r.mpjpe = ComputePoseErrors(FittedPoses(f), gt.joints3d[0]).mpjpe_mm;
    return r;
  };
  const Result off = fit(0.0), on = fit(FitOptions().facing_weight);
  // Measured (Dec 24 2026): off 90.6 mm with 18 frames behind, on 71.1 mm with 0.
  EXPECT_GT(FitOptions().facing_weight, 0);
  EXPECT_GE(off.behind, 8);
  EXPECT_LE(on.behind, 1);
  EXPECT_LT(on.mpjpe, 0.9 * off.mpjpe) << on.mpjpe << " vs " << off.mpjpe;
  EXPECT_LT(on.mpjpe, 80) << on.mpjpe;
  std::printf("occluded-crate seed 3: facing off %.1f mm (%d frames behind), on %.1f mm (%d)\n", off.mpjpe,
              off.behind, on.mpjpe, on.behind);
}

}  // namespace
}  // namespace panopose
