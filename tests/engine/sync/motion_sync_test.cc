// The motion-energy sync estimate: on signals, and on synthetic videos written with a
// known offset (a square jumping at random moments), both signs; a still video is
// refused with a message naming it.
#include "engine/sync/motion_sync.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "engine/core/error.h"
#include "engine/io/video_writer.h"
#include "tests/engine/sync/sync_test_videos.h"
#include "tests/test_util.h"

namespace panopose {
namespace {
namespace fs = std::filesystem;

TEST(MotionSync, SignalsWithAKnownLag) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> scene(300);
  for (double& v : scene) v = std::abs(g(rng)) + (g(rng) > 1.5 ? 5 : 0);
  for (int d : {0, 9, -13}) {
    std::vector<double> a(scene.begin() + 40, scene.begin() + 240),
        b(scene.begin() + 40 - d, scene.begin() + 240 - d);
    SyncOptions o;
    o.max_offset = 30;
    const SyncEstimate e = EstimateOffset(a, b, o);
    EXPECT_EQ(e.offset_frames, d);
    EXPECT_GT(e.correlation, 0.99);
    EXPECT_TRUE(e.confident()) << e.Describe();
  }
  std::vector<double> flat(100, 3.0);
  try {
    EstimateOffset(flat, flat, {}, "left.mp4", "right.mp4");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left.mp4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

TEST(MotionSync, SyntheticVideosWithAKnownOffset) {
  test::TempDir dir;
  for (int d : {7, -5}) {
    // A frame i shows scene time 20 + i; B frame j shows 20 - d + j: the same moment
    // is A frame i and B frame i + d.
    const fs::path a = dir.path() / "a.mp4", b = dir.path() / ("b" + std::to_string(d) + ".mp4");
    test::WriteSyncTestVideo(a, 20, 120);
    test::WriteSyncTestVideo(b, 20 - d, 120);
    const std::vector<double> ea = MotionEnergy(a), eb = MotionEnergy(b);
    ASSERT_EQ(ea.size(), 120u);
    SyncOptions o;
    o.max_offset = 30;
    const SyncEstimate e = EstimateOffset(ea, eb, o);
    EXPECT_EQ(e.offset_frames, d) << e.Describe();
    EXPECT_TRUE(e.confident()) << e.Describe();

    // Through a project: camera B's proposed offset lines it up with A's offset.
    Project p;
    p.file = dir.path() / "p.panopose.json";
    p.videos = {{"cam_a", a, 3}, {"cam_b", b, 0}};
    const ProjectSyncEstimate pe = EstimateProjectSync(p, o);
    EXPECT_EQ(pe.camera_b, "cam_b");
    EXPECT_EQ(pe.estimate.offset_frames, d);
    EXPECT_EQ(pe.proposed_offset_b, 3 + d);
  }
}

TEST(MotionSync, AStillVideoIsRefusedByName) {
  test::TempDir dir;
  const fs::path still = dir.path() / "still.mp4";
  {
    VideoFileWriter w(still, cv::Size(160, 80), 30.0);
    for (int n = 0; n < 60; ++n) w.Write(test::SyncTestScene(0));
  }
  const fs::path moving = dir.path() / "moving.mp4";
  test::WriteSyncTestVideo(moving, 0, 60);
  Project p;
  p.file = dir.path() / "p.panopose.json";
  p.videos = {{"cam_a", moving, 0}, {"cam_b", still, 0}};
  try {
    EstimateProjectSync(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("still.mp4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no motion"), std::string::npos) << e.what();
  }
  // Cancel through the progress callback.
  EXPECT_THROW(EstimateProjectSync(p, {}, {}, [](double, const std::string&) { return false; }),
               Error);
  // A missing video is named.
  p.videos[1].path = dir.path() / "gone.mp4";
  try {
    EstimateProjectSync(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gone.mp4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panopose
