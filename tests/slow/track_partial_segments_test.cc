// Partial segments in the recovery pass (TrackerOptions::partial_floor, docs/tracking.md
// "Partial segments"), end to end on the synth occluded-crate preset: the person walks
// behind the crate, and the slivers of them that stay visible in cam_b (frames 66-71,
// a few pixels tall) are kept on their track with the floor and mostly lost without.
#include <gtest/gtest.h>

#include "engine/eval/track_ground_truth.h"
#include "engine/eval/track_metrics.h"
#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "engine/track/track_project.h"
#include "engine/track/track_variants.h"
#include "engine/track/tracker.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

TEST(TrackPartialSegments, OccludedCrateKeepsTheSliversBehindTheCrate) {
  Json j = synth::PresetJson("occluded-crate");
  synth::SpecOverrides o;
  o.frames = 90;  // the first pass behind the crate is at frames 60-75
  synth::ApplyOverrides(o, &j);
  const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset occluded-crate"), {});
  test::TempDir dir;
  const synth::SynthSummary s = synth::GenerateScene(spec, j, dir.path());
  const Project p = LoadProject(s.project_file);
  const ProjectSegments segs = LoadProjectSegments(p);
  std::vector<std::string> warnings;
  const SequenceFeatures features = ComputeProjectFeatures(p, segs, &warnings);
  const Rig& rig = p.rig;
  auto run = [&](const std::string& variant) {
    TrackerOptions options = TrackerOptionsFromProject(p);
    ApplyTrackerVariant(variant, &options);
    Tracker tracker(rig.cameras[rig.Find(segs.cameras[0])], rig.cameras[rig.Find(segs.cameras[1])], &features,
                    options);
    return tracker.Run(p.edits);
  };
  const TrackResult with = run("ours");
  const TrackResult without = run("no-partial-floor");
  const TrackEvalReport rw =
      EvaluateTracking(BuildTrackEvalInput(p.Resolve(p.ground_truth), segs, with, p.settings.track.jump_min_frames));
  const TrackEvalReport ro = EvaluateTracking(
      BuildTrackEvalInput(p.Resolve(p.ground_truth), segs, without, p.settings.track.jump_min_frames));
  EXPECT_EQ(rw.combined.jumps, 0);
  EXPECT_GT(rw.combined.accuracy, ro.combined.accuracy + 0.02)
      << "with " << rw.combined.accuracy << ", without " << ro.combined.accuracy;
  // The slivers themselves: cam_b segments at frames 64-72 that the track holds.
  auto held = [&](const TrackResult& r) {
    int n = 0;
    for (int f = 64; f <= 72; ++f) {
      const auto& sp = r.frames[f].segment_person[1];
      for (int id : sp) n += id >= 0;
    }
    return n;
  };
  EXPECT_GE(held(with), held(without) + 2) << "with " << held(with) << ", without " << held(without);
}

}  // namespace
}  // namespace panopose
