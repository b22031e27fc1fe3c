// Re-adoption never takes back the segment the triangulation check just dropped
// (TrackerOptions::readopt_not_dropped, docs/tracking.md "Velocity restart and
// re-adoption").
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

// Frames of [from, to] in which track `track` holds, in camera c, a segment of person
// `person` (IoU 0.3: at 960 columns half of these masks overlap their person by less
// than 0.5).
int FramesOn(const test::SynthTrackingScene& scene, const TrackResult& r, int c, int track, int person, int from,
             int to) {
  const TrackEvalInput in = scene.Labels(r, 0.3);
  int k = 0;
  for (int n = from; n <= to; ++n) {
    const TrackEvalFrame& f = in.frames[c][n];
    for (size_t s = 0; s < f.segment_track.size(); ++s) k += f.segment_track[s] == track && f.segment_gt[s] == person;
  }
  return k;
}

// outdoor-2 at 960 columns (people 10-30 px tall), the preset's seed, without the
// visible-extent term (with it, track 1 keeps its own cam_b segment over frames
// 16-18 whether or not re-adoption may take the dropped one back). At frame 17
// track 1 (person 1) adopts in cam_b the inter-camera partner of its cam_a segment:
// person 0's segment, 190 px from track 1's cam_b prediction. The triangulation
// check drops it (the pair meets 10 m from track 1's predicted floor point); taking
// it back as the "re-adopted" partner, as a young track may, restarted track 1's
// floor point at that pair.
TEST(TrackReadoptDropped, TheCheckedPartnerIsNotTakenBack) {
  const test::SynthTrackingScene scene("outdoor-2", 60, -1, 960);
  const TrackResult with = scene.Run("no-extent"), without = scene.Run("no-extent+readopt-dropped");
  const int on_with = FramesOn(scene, with, 1, 1, 0, 0, 59), on_without = FramesOn(scene, without, 1, 1, 0, 0, 59);
  const TrackEvalReport rw = scene.Evaluate(with), ro = scene.Evaluate(without);
  std::printf("track 1 on person 0 in cam_b, frames 0-59: %d with, %d without; accuracy %.4f / %.4f\n", on_with,
              on_without, rw.combined.accuracy, ro.combined.accuracy);
  EXPECT_EQ(on_with, 0);
  EXPECT_GE(on_without, 2) << "the scene should catch the re-adoption of the dropped segment";
  EXPECT_GE(rw.combined.accuracy, ro.combined.accuracy);
}

}  // namespace
}  // namespace panopose
