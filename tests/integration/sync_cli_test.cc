// `panopose sync`: the estimate printed, --apply stores it, a still video is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/session/project.h"
#include "tests/engine/sync/sync_test_videos.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

TEST(SyncCli, EstimatesAndAppliesTheOffset) {
  test::TempDir tmp;
  test::WriteSyncTestVideo(tmp / "a.mp4", 20, 120);
  test::WriteSyncTestVideo(tmp / "b.mp4", 20 - 6, 120);  // same moment: b frame = a frame + 6
  test::WriteText(tmp / "rig.json", R"({"cameras": [
    {"name": "a", "model": "equirect", "width": 160, "height": 80, "position": [-1.2, 0, 1.4]},
    {"name": "b", "model": "equirect", "width": 160, "height": 80, "position": [1.2, 0, 1.4]}]})");
  test::WriteText(tmp / "p.panopose.json", R"({"schema": "panopose.project", "version": 1,
    "name": "sync", "rig": "rig.json",
    "videos": [{"camera": "a", "path": "a.mp4", "time_offset_frames": 2},
               {"camera": "b", "path": "b.mp4"}]})");
  const std::string project = (tmp / "p.panopose.json").string();
  std::string out;
  ASSERT_EQ(test::RunPanopose("sync " + project + " --max-offset 30", &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("offset +6 frames"));
  EXPECT_THAT(out, HasSubstr("proposed time_offset_frames of b: 8 (now 0)"));
  EXPECT_EQ(LoadProject(project).videos[1].time_offset_frames, 0);  // not applied
  ASSERT_EQ(test::RunPanopose("sync " + project + " --max-offset 30 --apply", &out), 0) << out;
  EXPECT_EQ(LoadProject(project).videos[1].time_offset_frames, 8);
  EXPECT_EQ(LoadProject(project).videos[0].time_offset_frames, 2);

  // A still second video: refused, naming it.
  {
    VideoFileWriter w(tmp / "b.mp4", cv::Size(160, 80), 30.0);
    for (int n = 0; n < 60; ++n) w.Write(test::SyncTestScene(0));
  }
  EXPECT_EQ(test::RunPanopose("sync " + project, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("b.mp4: no motion to sync on"));
}

}  // namespace
}  // namespace panopose
