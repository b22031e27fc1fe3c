// Swap repair (ours, TrackerOptions::swap_repair, docs/tracking.md "Swap repair"):
// two people whose labels are exchanged in one camera only get them back from eq.
// 3's pair costs (colour where their clothes differ, the height agreement where not).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/core/error.h"
#include "engine/track/track_project.h"
#include "track_test_util.h"

namespace panopose {
namespace {

using test::Hsv;
using test::MakeBedTracker;

// Two people dressed alike walk straight away from camera a, 6 degrees apart in its
// view (4 and 7 m away at first), so camera a sees them side by side at a steady
// azimuth each while camera b sees them move across.
BedSequence TwoAlongCameraA(int frames, bool alike = false) {
  BedScene s = MakeBedPreset("occluded-crate");
  s.rig.width = 960;
  s.rig.height = 480;
  s.frames = frames;
  s.boxes.clear();
  s.people.clear();
  s.noise.miss_prob = 0;
  s.noise.false_positive_prob = 0;
  const Eigen::Vector2d cam_a(-0.5 * s.rig.baseline_m, 0.0);
  const cv::Vec3b skin = Hsv(25, 110, 200), legs = Hsv(30, 80, 90), shoes = Hsv(20, 60, 40);
  const cv::Vec3b tops[2] = {Hsv(0, 200, 190), Hsv(220, 170, 160)};
  const double az[2] = {50.0, 58.0}, start[2] = {3.0, 8.0};
  for (int p = 0; p < 2; ++p) {
    const double a = az[p] * M_PI / 180.0;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    BedPerson b;
    b.id = p;
    b.bands = {skin, tops[alike ? 0 : p], legs, shoes};
    b.waypoints = {cam_a + start[p] * dir, cam_a + (start[p] + 8.0) * dir};
    b.closed = false;
    b.speed_mps = 0.6;
    s.people.push_back(b);
  }
  return RenderBed(s);
}

int SegmentOf(const BedSequence& seq, int c, int n, int person) {
  const auto& gt = seq.truth[c][n].segment_person;
  for (size_t k = 0; k < gt.size(); ++k)
    if (gt[k] == person) return static_cast<int>(k);
  return -1;
}

// Seeds at frame 0 that give camera a the wrong labels: track 0 = (a: person 1,
// b: person 0), track 1 = (a: person 0, b: person 1).
std::vector<Edit> ExchangedSeeds(const BedSequence& seq) {
  std::vector<Edit> seeds;
  for (int p = 0; p < 2; ++p) {
    Edit a;
    a.kind = EditKind::kSeed;
    a.camera = seq.detections[0].camera;
    a.segment = SegmentOf(seq, 0, 0, 1 - p);
    a.person = p;
    Edit b = a;
    b.camera = seq.detections[1].camera;
    b.segment = SegmentOf(seq, 1, 0, p);
    EXPECT_GE(a.segment, 0);
    EXPECT_GE(b.segment, 0);
    seeds.push_back(a);
    seeds.push_back(b);
  }
  return seeds;
}

// The repairs of kind k the run reports.
std::vector<TrackRepair> RepairsOf(const TrackResult& r, TrackRepair::Kind k) {
  std::vector<TrackRepair> out;
  for (const TrackFrame& f : r.frames)
    for (const TrackRepair& x : f.repairs)
      if (x.kind == k) out.push_back(x);
  return out;
}

// Frames of [from, to) in which both cameras give each of the two people one track.
int Consistent(const BedSequence& seq, const TrackResult& r, int from, int to) {
  int consistent = 0;
  for (int n = from; n < to; ++n) {
    bool ok = true;
    for (int p = 0; p < 2; ++p) {
      const int sa = SegmentOf(seq, 0, n, p), sb = SegmentOf(seq, 1, n, p);
      ok = ok && sa >= 0 && sb >= 0 && r.frames[n].segment_person[0][sa] >= 0 &&
           r.frames[n].segment_person[0][sa] == r.frames[n].segment_person[1][sb];
    }
    consistent += ok;
  }
  return consistent;
}

// Dressed alike, eq. 3's colour cannot tell the exchanged pairs from the right ones;
// the height agreement (MatchSettings::phi_height) can (3 and 8 m away, each
// exchanged pair implies two different heights), and the swap repair acts on it.
// The transfer (TrackerOptions::swap_repair_transfer) repairs it sooner, without the
// height agreement too: whenever the far person's small segment drops out of a pair
// in one camera, the two tracks are one-sided and eq. 5's scale alone decides.
TEST(TrackerSwapRepair, LookAlikesAreRepairedThroughTheHeightAgreement) {
  const int frames = 180;
  const BedSequence seq = TwoAlongCameraA(frames, /*alike=*/true);
  const std::vector<Edit> seeds = ExchangedSeeds(seq);
  int transfers = 0;
  auto run = [&](double phi_height, bool transfer) {
    TrackerOptions o;
    o.match.phi_height = phi_height;
    o.swap_repair_transfer = transfer;
    Tracker t = MakeBedTracker(seq, o);
    const TrackResult r = t.Run(seeds);
    if (transfer) transfers += static_cast<int>(RepairsOf(r, TrackRepair::Kind::kTransfer).size());
    else EXPECT_TRUE(RepairsOf(r, TrackRepair::Kind::kTransfer).empty());
    return Consistent(seq, r, frames / 2, frames);
  };
  const double phi = TrackerOptions{}.match.phi_height;
  const int neither = run(0.0, false), height = run(phi, false), transfer = run(0.0, true), both = run(phi, true);
  std::printf("look-alikes: frames %d-%d with both cameras agreeing: %d with neither the height agreement nor "
              "the transfer, %d with the height agreement, %d with the transfer, %d with both\n",
              frames / 2, frames - 1, neither, height, transfer, both);
  EXPECT_LE(neither, frames / 20);
  // Measured 53 of 90: the swap comes at frame ~65, and afterwards the far person's
  // small segments are sometimes dropped from a pair or start a second track (as
  // with distinct clothes, below).
  EXPECT_GE(height, frames / 4);
  // Measured 78 and 78: the transfer comes at frame ~47.
  EXPECT_GE(transfer, frames / 2 * 3 / 4);
  EXPECT_GE(both, frames / 2 * 3 / 4);
  EXPECT_GE(transfers, 2) << "each run with the transfer should report it";
}

TEST(TrackerSwapRepair, LabelsExchangedInOneCameraAreExchangedBack) {
  const int frames = 120;
  const BedSequence seq = TwoAlongCameraA(frames);
  const std::vector<Edit> seeds = ExchangedSeeds(seq);
  // Frames of the last half (a repair needs votes) in which both cameras give each
  // person one track, and those in which the near person (the steadier one: the far
  // one's small segments sometimes start a second track) has their seeded track 0
  // in both cameras.
  std::vector<TrackRepair> swaps;
  auto run = [&](bool repair, int* near_kept) {
    TrackerOptions o;
    o.swap_repair = repair;
    Tracker t = MakeBedTracker(seq, o);
    const TrackResult r = t.Run(seeds);
    if (repair) swaps = RepairsOf(r, TrackRepair::Kind::kSwap);
    else EXPECT_TRUE(RepairsOf(r, TrackRepair::Kind::kSwap).empty());
    *near_kept = 0;
    for (int n = frames / 2; n < frames; ++n) {
      const int sa = SegmentOf(seq, 0, n, 0), sb = SegmentOf(seq, 1, n, 0);
      *near_kept += sa >= 0 && sb >= 0 && r.frames[n].segment_person[0][sa] == 0 &&
                    r.frames[n].segment_person[1][sb] == 0;
    }
    return Consistent(seq, r, frames / 2, frames);
  };
  int near_off = 0, near_on = 0;
  const int off = run(false, &near_off), on = run(true, &near_on);
  std::printf("swap repair: frames %d-%d with both cameras agreeing: %d without, %d with; near person on "
              "track 0 in both: %d / %d\n", frames / 2, frames - 1, off, on, near_off, near_on);
  EXPECT_LE(off, frames / 10) << "without the repair the exchanged labels should persist";
  EXPECT_GE(on, frames / 2 * 3 / 4);
  // The repair exchanged camera a's labels (the camera where the two stand at
  // nearly one azimuth), not camera b's: the near person keeps seeded track 0.
  EXPECT_EQ(near_off, 0);
  EXPECT_GE(near_on, frames / 2 * 4 / 5);
  // The run reports the swap: camera a, tracks 0 and 1.
  ASSERT_FALSE(swaps.empty());
  EXPECT_EQ(swaps[0].camera, 0);
  EXPECT_EQ(swaps[0].a, 0);
  EXPECT_EQ(swaps[0].b, 1);
}

// The tracks file keeps the repairs (kind, camera by name, ids), and a bad one is an
// error naming the entry.
TEST(TrackerSwapRepair, RepairsAreWrittenToTheTracksFile) {
  TrackResult r;
  r.frames.resize(3);
  r.frames[1].repairs.push_back({TrackRepair::Kind::kSwap, 0, 2, 5});
  r.frames[2].repairs.push_back({TrackRepair::Kind::kTransfer, 1, 4, 1});
  r.frames[2].repairs.push_back({TrackRepair::Kind::kMerge, -1, 3, 7});  // both cameras
  const Json j = TracksToJson({"left", "right"}, r);
  EXPECT_TRUE(j["frames"][2]["repairs"][1]["camera"].is_null());
  EXPECT_EQ(j["frames"][2]["repairs"][1]["kind"], "merge");
  EXPECT_FALSE(j["frames"][0].contains("repairs"));
  EXPECT_EQ(j["frames"][1]["repairs"][0]["kind"], "swap");
  EXPECT_EQ(j["frames"][2]["repairs"][0]["camera"], "right");
  const TracksFile back = TracksFromJson(JsonCursor(j, "t.json"));
  ASSERT_EQ(back.result.frames.size(), 3u);
  ASSERT_EQ(back.result.frames[2].repairs.size(), 2u);
  const TrackRepair& m = back.result.frames[2].repairs[1];
  EXPECT_EQ(m.kind, TrackRepair::Kind::kMerge);
  EXPECT_EQ(m.camera, -1);
  EXPECT_EQ(m.a, 3);
  EXPECT_EQ(m.b, 7);
  const TrackRepair& t = back.result.frames[2].repairs[0];
  EXPECT_EQ(t.kind, TrackRepair::Kind::kTransfer);
  EXPECT_EQ(t.camera, 1);
  EXPECT_EQ(t.a, 4);
  EXPECT_EQ(t.b, 1);
  // A bad camera of repair k in frame f is an error naming the entry.
  auto expect_error = [&](int f, int k, const std::string& camera, const std::string& message) {
    Json bad = j;
    bad["frames"][f]["repairs"][k]["camera"] = camera;
    try {
      TracksFromJson(JsonCursor(bad, "t.json"));
      ADD_FAILURE() << camera;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_error(1, 0, "middle", "t.json: /frames/1/repairs/0/camera: not one of the file's cameras");
  expect_error(2, 1, "left", "t.json: /frames/2/repairs/1/camera: a merge names no camera");
}

// People who are where their labels say get no repair: the tracker's labels on the
// same scene without wrong seeds are the same with and without it.
TEST(TrackerSwapRepair, RightLabelsAreLeftAlone) {
  const BedSequence seq = TwoAlongCameraA(120);
  TrackerOptions on, off;
  off.swap_repair = false;
  Tracker a = MakeBedTracker(seq, on), b = MakeBedTracker(seq, off);
  const TrackResult ra = a.Run({}), rb = b.Run({});
  ASSERT_EQ(ra.frames.size(), rb.frames.size());
  for (size_t n = 0; n < ra.frames.size(); ++n)
    for (int c = 0; c < 2; ++c) ASSERT_EQ(ra.frames[n].segment_person[c], rb.frames[n].segment_person[c]) << n;
}

}  // namespace
}  // namespace panopose
