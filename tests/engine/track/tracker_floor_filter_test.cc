// The floor filter (TrackerOptions::floor_filter, docs/tracking.md "Floor filter"):
// in frames only one camera sees a person, the floor point comes from the filter's
// ray update, carried by a velocity estimated over many triangulated frames.
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/engine/track/track_test_util.h"

namespace panopose {
namespace {

struct FloorErrors {
  double one_camera_m = 0;  // mean floor error where one camera sees the person
  int one_camera_frames = 0;
  double accuracy = 0;
  int id_switches = 0;
};

FloorErrors Score(const BedScene& scene, const BedSequence& seq, bool filter) {
  TrackerOptions o;
  o.fps = scene.fps;
  o.floor_filter = filter;
  // The filter on its own. The swap repair (on by default) mends much of what the
  // run without the filter loses on this bed (session 13, before the height
  // agreement: 89.6 instead of 83.1 %), which would hide the filter's own effect.
  o.swap_repair = false;
  Tracker tracker = test::MakeBedTracker(seq, o);
  const TrackResult& r = tracker.Run({});
  FloorErrors e;
  double sum = 0;
  for (size_t n = 0; n < r.frames.size(); ++n)
    for (const TrackedPerson& p : r.frames[n].people) {
      const bool a = p.segment[0] >= 0, b = p.segment[1] >= 0;
      if (a == b) continue;  // both cameras (triangulated) or neither
      const int c = a ? 0 : 1;
      const int gt = seq.truth[c][n].segment_person[p.segment[c]];
      if (gt < 0) continue;
      int k = -1;  // the person's index in scene order
      for (size_t q = 0; q < scene.people.size(); ++q)
        if (scene.people[q].id == gt) k = static_cast<int>(q);
      if (k < 0) continue;
      sum += (p.floor - seq.floor_truth[n][k]).norm();
      ++e.one_camera_frames;
    }
  e.one_camera_m = e.one_camera_frames > 0 ? sum / e.one_camera_frames : 0;
  const TrackEvalReport ev = EvaluateTracking(test::BedEvalInput(seq, r));
  e.accuracy = ev.combined.accuracy;
  e.id_switches = ev.combined.id_switches;
  return e;
}

// The bed's outdoor-6 (six look-alike people, 8-14 m away): the filter places people
// seen by one camera nearer the truth, and tracks them better.
TEST(TrackerFloorFilter, OneCameraFloorPointsAreNearerTheTruthAndTrackingBetter) {
  const BedScene scene = MakeBedPreset("outdoor-6", 1);
  const BedSequence seq = RenderBed(scene);
  const FloorErrors on = Score(scene, seq, true), off = Score(scene, seq, false);
  std::printf("one-camera floor error: filter %.3f m over %d frames, without %.3f m over %d; accuracy %.3f vs %.3f, IDSW %d vs %d\n",
              on.one_camera_m, on.one_camera_frames, off.one_camera_m, off.one_camera_frames, on.accuracy,
              off.accuracy, on.id_switches, off.id_switches);
  ASSERT_GT(on.one_camera_frames, 50);
  ASSERT_GT(off.one_camera_frames, 50);
  EXPECT_LT(on.one_camera_m, 0.75 * off.one_camera_m);  // measured 0.73 vs 1.99 m
  EXPECT_GT(on.accuracy, off.accuracy + 0.05);  // measured 98.0 vs 91.2 %
  EXPECT_LT(on.id_switches, off.id_switches);
}

}  // namespace
}  // namespace panopose
