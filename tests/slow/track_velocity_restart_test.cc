// Velocity restart and re-adoption (TrackerOptions::restart_velocity and
// readopt_partner, docs/tracking.md "Velocity restart and re-adoption") and the
// merged-segment step's noise floor (merged_noise_floor, "Merged segments"), end to
// end on the synth scenes where they were found.
#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

// Person-frames of `persons` that are not positive in [from, to] (combined cameras).
int Negatives(const TrackEvalReport& r, std::initializer_list<int> persons, int from, int to) {
  int k = 0;
  for (const int person : persons) {
    const auto p = std::find_if(r.people.begin(), r.people.end(), [&](const auto& q) { return q.person == person; });
    if (p == r.people.end()) {
      ADD_FAILURE() << "no person " << person << " in the report";
      continue;
    }
    for (const auto& [a, b] : p->negative_ranges.back())
      for (int f = a; f <= b; ++f) k += f >= from && f <= to;
  }
  return k;
}

// A fix's run against its variant off: the reports and the negatives of `persons` in
// [from, to] with and without it.
struct Comparison {
  TrackEvalReport with, without;
  int neg_with = 0, neg_without = 0;
};

Comparison Compare(const test::SynthTrackingScene& scene, const std::string& off, std::initializer_list<int> persons,
                   int from, int to) {
  Comparison r;
  r.with = scene.Evaluate(scene.Run("ours"));
  r.without = scene.Evaluate(scene.Run(off));
  r.neg_with = Negatives(r.with, persons, from, to);
  r.neg_without = Negatives(r.without, persons, from, to);
  std::printf("%s: %d negative person-frames with the fix, %d without; accuracy %.4f vs %.4f\n", off.c_str(),
              r.neg_with, r.neg_without, r.with.combined.accuracy, r.without.combined.accuracy);
  return r;
}

// Outdoor-6, frame 0: cam_a sees persons 1 and 3 merged in one segment (person 1's
// height), cam_b misses person 1. The track born there pairs the merged segment with
// person 3's cam_b segment. At frame 1 the pair fails the triangulation check and its
// cam_b segment is dropped; re-adoption gives it person 1's cam_b segment (the
// partner of its cam_a segment), so person 3 keeps the new track in both cameras.
// Without it the first track goes back to person 3 in cam_b on every frame the merge
// hides person 3 in cam_a.
TEST(TrackReadopt, AFirstFrameMergeDoesNotLeaveTheTrackOnTheWrongPersonInTheOtherCamera) {
  const test::SynthTrackingScene scene("outdoor-6", 20);
  const Comparison r = Compare(scene, "no-readopt", {1, 3}, 1, 19);
  EXPECT_LE(r.neg_with, 2) << "persons 1 and 3 after frame 0, with re-adoption";
  EXPECT_GE(r.neg_without, r.neg_with + 8);
  EXPECT_GT(r.with.combined.accuracy, r.without.combined.accuracy);
  EXPECT_EQ(r.with.combined.jumps, 0);
}

// Outdoor-4 seed 3: person 3's cam_a segment shrinks to a 14-pixel sliver at frame 3
// (26 px before, 29 after). Without the restart the sliver's height change became
// the track's height velocity, the next prediction (44 px) fitted the merged
// segment of persons 1 and 3 at frame 5, and the two tracks traded cam_a for the rest
// of the cut. The sighting after the sliver is not a continuation by eq. 6's
// position part, so with the restart it predicts no change.
TEST(TrackVelocityRestart, ASliverDoesNotSetTheHeightVelocity) {
  const test::SynthTrackingScene scene("outdoor-4", 60, 3);
  const Comparison r = Compare(scene, "no-velocity-restart", {1, 3}, 0, 59);
  EXPECT_LE(r.neg_with, 15) << "persons 1 and 3 with the restart";
  EXPECT_GE(r.neg_without, r.neg_with + 40);
  EXPECT_GT(r.with.combined.accuracy, r.without.combined.accuracy + 0.2);
  EXPECT_EQ(r.with.combined.jumps, 0);
}

// Outdoor-6 seed 2, frames 175-186: persons 0 and 1 merge in cam_b, and the merged
// segment has person 0's height (78 px). Person 1's track takes it: its predicted
// 61 px miss by 28 %, but by only 17 px, under the 20 px floor, so without the noise
// floor it keeps the segment and the two tracks trade cam_b until the merge ends.
// Person 1's track is steady in cam_b (height noise about 2 %), so the 28 % miss
// counts with the noise floor, and person 0's track takes the segment.
TEST(TrackMergedSegments, ASteadyOwnerOfTheWrongHeightGivesTheMergedSegmentUp) {
  const test::SynthTrackingScene scene("outdoor-6", 200, 2);
  const Comparison r = Compare(scene, "no-merged-noise-floor", {0, 1}, 170, 199);
  EXPECT_LE(r.neg_with, 6) << "persons 0 and 1 over the merge, with the noise floor";
  EXPECT_GE(r.neg_without, r.neg_with + 8);
  EXPECT_GT(r.with.combined.accuracy, r.without.combined.accuracy);
  EXPECT_EQ(r.with.combined.jumps, 0);
}

}  // namespace
}  // namespace panopose
