#include "engine/eval/track_metrics.h"

#include <gtest/gtest.h>

namespace panopose {
namespace {

TrackEvalFrame F(std::vector<int> gt, std::vector<int> tr, std::vector<int> visible) {
  return {std::move(gt), std::move(tr), std::move(visible)};
}

TEST(TrackMetrics, HandComputedSingleCamera) {
  // Person 0 and 1 over 4 frames. Frame 2: ids swapped (tracks 5 and 6).
  // Frame 3: person 1 visible but undetected, track 6 absent (correctly absent).
  TrackEvalInput in;
  in.cameras = {"a"};
  in.jump_min_frames = 15;
  in.frames = {{F({0, 1}, {5, 6}, {0, 1}), F({1, 0}, {6, 5}, {0, 1}), F({0, 1}, {6, 5}, {0, 1}),
                F({0}, {5}, {0, 1})}};
  const TrackEvalReport r = EvaluateTracking(in);
  // Seeds: person 0 -> 5, person 1 -> 6. Positives: p0 frames 0,1,3 (3); p1 frames 0,1,3 (3).
  EXPECT_NEAR(r.combined.accuracy, 6.0 / 8.0, 1e-12);
  EXPECT_EQ(r.per_camera[0].gt_objects, 8);
  EXPECT_EQ(r.per_camera[0].misses, 1);
  EXPECT_EQ(r.per_camera[0].false_positives, 0);
  // ID switches: frame 2 (both), frame 3 (person 0 back to 5) = 3.
  EXPECT_EQ(r.per_camera[0].id_switches, 3);
  EXPECT_NEAR(r.per_camera[0].mota, 1.0 - 4.0 / 8.0, 1e-12);
  // IDF1: best mapping 0->5 (3 frames), 1->6 (2): IDTP 5; 2*5 / (8 + 7).
  EXPECT_NEAR(r.per_camera[0].idf1, 10.0 / 15.0, 1e-12);
  EXPECT_EQ(r.combined.jumps, 0);
  // Where to look: each person's one negative frame (2), per camera and combined.
  using Ranges = std::vector<std::pair<int, int>>;
  ASSERT_EQ(r.people.size(), 2u);
  EXPECT_EQ(r.people[0].negative_ranges[0], (Ranges{{2, 2}}));
  EXPECT_EQ(r.people[1].negative_ranges[1], (Ranges{{2, 2}}));
  EXPECT_EQ(TrackEvalReportToJson(r)["people"][0]["negative_frames"][1][0][1], 2);
  EXPECT_EQ(FormatNegativeFrames(r), "person 0 (track 5): 1 negative frame in 1 range: 2\nperson 1 (track 6): 1 negative frame in 1 range: 2\n");
}

TEST(TrackMetrics, JumpsAreLongRunsOnAnotherPersonOcclusionsExcluded) {
  TrackEvalInput in;
  in.cameras = {"a"};
  in.jump_min_frames = 3;
  std::vector<TrackEvalFrame> f;
  for (int n = 0; n < 2; ++n) f.push_back(F({0, 1}, {5, 6}, {0, 1}));
  // Track 5 moves to person 1 for 5 frames, with person 0 occluded in the middle 2
  // (skipped: they neither count nor break the run): 3 counted frames -> not > 3.
  f.push_back(F({0, 1}, {-1, 5}, {0, 1}));
  f.push_back(F({1}, {5}, {1}));
  f.push_back(F({1}, {5}, {1}));
  f.push_back(F({0, 1}, {-1, 5}, {0, 1}));
  f.push_back(F({0, 1}, {-1, 5}, {0, 1}));
  f.push_back(F({0, 1}, {5, 6}, {0, 1}));
  in.frames = {f};
  EXPECT_EQ(EvaluateTracking(in).people[0].jumps[0], 0);
  // Frames 2-6 are negative (on person 1, or on a segment while person 0 has none): one range.
  EXPECT_EQ(EvaluateTracking(in).people[0].negative_ranges[0], (std::vector<std::pair<int, int>>{{2, 6}}));
  EXPECT_EQ(FormatNegativeFrames(EvaluateTracking(in)),
            "person 0 (track 5): 5 negative frames in 1 range: 2-6\nperson 1 (track 6): 5 negative frames in 1 range: 2-6\n");
  in.jump_min_frames = 2;
  EXPECT_EQ(EvaluateTracking(in).people[0].jumps[0], 1);
}

TEST(TrackMetrics, CombinedNeedsEveryCamera) {
  TrackEvalInput in;
  in.cameras = {"a", "b"};
  in.frames = {{F({0}, {5}, {0}), F({0}, {5}, {0})}, {F({0}, {5}, {0}), F({0}, {7}, {0})}};
  const TrackEvalReport r = EvaluateTracking(in);
  EXPECT_NEAR(r.per_camera[0].accuracy, 1.0, 1e-12);
  EXPECT_NEAR(r.per_camera[1].accuracy, 0.5, 1e-12);
  EXPECT_NEAR(r.combined.accuracy, 0.5, 1e-12);
  // Ranges merge consecutive frames; camera b and combined have frame 1 only.
  EXPECT_TRUE(r.people[0].negative_ranges[0].empty());
  EXPECT_EQ(r.people[0].negative_ranges[2], (std::vector<std::pair<int, int>>{{1, 1}}));
  EXPECT_NE(FormatTrackEvalTable(r).find("combined"), std::string::npos);
  EXPECT_TRUE(TrackEvalReportToJson(r).contains("combined"));
}

// Frame 0: camera a's one segment merges both people (labelled person 0) and
// camera b sees person 1 only; the tracker paired them, so track 5 is on person 0
// in a and on person 1 in b. From frame 1 each person has their own track. Person
// 1's seed is track 6, from frame 1: at frame 0 track 5 also holds person 0.
TEST(TrackMetrics, TheSeedSkipsFramesWhereItsTrackHoldsAnotherPerson) {
  TrackEvalInput in;
  in.cameras = {"a", "b"};
  std::vector<TrackEvalFrame> a = {F({0}, {5}, {0, 1})}, b = {F({1}, {5}, {1})};
  for (int n = 1; n < 4; ++n) {
    a.push_back(F({0, 1}, {5, 6}, {0, 1}));
    b.push_back(F({1, 0}, {6, 5}, {0, 1}));
  }
  in.frames = {a, b};
  const TrackEvalReport r = EvaluateTracking(in);
  ASSERT_EQ(r.people.size(), 2u);
  EXPECT_EQ(r.people[0].track, 5);
  EXPECT_EQ(r.people[1].track, 6);
  // Frame 0 is negative for both: person 0 has no segment in b but track 5 is on
  // one; person 1's segment in b has track 5. (Seeded at frame 0, person 1 would be
  // on track 5 and negative in every frame.)
  EXPECT_NEAR(r.people[0].accuracy[2], 3.0 / 4.0, 1e-12);
  EXPECT_NEAR(r.people[1].accuracy[2], 3.0 / 4.0, 1e-12);
  // A person whose track holds someone else in every frame keeps the first one.
  in.frames = {{F({0}, {5}, {0, 1}), F({0}, {5}, {0, 1})}, {F({1}, {5}, {1}), F({1}, {5}, {1})}};
  EXPECT_EQ(EvaluateTracking(in).people[1].track, 5);
}

TEST(TrackMetrics, NegativeFramesListTheFirstRanges) {
  // Person 0 untracked at frames 0, 2 and 4 (the seed is track 5, from frame 1).
  TrackEvalInput in;
  in.cameras = {"a"};
  in.frames = {{F({0}, {-1}, {0}), F({0}, {5}, {0}), F({0}, {-1}, {0}), F({0}, {5}, {0}), F({0}, {-1}, {0})}};
  const TrackEvalReport r = EvaluateTracking(in);
  EXPECT_EQ(FormatNegativeFrames(r, 2), "person 0 (track 5): 3 negative frames in 3 ranges: 0, 2, ...\n");
  EXPECT_EQ(FormatNegativeFrames(r), "person 0 (track 5): 3 negative frames in 3 ranges: 0, 2, 4\n");
  in.frames = {{F({0}, {5}, {0})}};
  EXPECT_EQ(FormatNegativeFrames(EvaluateTracking(in)), "");
}

TEST(TrackMetrics, BadInputIsAnError) {
  TrackEvalInput in;
  in.cameras = {"a", "b"};
  in.frames = {{F({}, {}, {})}, {}};
  EXPECT_THROW(EvaluateTracking(in), std::exception);
  in.frames = {{F({0}, {}, {0})}, {F({}, {}, {})}};
  EXPECT_THROW(EvaluateTracking(in), std::exception);
}

TEST(TrackMetrics, IoULabelsSegmentsAcrossTheSeam) {
  auto box = [](int x0, int cols) {
    WrappedMask m;
    m.image_width = 100;
    m.image_height = 50;
    m.x0 = x0;
    m.y0 = 10;
    m.crop = cv::Mat1b(10, cols, uchar(255));
    return m;
  };
  EXPECT_NEAR(MaskIoU(box(95, 10), box(95, 10)), 1.0, 1e-12);
  EXPECT_NEAR(MaskIoU(box(95, 10), box(0, 5)), 0.5, 1e-12);  // wrapped overlap
  std::vector<Segment> segs(2);
  segs[0].mask = box(40, 10);
  segs[1].mask = box(96, 8);
  const auto labels = LabelSegmentsByIoU(segs, {{7, box(95, 10)}, {3, box(70, 5)}});
  EXPECT_EQ(labels, (std::vector<int>{-1, 7}));
}

}  // namespace
}  // namespace panopose
