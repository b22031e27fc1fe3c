// The backward fill (TrackerOptions::backward_fill, docs/tracking.md "Backward
// fill"), end to end on the synth seminar-room preset: person 3 has no two-camera
// pair before frame 189, so the forward run gives them no track until then; the
// reversed run follows them back through the frames one camera sees them in, and
// its labels fill the segments the forward run left untracked.
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

TEST(TrackBackwardFill, SeminarRoomPersonSeenByOneCameraIsTrackedFromTheStart) {
  const test::SynthTrackingScene scene("seminar-room", 300);
  const TrackEvalReport with = scene.Evaluate(scene.Run("ours"));
  const TrackEvalReport without = scene.Evaluate(scene.Run("no-backward-fill"));
  // Measured: 87.1 % without, 94.8 % with; MOTA 82.3 / 87.9 %.
  EXPECT_GT(with.combined.accuracy, without.combined.accuracy + 0.05)
      << "with " << with.combined.accuracy << ", without " << without.combined.accuracy;
  EXPECT_GE(with.combined.mota, without.combined.mota);
  EXPECT_EQ(with.combined.jumps, 0);
  std::printf("seminar-room: accuracy %.1f %% without the backward fill, %.1f %% with\n",
              100 * without.combined.accuracy, 100 * with.combined.accuracy);
}

}  // namespace
}  // namespace panopose
