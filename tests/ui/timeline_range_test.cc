// Picking an occluded range on the timeline, on the small synthetic project: a drag
// across a lane picks [a, b] of that identity and its menu's "Mark occluded" adds one
// undoable occluded edit (the re-track then leaves the person out of those frames);
// Shift + click picks from the current frame and O uses the range; a plain click
// still only jumps.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {

// The screen x of the middle of frame f in a lane.
float FrameX(const ui::ScreenRect& lane, int f, int n) { return lane.x + (f + 0.5f) / n * lane.w; }

// The identity with the most tracked frames (its lane is the longest).
int BusiestPerson(const TrackResult& r) {
  std::map<int, int> frames;
  for (const auto& f : r.frames)
    for (const auto& p : f.people) ++frames[p.id];
  int best = -1;
  for (const auto& [id, n] : frames)
    if (best < 0 || n > frames[best]) best = id;
  return best;
}

bool TrackedIn(const TrackResult& r, int id, int frame) {
  for (const auto& p : r.frames[frame].people)
    if (p.id == id) return true;
  return false;
}

TEST(TimelineRange, DragAcrossALaneThenMarkOccludedIsOneUndoableEdit) {
  ui::GuiApp app(SmallPlayerOptions(0));
  Driver d(&app);
  d.Frames(3);
  ASSERT_EQ(app.view().tab, ui::CentralTab::kPlayer);
  ASSERT_TRUE(app.state().tracking.result);
  const int id = BusiestPerson(*app.state().tracking.result);
  ASSERT_GE(id, 0);
  const int n = app.state().FrameCount();
  ASSERT_EQ(n, kSmallFrames);
  const auto& pl = app.central().player();
  const ui::ScreenRect lane = pl.lane_rect(id);
  ASSERT_GT(lane.w, 100.f) << "P" << id << "'s lane is not shown";
  int tracked_before = 0;
  for (int f = 5; f <= 14; ++f) tracked_before += TrackedIn(*app.state().tracking.result, id, f);
  ASSERT_GT(tracked_before, 5) << "pick a person the tracker has in those frames";

  // Drag from frame 14 back to frame 5 (either direction picks [5, 14]).
  const float y = lane.y + 0.5f * lane.h;
  d.Drag(FrameX(lane, 14, n), y, FrameX(lane, 5, n), y, 8);
  const ui::FrameRange& r = app.view().player.range;
  EXPECT_EQ(r.person, id);
  EXPECT_EQ(r.first, 5);
  EXPECT_EQ(r.last, 14);
  EXPECT_EQ(app.view().player.selection.person, id) << "the lane's identity is selected";
  EXPECT_TRUE(app.state().project->edits.empty()) << "picking is not an edit";
  ASSERT_TRUE(pl.range_menu_open()) << "the range menu is offered where the drag ended";
  // The edit bar offers it too.
  const auto offered = ui::EditFromSelection(EditKind::kOccluded, app.state(), app.view().player);
  ASSERT_TRUE(offered);
  EXPECT_EQ(offered->frame, 5);
  EXPECT_EQ(offered->frame_end, 14);

  const ui::ScreenRect item = pl.range_menu_item();
  ASSERT_GT(item.w, 0.f);
  d.Click(item.x + 0.5f * item.w, item.y + 0.5f * item.h);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit e = app.state().project->edits[0];
  EXPECT_EQ(e.kind, EditKind::kOccluded);
  EXPECT_EQ(e.person, id);
  EXPECT_EQ(e.frame, 5);
  EXPECT_EQ(e.frame_end, 14);
  EXPECT_TRUE(e.camera.empty()) << "both cameras";
  EXPECT_EQ(app.state().history.NextUndo()->Name(),
            "P" + std::to_string(id) + " occluded in frames 5\xE2\x80\x93" "14");
  EXPECT_FALSE(app.view().player.range.valid()) << "the range is used up";
  d.Frames(2);
  EXPECT_FALSE(pl.range_menu_open());
  // The re-track honours it.
  ASSERT_TRUE(app.state().tracking.Current(app.state().edits_version));
  for (int f = 5; f <= 14; ++f) EXPECT_FALSE(TrackedIn(*app.state().tracking.result, id, f)) << "frame " << f;

  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_TRUE(app.state().project->edits.empty());
  d.Frames(1);
  int tracked_undone = 0;
  for (int f = 5; f <= 14; ++f) tracked_undone += TrackedIn(*app.state().tracking.result, id, f);
  EXPECT_EQ(tracked_undone, tracked_before);
  d.Key(GLFW_KEY_Z, true, /*shift=*/true);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0], e);
}

TEST(TimelineRange, ShiftClickPicksFromTheCurrentFrameAndOUsesIt) {
  ui::GuiApp app(SmallPlayerOptions(20));
  Driver d(&app);
  d.Frames(3);
  const int id = BusiestPerson(*app.state().tracking.result);
  const int n = app.state().FrameCount();
  const ui::ScreenRect lane = app.central().player().lane_rect(id);
  ASSERT_GT(lane.w, 100.f);
  const float y = lane.y + 0.5f * lane.h;
  d.Hold(false, /*shift=*/true);
  d.Click(FrameX(lane, 26, n), y);
  d.Hold(false, false);
  EXPECT_EQ(app.state().frame, 20) << "Shift + click does not move the playhead";
  const ui::FrameRange r = app.view().player.range;
  EXPECT_EQ(r.person, id);
  EXPECT_EQ(r.first, 20);
  EXPECT_EQ(r.last, 26);
  d.Key(GLFW_KEY_O);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0].frame, 20);
  EXPECT_EQ(app.state().project->edits[0].frame_end, 26);
  EXPECT_EQ(app.state().project->edits[0].person, id);
  // A range does not outlive its project.
  d.Hold(false, true);
  d.Click(FrameX(lane, 30, n), y);
  d.Hold(false, false);
  ASSERT_TRUE(app.view().player.range.valid());
  app.commands().Emplace<ui::OpenProjectCommand>(SmallSynthProject(), /*force=*/true);
  d.Frames(2);
  EXPECT_FALSE(app.view().player.range.valid());
}

TEST(TimelineRange, APlainClickOnlyJumpsAndSelects) {
  ui::GuiApp app(SmallPlayerOptions(0));
  Driver d(&app);
  d.Frames(3);
  const int id = BusiestPerson(*app.state().tracking.result);
  const int n = app.state().FrameCount();
  const ui::ScreenRect lane = app.central().player().lane_rect(id);
  ASSERT_GT(lane.w, 100.f);
  d.Click(FrameX(lane, 17, n), lane.y + 0.5f * lane.h);
  EXPECT_EQ(app.state().frame, 17);
  EXPECT_EQ(app.view().player.selection.person, id);
  EXPECT_FALSE(app.view().player.range.valid());
  EXPECT_FALSE(app.central().player().range_menu_open());
  // O then takes the next N frames from here, as before.
  app.view().player.occluded_frames = 4;
  d.Key(GLFW_KEY_O);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0].frame, 17);
  EXPECT_EQ(app.state().project->edits[0].frame_end, 20);
}

}  // namespace
}  // namespace panopose::test
