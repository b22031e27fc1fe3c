// Consolidation (ours, docs/tracking.md "Consolidation"), end to end on the synth
// seminar-room preset: after people cross, each camera can follow a different track
// onto one person; the step that gives that person back a single track removes the
// jumps that the same tracker without it makes on this scene.
#include <gtest/gtest.h>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

TEST(TrackConsolidation, SeminarRoomHasNoJumpsWithItAndSomeWithout) {
  // The crossings that need it happen before frame 200.
  const test::SynthTrackingScene scene("seminar-room", 200);
  bool reid_with = false, reid_without = false;
  // Forward only, and without the height agreement: the backward fill (on by
  // default) also gives the crossing people their ids back, and with the height
  // agreement the crossings pair right in the first place (with either, this clip
  // has no jumps with or without consolidation; docs/tracking.md "Backward fill",
  // "Height agreement").
  const TrackEvalReport with = scene.Evaluate(scene.Run("no-backward-fill+no-height-agreement", &reid_with));
  const TrackEvalReport without =
      scene.Evaluate(scene.Run("no-consolidation+no-backward-fill+no-height-agreement", &reid_without));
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
