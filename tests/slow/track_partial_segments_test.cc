// Partial segments in the recovery pass (TrackerOptions::partial_floor, docs/tracking.md
// "Partial segments"), end to end on the synth occluded-crate preset: the person walks
// behind the crate, and the slivers of them that stay visible in cam_b (frames 66-71,
// a few pixels tall) are kept on their track with the floor and mostly lost without.
#include <gtest/gtest.h>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

TEST(TrackPartialSegments, OccludedCrateKeepsTheSliversBehindTheCrate) {
  // The first pass behind the crate is at frames 60-75.
  const test::SynthTrackingScene scene("occluded-crate", 90);
  const TrackResult with = scene.Run("ours");
  const TrackResult without = scene.Run("no-partial-floor");
  const TrackEvalReport rw = scene.Evaluate(with);
  const TrackEvalReport ro = scene.Evaluate(without);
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
