// The swap repair's camera (TrackerOptions::swap_separation_since_doubt,
// docs/tracking.md "Swap repair"): the camera where the two people stood closest
// since their labels were last right, not since the pair of tracks was first seen.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/slow/synth_tracking.h"

namespace panopose {
namespace {

// random-walk at 960 columns, 100 frames, the preset's seed, without videos (segments
// only: the tracker has geometry, no colour). Persons 2 and 3 merge into one mask in
// cam_a over frames 39-53, and at frame 50 the
// merged mask goes to person 3's track, which then follows person 2 in cam_a while
// cam_b stays right. Eq. 3 votes for the exchange from frame 54 and the repair comes
// at frame 69. Since the two tracks were first seen (frame 1), cam_b once saw them
// 0.006 rad apart, cam_a 0.066 rad; since the last vote against (frame 46) cam_a
// 0.17 rad and cam_b 0.21 rad. Exchanging cam_b's labels leaves both cameras on the
// wrong person from frame 50 to the end; exchanging cam_a's mends it.
TEST(TrackSwapCamera, TheRepairExchangesTheCameraWhereTheTradeHappened) {
  const test::SynthTrackingScene scene("random-walk", 100, -1, 960, /*videos=*/false);
  const TrackResult with_run = scene.Run("ours"), without_run = scene.Run("no-swap-separation-reset");
  const TrackEvalReport with = scene.Evaluate(with_run), without = scene.Evaluate(without_run);
  auto swap_cameras = [](const TrackResult& r) {
    std::vector<int> cams;
    for (const TrackFrame& f : r.frames)
      for (const TrackRepair& x : f.repairs)
        if (x.kind == TrackRepair::Kind::kSwap) cams.push_back(x.camera);
    return cams;
  };
  // Combined negative frames of persons 2 and 3 from frame 50 on.
  auto negatives = [](const TrackEvalReport& r) {
    int k = 0;
    for (const auto& p : r.people)
      if (p.person == 2 || p.person == 3)
        for (const auto& [a, b] : p.negative_ranges.back())
          for (int f = a; f <= b; ++f) k += f >= 50;
    return k;
  };
  std::printf("accuracy %.4f with, %.4f without; persons 2 and 3 negative from frame 50: %d with, %d without\n",
              with.combined.accuracy, without.combined.accuracy, negatives(with), negatives(without));
  // Both runs repair once, in different cameras (the scene catches the rule).
  EXPECT_EQ(swap_cameras(with_run), std::vector<int>{0});
  EXPECT_EQ(swap_cameras(without_run), std::vector<int>{1});
  // Measured 40 with, 100 without (accuracy 0.885 and 0.735).
  EXPECT_LE(negatives(with) * 2, negatives(without));
  EXPECT_GT(with.combined.accuracy, without.combined.accuracy + 0.1);
  EXPECT_EQ(with.combined.jumps, 0);
}

}  // namespace
}  // namespace panopose
