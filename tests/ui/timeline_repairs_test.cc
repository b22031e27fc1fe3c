// The tracker's automatic identity repairs on the Player's timeline: the transport
// offers a step to the previous / next repair (buttons, Ctrl+Left / Right, the Tools
// menu), a lane describes the repair under the mouse, and a tracking without repairs
// shows no repair buttons. The small project's tracking has only duplicate merges
// of its own, so the test installs a copy of it without them, then one with a swap
// and a transfer, as the background tracking would.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {

// Two identities the tracking has at frame f (-1 when fewer).
std::pair<int, int> TwoIds(const TrackResult& r, int f) {
  if (r.frames[f].people.size() < 2) return {-1, -1};
  return {r.frames[f].people[0].id, r.frames[f].people[1].id};
}

TEST(TimelineRepairs, TheTransportStepsBetweenRepairsAndALaneDescribesThem) {
  ui::GuiApp app(SmallPlayerOptions(0));
  Driver d(&app);
  d.Frames(3);
  ASSERT_TRUE(app.state().tracking.result);
  const auto& pl = app.central().player();
  for (const auto& f : app.state().tracking.result->frames)
    for (const TrackRepair& r : f.repairs) ASSERT_EQ(r.kind, TrackRepair::Kind::kMerge);
  auto none = std::make_shared<TrackResult>(*app.state().tracking.result);
  for (auto& f : none->frames) f.repairs.clear();
  app.commands().Emplace<ui::SetTrackingCommand>(app.state().project_generation, app.state().edits_version,
                                                 app.state().tracking.engine, none, "");
  d.Frames(2);
  ASSERT_EQ(app.state().tracking.result, none);
  EXPECT_EQ(pl.repair_button(1).w, 0.f) << "no repair buttons while the tracking has no repair";
  EXPECT_FALSE(ui::Enabled(ui::Action::kNextRepair, app.state()));

  auto with = std::make_shared<TrackResult>(*none);
  const auto [a, b] = TwoIds(*with, 12);
  ASSERT_GE(b, 0);
  with->frames[12].repairs.push_back({TrackRepair::Kind::kSwap, 1, a, b});
  with->frames[30].repairs.push_back({TrackRepair::Kind::kTransfer, 0, b, a});
  app.commands().Emplace<ui::SetTrackingCommand>(app.state().project_generation, app.state().edits_version,
                                                 app.state().tracking.engine, with, "");
  d.Frames(2);
  ASSERT_EQ(app.state().tracking.result, with);
  EXPECT_TRUE(ui::Enabled(ui::Action::kNextRepair, app.state()));

  // The buttons step forwards, stop at the last, and step back.
  const ui::ScreenRect next = pl.repair_button(1), prev = pl.repair_button(0);
  ASSERT_GT(next.w, 0.f);
  ASSERT_GT(prev.w, 0.f);
  d.Click(next.x + 0.5f * next.w, next.y + 0.5f * next.h);
  EXPECT_EQ(app.state().frame, 12);
  d.Click(next.x + 0.5f * next.w, next.y + 0.5f * next.h);
  EXPECT_EQ(app.state().frame, 30);
  d.Click(next.x + 0.5f * next.w, next.y + 0.5f * next.h);
  EXPECT_EQ(app.state().frame, 30) << "no repair after the last";
  EXPECT_NE(app.state().status.text.find("No automatic identity repair after frame 30"), std::string::npos)
      << app.state().status.text;
  d.Click(prev.x + 0.5f * prev.w, prev.y + 0.5f * prev.h);
  EXPECT_EQ(app.state().frame, 12);
  // The keys do the same.
  d.Key(GLFW_KEY_RIGHT, /*ctrl=*/true);
  EXPECT_EQ(app.state().frame, 30);
  d.Key(GLFW_KEY_LEFT, /*ctrl=*/true);
  EXPECT_EQ(app.state().frame, 12);
  d.Key(GLFW_KEY_RIGHT);
  EXPECT_EQ(app.state().frame, 13) << "Right alone is still the next frame";

  // Hovering a's lane at frame 12 describes the swap; the tooltip is drawn without
  // changing anything, and a click there jumps as on any lane.
  const ui::ScreenRect lane = pl.lane_rect(a);
  ASSERT_GT(lane.w, 100.f);
  const int n = app.state().FrameCount();
  const float x12 = lane.x + (12 + 0.5f) / n * lane.w;
  d.MoveTo(x12, lane.y + 0.5f * lane.h);
  d.Frames(2);
  {
    // The orange mark under the lane at frame 12 (Capture is BGR, top row first).
    const cv::Mat shot = app.Capture();
    int orange = 0;
    for (int yy = int(lane.y + lane.h) - 6; yy < int(lane.y + lane.h); ++yy)
      for (int xx = int(x12) - 3; xx <= int(x12) + 3; ++xx) {
        const cv::Vec3b px = shot.at<cv::Vec3b>(yy, xx);
        orange += px[2] > 200 && px[1] > 100 && px[1] < 180 && px[0] < 80;
      }
    EXPECT_GT(orange, 5) << "no repair mark under P" << a << "'s lane at frame 12";
    if (const char* dir = std::getenv("PANOPOSE_REVIEW_DIR"))
      cv::imwrite((std::filesystem::path(dir) / "timeline_repairs.png").string(), shot);
  }
  d.Click(x12, lane.y + 0.5f * lane.h);
  EXPECT_EQ(app.state().frame, 12);
  EXPECT_EQ(app.view().player.selection.person, a);

  const std::array<std::string, 2> cams = app.state().tracking.segments->cameras;
  EXPECT_EQ(ui::DescribeRepair(with->frames[12].repairs[0], cams),
            cams[1] + ": P" + std::to_string(a) + " and P" + std::to_string(b) + " exchanged their segments (swap)");
  EXPECT_EQ(ui::DescribeRepair(with->frames[30].repairs[0], cams),
            cams[0] + ": P" + std::to_string(b) + "'s segment went to P" + std::to_string(a) + " (transfer)");
}

TEST(TimelineRepairs, NextRepairFrameLooksOnlyTheWayAsked) {
  TrackResult r;
  r.frames.resize(10);
  r.frames[3].repairs.push_back({TrackRepair::Kind::kSwap, 0, 1, 2});
  r.frames[7].repairs.push_back({TrackRepair::Kind::kTransfer, 1, 2, 1});
  EXPECT_EQ(ui::NextRepairFrame(r, -1, 1), 3);
  EXPECT_EQ(ui::NextRepairFrame(r, 3, 1), 7);
  EXPECT_EQ(ui::NextRepairFrame(r, 7, 1), -1);
  EXPECT_EQ(ui::NextRepairFrame(r, 7, -1), 3);
  EXPECT_EQ(ui::NextRepairFrame(r, 3, -1), -1);
  EXPECT_EQ(ui::NextRepairFrame(r, 5, -1), 3);
  EXPECT_EQ(ui::DescribeRepair(r.frames[3].repairs[0], {}), "camera 0: P1 and P2 exchanged their segments (swap)");
  EXPECT_EQ(ui::DescribeRepair({TrackRepair::Kind::kMerge, -1, 0, 4}, {}),
            "P4 was a duplicate of P0: merged into P0 (merge)");
}

}  // namespace
}  // namespace panopose::test
