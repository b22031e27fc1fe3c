// Consolidation (ours, docs/tracking.md "Consolidation"), end to end on the synth
// seminar-room preset: after people cross, each camera can follow a different track
// onto one person; the step that gives that person back a single track removes the
// jumps that the same tracker without it makes on this scene.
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

TEST(TrackConsolidation, SeminarRoomHasNoJumpsWithItAndSomeWithout) {
  Json j = synth::PresetJson("seminar-room");
  synth::SpecOverrides o;
  o.frames = 200;  // the crossings that need it happen before frame 200
  synth::ApplyOverrides(o, &j);
  const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset seminar-room"), {});
  test::TempDir dir;
  const synth::SynthSummary s = synth::GenerateScene(spec, j, dir.path());
  const Project p = LoadProject(s.project_file);
  const ProjectSegments segs = LoadProjectSegments(p);
  std::vector<std::string> warnings;
  const SequenceFeatures features = ComputeProjectFeatures(p, segs, &warnings);
  const Rig& rig = p.rig;
  auto score = [&](const std::string& variant, bool* reid_on) {
    TrackerOptions options = TrackerOptionsFromProject(p);
    ApplyTrackerVariant(variant, &options);
    Tracker tracker(rig.cameras[rig.Find(segs.cameras[0])], rig.cameras[rig.Find(segs.cameras[1])], &features,
                    options);
    const TrackResult& result = tracker.Run(p.edits);
    *reid_on = tracker.reid_calibration().informative;
    return EvaluateTracking(
        BuildTrackEvalInput(p.Resolve(p.ground_truth), segs, result, p.settings.track.jump_min_frames));
  };
  bool reid_with = false, reid_without = false;
  const TrackEvalReport with = score("ours", &reid_with);
  const TrackEvalReport without = score("no-consolidation", &reid_without);
  // Consolidation runs only where colour separates people; it does here.
  ASSERT_TRUE(reid_with);
  ASSERT_TRUE(reid_without);
  EXPECT_EQ(with.combined.jumps, 0);
  EXPECT_GT(without.combined.jumps, 0);
  EXPECT_GT(with.combined.accuracy, without.combined.accuracy + 0.01)
      << "with " << with.combined.accuracy << ", without " << without.combined.accuracy;
}

}  // namespace
}  // namespace panopose
