// Two people walking side by side (synth random-walk seed 3, frames 200-299: persons
// 0 and 1 a few pixels apart in both cameras, their masks merging on and off).
// Consolidation never exchanges the identities of two tracks that were once both seen
// in both cameras in the same frame (TrackerOptions::consolidate_keeps_people,
// docs/tracking.md "Consolidation").
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

// Person-frames of persons 0 and 1 that are not positive (combined), frames 200-299.
int SideBySideNegatives(const TrackEvalReport& r) {
  int k = 0;
  for (const auto& p : r.people) {
    if (p.person != 0 && p.person != 1) continue;
    for (const auto& [a, b] : p.negative_ranges.back())
      for (int f = a; f <= b; ++f) k += f >= 200;
  }
  return k;
}

// At frame 210 both masks merge in both cameras; consolidation hands the pair to
// person 0's track state and, without the rule, gave that state the older identity
// (person 1's), first appearance included. It did so again at frames 246, 250, 270,
// 275 and 276.
TEST(TrackSideBySide, ConsolidationKeepsTwoPeoplesIdentities) {
  const test::SynthTrackingScene scene("random-walk", 300, 3);
  const TrackEvalReport with = scene.Evaluate(scene.Run("ours"));
  const TrackEvalReport without = scene.Evaluate(scene.Run("consolidate-swaps-people"));
  std::printf("persons 0 and 1, frames 200-299: %d / %d negative person-frames with / without; ID switches %d / %d\n",
              SideBySideNegatives(with), SideBySideNegatives(without), with.combined.id_switches,
              without.combined.id_switches);
  EXPECT_LE(SideBySideNegatives(with) + 4, SideBySideNegatives(without));
  EXPECT_LT(with.combined.id_switches, without.combined.id_switches);
  EXPECT_GT(with.combined.accuracy, without.combined.accuracy);
  EXPECT_EQ(with.combined.jumps, 0);
}

}  // namespace
}  // namespace panopose
