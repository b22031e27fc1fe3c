// Merged segments (TrackerOptions::merged_segments, docs/tracking.md "Merged
// segments"), end to end on the synth random-walk preset: at frames 99-122 the four
// people pass each other in pairs at one azimuth of a camera, their masks merge, and
// the merged segment has the nearer person's height. With the step the segment goes
// to the track of that height; without it, to whichever track eq. 6 preferred.
#include <gtest/gtest.h>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

TEST(TrackMergedSegments, RandomWalkGivesMergedMasksToTheTrackOfTheirHeight) {
  const test::SynthTrackingScene scene("random-walk", 130);
  const TrackEvalReport with = scene.Evaluate(scene.Run("ours"));
  const TrackEvalReport without = scene.Evaluate(scene.Run("no-merged-segments"));
  EXPECT_EQ(with.combined.jumps, 0);
  EXPECT_LE(with.combined.id_switches, without.combined.id_switches);
  // Person-frames not positive in frames 95-125, over all people (combined).
  auto negatives = [](const TrackEvalReport& r) {
    int k = 0;
    for (const auto& p : r.people)
      for (const auto& [a, b] : p.negative_ranges.back())
        for (int f = a; f <= b; ++f) k += f >= 95 && f <= 125;
    return k;
  };
  EXPECT_LE(negatives(with) + 8, negatives(without))
      << "with " << negatives(with) << ", without " << negatives(without);
  EXPECT_GT(with.combined.accuracy, without.combined.accuracy)
      << "with " << with.combined.accuracy << ", without " << without.combined.accuracy;
}

}  // namespace
}  // namespace panopose
