// Re-identification (ours, docs/tracking.md "Re-identification"): eq. 3's full colour
// model against each track's first appearance, where eq. 6 only has position.
#include <gtest/gtest.h>

#include "track_test_util.h"

namespace panopose {
namespace {

using test::Hsv;
using test::MakeBedTracker;

// A (red top) walks along y = 4 m and vanishes from both cameras at frame 60; a
// stranger C (green top) steps in at frame 100 and stands where A's track expects A
// (a track predicts at most one second of motion); A comes back at frame 150,
// 2.4 m further on.
struct Scene {
  BedSequence seq;
  static constexpr int kGone = 60, kStranger = 100, kBack = 150, kFrames = 240;
};

Scene MakeScene() {
  BedScene s = MakeBedPreset("occluded-crate");
  s.rig.width = 960;
  s.rig.height = 480;
  s.frames = Scene::kFrames;
  s.boxes.clear();
  s.people.clear();
  const cv::Vec3b skin = Hsv(25, 110, 200), shoes = Hsv(20, 60, 40);
  BedPerson a;
  a.id = 0;
  a.bands = {skin, Hsv(0, 200, 190), Hsv(220, 150, 90), shoes};
  a.waypoints = {{-2.0 - 1.2 * 2.0, 4.0}, {15.0, 4.0}};
  a.closed = false;
  a.speed_mps = 1.2;
  BedPerson c;
  c.id = 1;
  c.bands = {skin, Hsv(120, 180, 170), Hsv(40, 90, 150), shoes};
  c.waypoints = {{-0.8, 4.0}};
  c.speed_mps = 0;
  s.people = {a, c};
  s.noise.miss_prob = 0;
  s.noise.false_positive_prob = 0;
  Scene t;
  t.seq = RenderBed(s);
  for (int cam = 0; cam < 2; ++cam)
    for (int n = 0; n < Scene::kBack; ++n) {
      auto& gt = t.seq.truth[cam][n].segment_person;
      auto& f = t.seq.features.cam[cam][n];
      for (int k = static_cast<int>(gt.size()) - 1; k >= 0; --k) {
        const bool hide = (gt[k] == 0 && n >= Scene::kGone) || (gt[k] == 1 && n < Scene::kStranger);
        if (!hide) continue;
        gt.erase(gt.begin() + k);
        f.erase(f.begin() + k);
      }
    }
  return t;
}

// The track id on person p's segment in camera c at frame n (-2: no segment).
int IdOn(const Scene& t, const TrackResult& r, int c, int n, int p) {
  const auto& gt = t.seq.truth[c][n].segment_person;
  for (size_t k = 0; k < gt.size(); ++k)
    if (gt[k] == p) return r.frames[n].segment_person[c][k];
  return -2;
}

TEST(TrackerReid, AStrangerWhereALostPersonWasExpectedIsNotThatPerson) {
  const Scene t = MakeScene();
  Tracker tracker = MakeBedTracker(t.seq);
  const TrackResult& r = tracker.Run({});
  const int id_a = IdOn(t, r, 0, 50, 0);
  ASSERT_GE(id_a, 0);
  ASSERT_EQ(IdOn(t, r, 1, 50, 0), id_a);
  const int id_c = IdOn(t, r, 0, Scene::kStranger + 5, 1);
  EXPECT_GE(id_c, 0);
  EXPECT_NE(id_c, id_a);
  for (int c = 0; c < 2; ++c) {
    for (int n = Scene::kStranger + 5; n < Scene::kFrames; n += 5) EXPECT_EQ(IdOn(t, r, c, n, 1), id_c) << c << " " << n;
    // A is re-identified when it comes back (lost in both cameras for 90 frames).
    for (int n = Scene::kBack + 5; n < Scene::kFrames; n += 5) EXPECT_EQ(IdOn(t, r, c, n, 0), id_a) << c << " " << n;
  }
}

TEST(TrackerReid, WithoutItThePositionGatedRecoveryHandsTheStrangerTheLostTrack) {
  // The ablation: eq. 6 rejects the stranger on appearance, but the recovery pass
  // (gated on position only) then gives it A's track.
  const Scene t = MakeScene();
  TrackerOptions o;
  o.reid = false;
  Tracker tracker = MakeBedTracker(t.seq, o);
  const TrackResult& r = tracker.Run({});
  const int id_a = IdOn(t, r, 0, 50, 0);
  ASSERT_GE(id_a, 0);
  EXPECT_EQ(IdOn(t, r, 0, Scene::kStranger + 5, 1), id_a);
}

}  // namespace
}  // namespace panopose

namespace panopose {
namespace {

TEST(TrackerReid, CalibrationTellsDistinctClothesFromLookAlikes) {
  BedScene distinct = MakeBedPreset("random-walk");
  distinct.frames = 120;
  const BedSequence a = RenderBed(distinct);
  const ReidCalibration ca = CalibrateReid(a.features, AppearanceSettings{});
  EXPECT_GT(ca.same_pairs, 50);
  EXPECT_GT(ca.different_pairs, 50);
  EXPECT_GT(ca.separation, 0.8);
  EXPECT_TRUE(ca.informative);
  // The same walks, everyone in the same clothes: colour cannot tell them apart.
  BedScene alike = distinct;
  for (BedPerson& p : alike.people) p.bands = alike.people[0].bands;
  const BedSequence b = RenderBed(alike);
  const ReidCalibration cb = CalibrateReid(b.features, AppearanceSettings{});
  EXPECT_LT(cb.separation, 0.8);
  EXPECT_FALSE(cb.informative);
  // The tracker applies it: with look-alikes it behaves as without re-identification.
  Tracker on = test::MakeBedTracker(b);
  EXPECT_FALSE(on.reid_calibration().informative);
  TrackerOptions off_options;
  off_options.reid = false;
  Tracker off = test::MakeBedTracker(b, off_options);
  const TrackResult& r_on = on.Run({});
  const TrackResult& r_off = off.Run({});
  for (size_t n = 0; n < r_on.frames.size(); ++n)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(r_on.frames[n].segment_person[c], r_off.frames[n].segment_person[c]) << n;
}

}  // namespace
}  // namespace panopose
