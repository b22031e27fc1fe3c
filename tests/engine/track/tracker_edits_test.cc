// User constraints as hard constraints, and re-propagation from the edited frame.
#include <array>

#include <gtest/gtest.h>

#include "engine/track/tracker.h"
#include "track_test_util.h"

namespace panopose {
namespace {

using test::MakeBedTracker;

const BedSequence& Seq() {
  static const BedSequence seq = [] {
    BedScene s = MakeBedPreset("double-square-8");
    s.rig.width = 960;
    s.rig.height = 480;
    s.frames = 120;
    return RenderBed(s);
  }();
  return seq;
}

// The tracked id on ground-truth person p in camera c at frame n (-1 none).
int IdOn(const BedSequence& seq, const TrackResult& r, int c, int n, int p) {
  const auto& gt = seq.truth[c][n].segment_person;
  for (size_t s = 0; s < gt.size(); ++s)
    if (gt[s] == p) return r.frames[n].segment_person[c][s];
  return -2;  // not detected
}
int SegmentOf(const BedSequence& seq, int c, int n, int p) {
  const auto& gt = seq.truth[c][n].segment_person;
  for (size_t s = 0; s < gt.size(); ++s)
    if (gt[s] == p) return static_cast<int>(s);
  return -1;
}
// A frame where person p is detected in camera c, at or after n.
int DetectedFrom(const BedSequence& seq, int c, int n, int p) {
  while (SegmentOf(seq, c, n, p) < 0) ++n;
  return n;
}

Edit Make(EditKind k, int frame, int person, int other = -1) {
  Edit e;
  e.kind = k;
  e.frame = frame;
  e.person = person;
  e.other_person = other;
  return e;
}

TEST(TrackerEdits, SeedNamesAPersonAndPropagates) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  const int n = DetectedFrom(seq, 0, 0, 1);
  Edit e = Make(EditKind::kSeed, n, 42);
  e.camera = seq.detections[0].camera;
  e.segment = SegmentOf(seq, 0, n, 1);
  const TrackResult& r = t.Run({e});
  EXPECT_EQ(IdOn(seq, r, 0, n, 1), 42);
  // Later frames: person 1 carries id 42 in both cameras (nearly always).
  int detected = 0, named = 0;
  for (int k = n + 1; k < 120; ++k)
    for (int c = 0; c < 2; ++c) {
      const int id = IdOn(seq, r, c, k, 1);
      if (id == -2) continue;
      ++detected;
      named += id == 42;
    }
  EXPECT_GE(named, 0.9 * detected) << named << " of " << detected;
}

TEST(TrackerEdits, SwapFromFrameExchangesIdentities) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  const TrackResult before = t.Run({});
  const int n = DetectedFrom(seq, 0, 50, 0);
  const int id0 = IdOn(seq, before, 0, n, 0);
  const int m = DetectedFrom(seq, 0, n, 1);
  const int id1 = IdOn(seq, before, 0, m, 1);
  ASSERT_GE(id0, 0);
  ASSERT_GE(id1, 0);
  ASSERT_NE(id0, id1);
  t.Update({Make(EditKind::kSwap, 50, id0, id1)});
  const TrackResult& after = t.result();
  EXPECT_EQ(IdOn(seq, after, 0, n, 0), id1);
  EXPECT_EQ(IdOn(seq, after, 0, m, 1), id0);
  // Before the edit nothing changed.
  for (int k = 0; k < 50; ++k)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(after.frames[k].segment_person[c], before.frames[k].segment_person[c]);
  EXPECT_EQ(t.frames_processed_last(), 120 - 50);
}

TEST(TrackerEdits, ProgressPerFrameAndCancelThenResume) {
  const BedSequence& seq = Seq();
  Tracker reference = MakeBedTracker(seq);
  const TrackResult before = reference.Run({});
  const int n = DetectedFrom(seq, 0, 50, 0);
  const int id0 = IdOn(seq, before, 0, n, 0);
  const int m = DetectedFrom(seq, 0, n, 1);
  const int id1 = IdOn(seq, before, 0, m, 1);
  ASSERT_NE(id0, id1);
  const std::vector<Edit> edits = {Make(EditKind::kSwap, 50, id0, id1)};
  reference.Update(edits);
  const TrackResult expected = reference.result();

  Tracker t = MakeBedTracker(seq);
  std::vector<std::pair<int, int>> calls;
  t.SetProgress([&](int done, int total) {
    calls.emplace_back(done, total);
    return true;
  });
  t.Run({});
  // Two sweeps: the frames, then the backward fill's reversed run (computed once; the
  // re-tracks below reuse it).
  ASSERT_EQ(calls.size(), 240u);
  EXPECT_EQ(calls.front(), std::make_pair(1, 120));
  EXPECT_EQ(calls[119], std::make_pair(120, 120));
  EXPECT_EQ(calls[120], std::make_pair(1, 120));
  EXPECT_EQ(calls.back(), std::make_pair(120, 120));
  EXPECT_FALSE(t.cancelled());
  // Stop the re-track after 10 of its 70 frames: incomplete, flagged.
  calls.clear();
  t.SetProgress([&](int done, int total) {
    calls.emplace_back(done, total);
    return done < 10;
  });
  t.Update(edits);
  EXPECT_TRUE(t.cancelled());
  ASSERT_EQ(calls.size(), 10u);
  EXPECT_EQ(calls.back(), std::make_pair(10, 70));
  EXPECT_EQ(t.frames_processed_last(), 10);
  // The same edits again finish the stopped run from where it stopped: the result
  // equals an uninterrupted re-track.
  t.SetProgress({});
  t.Update(edits);
  EXPECT_FALSE(t.cancelled());
  EXPECT_EQ(t.frames_processed_last(), 61);
  for (int k = 0; k < 120; ++k)
    for (int c = 0; c < 2; ++c)
      ASSERT_EQ(t.result().frames[k].segment_person[c], expected.frames[k].segment_person[c]) << k;
}

TEST(TrackerEdits, SplitAndMerge) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  const TrackResult before = t.Run({});
  const int n = DetectedFrom(seq, 0, 60, 0);
  const int id0 = IdOn(seq, before, 0, n, 0);
  t.Update({Make(EditKind::kSplit, 60, id0, 77)});
  EXPECT_EQ(IdOn(seq, t.result(), 0, n, 0), 77);
  for (int k = 0; k < 60; ++k) EXPECT_EQ(t.result().frames[k].segment_person[0], before.frames[k].segment_person[0]);
  // Merging 77 back into id0 from frame 60 restores the original identity.
  t.Update({Make(EditKind::kSplit, 60, id0, 77), Make(EditKind::kMerge, 60, id0, 77)});
  EXPECT_EQ(IdOn(seq, t.result(), 0, n, 0), id0);
}

TEST(TrackerEdits, OccludedMeansAbsentAndKeepsTheIdentity) {
  // Person 0 really is hidden over frames 30..45 (its segments removed) and the
  // user says so: the id is never used in that range and comes back afterwards.
  BedSequence seq = Seq();
  for (int k = 30; k <= 45; ++k)
    for (int c = 0; c < 2; ++c) {
      auto& gt = seq.truth[c][k].segment_person;
      for (size_t s = gt.size(); s-- > 0;)
        if (gt[s] == 0) {
          gt.erase(gt.begin() + s);
          seq.features.cam[c][k].erase(seq.features.cam[c][k].begin() + s);
        }
    }
  Tracker t = MakeBedTracker(seq);
  const TrackResult before = t.Run({});
  const int n = DetectedFrom(seq, 0, 25, 0);
  const int id0 = IdOn(seq, before, 0, n, 0);
  ASSERT_GE(id0, 0);
  Edit occ = Make(EditKind::kOccluded, 30, id0);
  occ.frame_end = 45;
  t.Update({occ});
  for (int k = 30; k <= 45; ++k)
    for (int c = 0; c < 2; ++c)
      for (int id : t.result().frames[k].segment_person[c]) EXPECT_NE(id, id0) << "frame " << k;
  const int after = DetectedFrom(seq, 0, 60, 0);
  EXPECT_EQ(IdOn(seq, t.result(), 0, after, 0), id0);
}

TEST(TrackerEdits, ReassignForcesTheSegment) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  const TrackResult before = t.Run({});
  const int n = DetectedFrom(seq, 1, 70, 2);
  const int id0 = IdOn(seq, before, 0, DetectedFrom(seq, 0, 70, 0), 0);
  Edit e = Make(EditKind::kReassign, n, id0);
  e.camera = seq.detections[1].camera;
  e.segment = SegmentOf(seq, 1, n, 2);
  t.Update({e});
  EXPECT_EQ(IdOn(seq, t.result(), 1, n, 2), id0);
}

TEST(TrackerEdits, RetrackCostIsProportionalToFramesAfterTheEdit) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  t.Run({});
  EXPECT_EQ(t.frames_processed_last(), 120);
  const std::vector<Edit> edits = {Make(EditKind::kSwap, 100, 0, 1)};
  EXPECT_EQ(t.Update(edits), 100);
  EXPECT_EQ(t.frames_processed_last(), 20);
  EXPECT_EQ(t.Update(edits), 120);  // unchanged list: nothing to do
  EXPECT_EQ(t.frames_processed_last(), 0);
  // Removing the edit re-runs from 100 again and restores the first result.
  Tracker fresh = MakeBedTracker(seq);
  const TrackResult ref = fresh.Run({});
  t.Update({});
  EXPECT_EQ(t.frames_processed_last(), 20);
  for (size_t n = 0; n < ref.frames.size(); ++n)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(t.result().frames[n].segment_person[c], ref.frames[n].segment_person[c]);
  // Incremental == full run with the same edits.
  t.Update(edits);
  Tracker full = MakeBedTracker(seq);
  const TrackResult& fr = full.Run(edits);
  for (size_t n = 0; n < fr.frames.size(); ++n)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(t.result().frames[n].segment_person[c], fr.frames[n].segment_person[c]);
}

// The duplicate merge (TrackerOptions::merge_duplicates) never renames an identity
// the user gave. At 960 columns outdoor-2 gives a person a duplicate track; seeding
// that duplicate's segment as a new person 42 at its birth frame leaves the older
// track lost nearby, and the merge that follows must keep 42, not the older id.
TEST(TrackerEdits, TheDuplicateMergeKeepsTheIdentityASeedGave) {
  BedScene sc = MakeBedPreset("outdoor-2");
  sc.rig.width = 960;
  sc.rig.height = 480;
  sc.frames = 150;
  const BedSequence seq = RenderBed(sc);
  TrackerOptions off;
  off.merge_duplicates = false;
  Tracker plain = MakeBedTracker(seq, off);
  const TrackResult& r0 = plain.Run({});
  // The first frame where camera 0 shows an id beyond the first two people's.
  int n = -1, seg = -1;
  for (int f = 0; f < static_cast<int>(r0.frames.size()) && n < 0; ++f) {
    const auto& sp = r0.frames[f].segment_person[0];
    for (size_t s = 0; s < sp.size(); ++s)
      if (sp[s] >= 2 && seq.truth[0][f].segment_person[s] >= 0) {
        n = f;
        seg = static_cast<int>(s);
        break;
      }
  }
  ASSERT_GE(n, 0) << "no duplicate was born: the bed changed";
  const int person = seq.truth[0][n].segment_person[seg];
  Edit e = Make(EditKind::kSeed, n, 42);
  e.camera = seq.detections[0].camera;
  e.segment = seg;
  Tracker t = MakeBedTracker(seq);
  const TrackResult& r = t.Run({e});
  int on42 = 0, seen = 0;
  for (int f = n; f < std::min(n + 30, static_cast<int>(r.frames.size())); ++f)
    for (int c = 0; c < 2; ++c) {
      const int id = IdOn(seq, r, c, f, person);
      if (id < 0) continue;
      ++seen;
      on42 += id == 42;
    }
  ASSERT_GT(seen, 20);
  EXPECT_GE(on42, seen - 2) << "the seeded identity was renamed: " << on42 << " of " << seen;
}

TEST(TrackerEdits, BadEditsAreClearErrors) {
  const BedSequence& seq = Seq();
  Tracker t = MakeBedTracker(seq);
  Edit e = Make(EditKind::kSeed, 5, 3);
  e.camera = seq.detections[0].camera;
  e.segment = 99;
  try {
    t.Run({e});
    FAIL();
  } catch (const std::exception& ex) {
    EXPECT_NE(std::string(ex.what()).find("segment 99 does not exist"), std::string::npos) << ex.what();
  }
  e.segment = 0;
  e.camera = "nope";
  EXPECT_THROW(t.Run({e}), std::exception);
  EXPECT_THROW(t.Run({Make(EditKind::kSwap, 500, 0, 1)}), std::exception);
  EXPECT_THROW(t.Run({Make(EditKind::kSwap, 5, 1, 1)}), std::exception);
}


// A seed in one camera names the person in the other camera too (its partner in the
// frame's inter-camera set). Person 1's track is marked occluded in camera a for a
// few frames, so the seed on person 1's camera-a segment starts a new track, with no
// history in camera b: with seed_partner it takes person 1's camera-b segment at
// once; without, person 1's old track keeps it.
TEST(TrackerEdits, ASeedInOneCameraNamesThePersonInTheOther) {
  const BedSequence& seq = Seq();
  int m = 60;
  while (SegmentOf(seq, 0, m, 1) < 0 || SegmentOf(seq, 1, m, 1) < 0) ++m;
  ASSERT_LT(m, 120);
  std::array<int, 2> on_b{};
  for (const bool partner : {true, false}) {
    TrackerOptions o;
    o.seed_partner = partner;
    Tracker t = MakeBedTracker(seq, o);
    const TrackResult before = t.Run({});
    const int id1 = IdOn(seq, before, 0, m, 1);
    ASSERT_GE(id1, 0);
    ASSERT_EQ(IdOn(seq, before, 1, m, 1), id1);
    Edit hidden = Make(EditKind::kOccluded, m - 3, id1);
    hidden.frame_end = m;
    hidden.camera = seq.detections[0].camera;
    Edit seed = Make(EditKind::kSeed, m, 42);
    seed.camera = seq.detections[0].camera;
    seed.segment = SegmentOf(seq, 0, m, 1);
    const TrackResult& r = t.Run({hidden, seed});
    ASSERT_EQ(IdOn(seq, r, 0, m, 1), 42);
    on_b[partner] = IdOn(seq, r, 1, m, 1);
  }
  EXPECT_EQ(on_b[1], 42) << "the seed's partner in camera b";
  EXPECT_NE(on_b[0], 42) << "without seed_partner the scene does not need it: the test shows nothing";
}

}  // namespace
}  // namespace panopose
