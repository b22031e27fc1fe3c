#include "engine/track/tracker.h"

#include <set>

#include <gtest/gtest.h>

#include "engine/core/angles.h"

#include "track_test_util.h"

namespace panopose {
namespace {

using test::BedEvalInput;
using test::MakeBedTracker;

BedScene Small(BedScene s, int frames) {
  s.rig.width = 960;
  s.rig.height = 480;
  s.frames = frames;
  return s;
}

TEST(Tracker, OnePersonBehindACrateKeepsItsIdentity) {
  const BedSequence seq = RenderBed(Small(MakeBedPreset("occluded-crate"), 200));
  Tracker tracker = MakeBedTracker(seq);
  const TrackEvalReport r = EvaluateTracking(BedEvalInput(seq, tracker.Run({})));
  EXPECT_GE(r.combined.accuracy, 0.97) << FormatTrackEvalTable(r);
  EXPECT_EQ(r.combined.jumps, 0);
  EXPECT_LE(r.combined.id_switches, 1);
}

TEST(Tracker, WalkingRoundTheBackOfTheCamerasCrossesTheSeam) {
  // One person on a circle round camera b: it crosses camera b's seam (behind it).
  BedScene s = Small(MakeBedPreset("occluded-crate"), 240);
  s.boxes.clear();
  s.people[0].waypoints.clear();
  for (int k = 0; k < 16; ++k)
    s.people[0].waypoints.push_back(Eigen::Vector2d(1.8 + 2.2 * std::cos(k * kPi / 8), 2.2 * std::sin(k * kPi / 8)));
  s.people[0].closed = true;
  s.people[0].start_m = 5.0;
  const BedSequence seq = RenderBed(s);
  bool crossed = false;
  for (const auto& f : seq.features.cam[1])
    for (const auto& sf : f) crossed = crossed || std::fabs(sf.stats.theta) > DegToRad(170);
  ASSERT_TRUE(crossed);
  Tracker tracker = MakeBedTracker(seq);
  const TrackEvalReport r = EvaluateTracking(BedEvalInput(seq, tracker.Run({})));
  EXPECT_GE(r.combined.accuracy, 0.97) << FormatTrackEvalTable(r);
  EXPECT_EQ(r.combined.id_switches, 0);
  // The nearest-centroid baseline without wraparound loses the person at the seam.
  TrackerOptions base;
  base.nearest_centroid_baseline = true;
  Tracker baseline = MakeBedTracker(seq, base);
  const TrackEvalReport rb = EvaluateTracking(BedEvalInput(seq, baseline.Run({})));
  EXPECT_LT(rb.combined.accuracy, r.combined.accuracy);
  EXPECT_GT(rb.combined.id_switches + rb.combined.misses, r.combined.id_switches + r.combined.misses);
}

TEST(Tracker, ReportsTheCostTermsOfEachAssociation) {
  const BedSequence seq = RenderBed(Small(MakeBedPreset("occluded-crate"), 60));
  Tracker tracker = MakeBedTracker(seq);
  const TrackResult& res = tracker.Run({});
  ASSERT_FALSE(res.frames.empty());
  // Frame 0: people are born, nothing to compare against.
  for (const TrackedPerson& p : res.frames[0].people) {
    EXPECT_EQ(p.terms.temporal[0], -1);
    EXPECT_EQ(p.terms.temporal[1], -1);
  }
  int both = 0;
  const TrackSettings ts;
  for (size_t n = 1; n < res.frames.size(); ++n)
    for (const TrackedPerson& p : res.frames[n].people) {
      for (int c = 0; c < 2; ++c) {
        if (p.segment[c] < 0) {
          EXPECT_EQ(p.terms.temporal[c], -1) << n;
          continue;
        }
        if (p.terms.temporal[c] < 0) continue;  // first sighting in this camera
        // eq. 6's F is the sum of its weighted parts (no widening after a seen frame).
        const double parts = p.terms.app_prev[c] + p.terms.app_first[c] + ts.phi_d * p.terms.height[c] +
                             ts.phi_a * p.terms.azimuth[c];
        EXPECT_LE(p.terms.temporal[c], parts + 1e-9) << n;
        EXPECT_GE(p.terms.height[c], 0);
        EXPECT_GE(p.terms.azimuth[c], 0);
      }
      if (p.segment[0] >= 0 && p.segment[1] >= 0 && p.terms.pair >= 0) {
        ++both;
        EXPECT_NEAR(p.terms.pair,
                    p.terms.pair_colour + p.terms.pair_scale + p.terms.pair_height + p.terms.pair_extent, 1e-9);
      }
    }
  EXPECT_GT(both, 20) << "the person is seen by both cameras in most frames";
}

TEST(Tracker, FourPeopleRandomWalk) {
  const BedSequence seq = RenderBed(Small(MakeBedPreset("random-walk"), 300));
  Tracker tracker = MakeBedTracker(seq);
  const TrackEvalReport r = EvaluateTracking(BedEvalInput(seq, tracker.Run({})));
  EXPECT_GE(r.combined.accuracy, 0.95) << FormatTrackEvalTable(r);
  EXPECT_GE(r.combined.idf1, 0.9);
}

// Duplicate merge (TrackerOptions::merge_duplicates): at 960 columns the outdoor
// people are a few dozen pixels tall and a missed pairing gives birth to a second
// track on a person whose own track is still predicted there; the person's
// sightings then alternate between the two tracks frame by frame (outdoor-2: 62 %
// without the merge). The two are never seen in one camera together and stand at
// one floor point: the merge keeps one track, under the older identity.
TEST(Tracker, ADuplicateTrackOnOnePersonIsMergedIntoTheOlderOne) {
  const BedSequence seq = RenderBed(Small(MakeBedPreset("outdoor-2"), 150));
  TrackerOptions off;
  off.merge_duplicates = false;
  Tracker with = MakeBedTracker(seq), without = MakeBedTracker(seq, off);
  const TrackResult& rw = with.Run({});
  const TrackEvalReport a = EvaluateTracking(BedEvalInput(seq, rw));
  const TrackEvalReport b = EvaluateTracking(BedEvalInput(seq, without.Run({})));
  EXPECT_GE(a.combined.accuracy, 0.97) << FormatTrackEvalTable(a);
  EXPECT_LT(b.combined.accuracy, a.combined.accuracy - 0.1) << FormatTrackEvalTable(b);
  EXPECT_LT(a.combined.id_switches, b.combined.id_switches);
  // Two people, two identities over the whole run; each merge is reported as an
  // automatic repair (both cameras) naming a kept identity and the retired one.
  std::set<int> ids;
  int merges = 0;
  for (const TrackFrame& f : rw.frames) {
    for (const TrackedPerson& p : f.people) ids.insert(p.id);
    for (const TrackRepair& r : f.repairs) {
      if (r.kind != TrackRepair::Kind::kMerge) continue;
      ++merges;
      EXPECT_EQ(r.camera, -1);
      EXPECT_TRUE(ids.count(r.a)) << r.a;
      EXPECT_NE(r.a, r.b);
    }
  }
  EXPECT_EQ(ids.size(), 2u);
  EXPECT_GT(merges, 0);
}

// The backward fill (TrackerOptions::backward_fill): a person camera b cannot see
// for the first 40 frames has no inter-camera pair there, so the forward run gives
// them a track only from frame 40 and leaves their camera-a segments untracked; the
// backward run meets them from the end and its track, mapped onto the forward one by
// the frames both agree on, labels those segments. No forward label changes.
TEST(TrackerBackwardFill, PersonSeenByOneCameraBeforeTheirFirstPairGetsTheirLaterId) {
  BedSequence seq = RenderBed(Small(MakeBedPreset("occluded-crate"), 120));
  const int hidden = 40;
  int person = -1;
  for (int p : seq.truth[0][0].segment_person)
    if (p >= 0) person = p;
  ASSERT_GE(person, 0);
  for (int n = 0; n < hidden; ++n)  // camera b loses the person's segment
    for (size_t s = seq.features.cam[1][n].size(); s-- > 0;)
      if (seq.truth[1][n].segment_person[s] == person) {
        seq.features.cam[1][n].erase(seq.features.cam[1][n].begin() + s);
        seq.truth[1][n].segment_person.erase(seq.truth[1][n].segment_person.begin() + s);
      }
  auto run = [&](bool fill, int* filled) {
    TrackerOptions o;
    o.backward_fill = fill;
    Tracker t = MakeBedTracker(seq, o);
    TrackResult r = t.Run({});
    *filled = t.backward_filled();
    return r;
  };
  int filled_off = 0, filled_on = 0;
  const TrackResult off = run(false, &filled_off), on = run(true, &filled_on);
  // The person's id once both cameras see them.
  auto id_at = [&](const TrackResult& r, int n) {
    for (size_t s = 0; s < seq.truth[0][n].segment_person.size(); ++s)
      if (seq.truth[0][n].segment_person[s] == person) return r.frames[n].segment_person[0][s];
    return -1;
  };
  int later = -1;
  for (int n = hidden + 5; n < static_cast<int>(off.frames.size()) && later < 0; ++n) later = id_at(off, n);
  ASSERT_GE(later, 0);
  int before_off = 0, before_on = 0;
  for (int n = 0; n < hidden; ++n) {
    before_off += id_at(off, n) == later;
    before_on += id_at(on, n) == later;
  }
  EXPECT_EQ(filled_off, 0);
  EXPECT_GT(filled_on, 0);
  EXPECT_LE(before_off, 5) << "the forward run should not see them before frame " << hidden;
  EXPECT_GE(before_on, hidden - 5) << before_on << " of " << hidden << " frames labelled";
  // Forward labels are kept: every segment the forward run labelled has that label.
  for (size_t n = 0; n < off.frames.size(); ++n)
    for (int c = 0; c < 2; ++c)
      for (size_t s = 0; s < off.frames[n].segment_person[c].size(); ++s)
        if (off.frames[n].segment_person[c][s] >= 0) {
          ASSERT_EQ(on.frames[n].segment_person[c][s], off.frames[n].segment_person[c][s]) << n << " " << c << " " << s;
        }
  std::printf("backward fill: person %d labelled in %d / %d of the first %d frames (forward only: %d); %d segments filled\n",
              person, before_on, hidden, hidden, before_off, filled_on);
}

TEST(Tracker, DifferentFrameCountsBetweenCamerasIsAnError) {
  SequenceFeatures f;
  f.cam[0].resize(3);
  f.cam[1].resize(2);
  const Rig rig = MakeStereo360Rig({});
  EXPECT_THROW(Tracker(rig.cameras[0], rig.cameras[1], &f, {}), std::exception);
}

TEST(Tracker, EmptyFramesAndEmptyMasksAreHandled) {
  BedSequence seq = RenderBed(Small(MakeBedPreset("double-square-8"), 40));
  // Camera b sees nobody in frames 10..14; an empty mask appears in frame 20.
  for (int n = 10; n < 15; ++n) seq.features.cam[1][n].clear();
  seq.features.cam[0][20].push_back(SegmentFeatures{});
  Tracker tracker = MakeBedTracker(seq);
  const TrackResult& r = tracker.Run({});
  ASSERT_EQ(r.frames.size(), 40u);
  EXPECT_TRUE(r.frames[12].segment_person[1].empty());
  EXPECT_EQ(r.frames[20].segment_person[0].back(), -1);  // the empty mask stays untracked
  // Identities survive the one-camera gap.
  std::set<int> ids;
  for (const auto& f : r.frames)
    for (const auto& p : f.people) ids.insert(p.id);
  EXPECT_LE(ids.size(), 4u);
}

}  // namespace
}  // namespace panopose
