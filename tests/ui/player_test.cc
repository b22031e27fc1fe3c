// The Player tab driven in-process on a small synthetic project (tests/ui/
// player_test_util.h): default tab, frame-accurate step and play, roll with overlays
// following the image, click-select + seed, undo/redo with background re-tracking,
// the GUI's tracking equal to the engine's and the CLI's, and goldens.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/track_project.h"
#include "engine/track/tracker.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "engine/core/atomic_file.h"
#include "ui/app_commands.h"
#include "ui/autosave.h"
#include "ui/player_view.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {

ui::GuiOptions PlayerOptions(int frame = 0) { return SmallPlayerOptions(frame); }

// The engine alone, as `panopose track` runs it.
TrackResult EngineTrack(const Project& p) {
  const ProjectSegments segs = LoadProjectSegments(p);
  std::vector<std::string> warnings;
  const SequenceFeatures f = ComputeProjectFeatures(p, segs, &warnings);
  Tracker t(p.rig.cameras[p.rig.Find(segs.cameras[0])], p.rig.cameras[p.rig.Find(segs.cameras[1])], &f,
            TrackerOptionsFromProject(p));
  return t.Run(p.edits);
}

void ExpectSameTracks(const TrackResult& a, const TrackResult& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t n = 0; n < a.frames.size(); ++n)
    for (int c = 0; c < 2; ++c)
      ASSERT_EQ(a.frames[n].segment_person[c], b.frames[n].segment_person[c]) << "frame " << n << " camera " << c;
}

// A screen point inside the biggest segment of view `view` at the current frame, and
// the segment the player must pick there (the smallest containing it).
struct Target {
  ImVec2 screen;
  int camera = -1, segment = -1;
};
Target PointInBiggestSegment(ui::GuiApp& app, int view) {
  const auto& pl = app.central().player();
  const auto& segs = *app.state().tracking.segments;
  Target t;
  for (int c = 0; c < 2; ++c)
    if (segs.cameras[c] == pl.cameras()[view]) t.camera = c;
  const auto& frame = segs.detections[t.camera].frames[app.state().frame];
  int big = -1;
  for (size_t i = 0; i < frame.segments.size(); ++i)
    if (big < 0 || frame.segments[i].mask.Area() > frame.segments[big].mask.Area()) big = int(i);
  const WrappedMask& mk = frame.segments[big].mask;
  const int r = mk.crop.rows / 2;
  int c = 0;
  while (c < mk.crop.cols && !mk.crop(r, c)) ++c;
  c = std::min(mk.crop.cols - 1, c + 2);
  const double x = (mk.x0 + c) % mk.image_width, y = mk.y0 + r;
  int best = -1;
  for (size_t i = 0; i < frame.segments.size(); ++i)
    if (frame.segments[i].mask.Contains(x, y) &&
        (best < 0 || frame.segments[i].mask.Area() < frame.segments[best].mask.Area()))
      best = int(i);
  t.segment = best;
  const ui::ViewMapping m(mk.image_width, mk.image_height, pl.view_rect(view), app.view().player.views[view]);
  t.screen = ImVec2(m.ScreenX(x + 0.5), m.ScreenY(y + 0.5));
  return t;
}

TEST(Player, OpensOnThePlayerWithBothViewsAndTracking) {
  ui::GuiApp app(PlayerOptions());
  app.Capture(2);
  EXPECT_EQ(app.view().tab, ui::CentralTab::kPlayer);
  const auto& pl = app.central().player();
  ASSERT_EQ(pl.cameras().size(), 2u);
  EXPECT_EQ(pl.shown_frame(0), 0);
  EXPECT_EQ(pl.shown_frame(1), 0);
  ASSERT_TRUE(app.state().tracking.result);
  EXPECT_TRUE(app.state().tracking.Current(app.state().edits_version));
  EXPECT_EQ(app.state().tracking.result->frames.size(), size_t(kSmallFrames));
  ExpectSameTracks(*app.state().tracking.result, EngineTrack(*app.state().project));
}

TEST(Player, StepAndPlayAreFrameAccurate) {
  ui::GuiApp app(PlayerOptions());
  Driver d(&app);
  d.Frames(2);
  const auto& pl = app.central().player();
  d.Key(GLFW_KEY_RIGHT);
  EXPECT_EQ(app.state().frame, 1);
  d.Key(GLFW_KEY_RIGHT);
  d.Key(GLFW_KEY_LEFT);
  EXPECT_EQ(app.state().frame, 1);
  d.Frames(1);
  EXPECT_EQ(pl.shown_frame(0), 1);
  EXPECT_EQ(pl.shown_frame(1), 1);
  d.Key(GLFW_KEY_SPACE);
  ASSERT_TRUE(app.view().player.playing);
  int last = app.state().frame;
  for (int i = 0; i < 30; ++i) {
    d.Frames(1);
    const int f = app.state().frame;
    EXPECT_LE(f - last, 1) << "playback skipped a frame";
    EXPECT_GE(f, last);
    last = f;
  }
  // 30 UI frames at 1/60 s play about 15 video frames at 30 fps.
  EXPECT_GE(app.state().frame, 12);
  EXPECT_LE(app.state().frame, 20);
  d.Key(GLFW_KEY_SPACE);
  EXPECT_FALSE(app.view().player.playing);
  const int paused = app.state().frame;
  d.Frames(10);
  EXPECT_EQ(app.state().frame, paused);
  EXPECT_EQ(pl.shown_frame(0), paused);
  EXPECT_EQ(pl.shown_frame(1), paused);
}

TEST(Player, ShiftDragRollsImageAndOverlaysTogether) {
  ui::GuiApp app(PlayerOptions(10));
  Driver d(&app);
  const cv::Mat before = app.Capture(2).clone();
  const ui::ScreenRect r = app.central().player().view_rect(0);
  const float cy = r.y + 0.5f * r.h;
  d.Hold(false, true);
  d.Drag(r.x + 0.75f * r.w, cy, r.x + 0.25f * r.w, cy, 8);
  d.Hold(false, false);
  EXPECT_NEAR(app.view().player.views[0].roll, 0.5f, 0.02f);
  EXPECT_FLOAT_EQ(app.view().player.views[1].roll, 0.f);
  app.view().player.views[0].roll = 0.5f;  // exactly half a turn, for the pixel check
  const cv::Mat after = app.Capture(2).clone();
  // The left half of the rolled view is the right half of the unrolled one, overlays
  // (outlines, fills, labels, joints) included.
  const int x = int(std::ceil(r.x)) + 2, y = int(std::ceil(r.y)) + 2;
  const int hw = int(r.w / 2) - 4, h = int(r.h) - 4;
  const int shift = int(std::lround(r.w / 2));
  const cv::Mat left_after = after(cv::Rect(x, y, hw, h));
  const cv::Mat right_before = before(cv::Rect(x + shift, y, hw, h));
  EXPECT_LT(MeanAbsDiff(left_after, right_before), 4.0);
  EXPECT_GT(MeanAbsDiff(left_after, before(cv::Rect(x, y, hw, h))), 4.0);  // it did move
}

TEST(Player, ClickSelectsSeedRetracksUndoRedo) {
  ui::GuiApp app(PlayerOptions(5));
  Driver d(&app);
  d.Frames(2);
  const TrackResult initial = *app.state().tracking.result;
  const Target t = PointInBiggestSegment(app, 0);
  ASSERT_GE(t.segment, 0);
  d.Click(t.screen.x, t.screen.y);
  const ui::PlayerSelection& sel = app.view().player.selection;
  EXPECT_EQ(sel.camera, t.camera);
  EXPECT_EQ(sel.segment, t.segment);
  EXPECT_EQ(sel.frame, 5);
  EXPECT_EQ(sel.person, initial.frames[5].segment_person[t.camera][t.segment]);

  app.view().player.target_person = 9;  // a new identity
  d.Key(GLFW_KEY_S);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit& e = app.state().project->edits[0];
  EXPECT_EQ(e.kind, EditKind::kSeed);
  EXPECT_EQ(e.frame, 5);
  EXPECT_EQ(e.segment, t.segment);
  EXPECT_EQ(e.person, 9);
  d.Frames(1);
  ASSERT_TRUE(app.state().tracking.Current(app.state().edits_version));
  const TrackResult edited = *app.state().tracking.result;
  EXPECT_EQ(edited.frames[5].segment_person[t.camera][t.segment], 9);
  d.Frames(1);
  EXPECT_EQ(app.view().player.selection.person, 9) << "the selection follows the re-track";
  ExpectSameTracks(edited, EngineTrack(*app.state().project));
  EXPECT_TRUE(app.state().Dirty());

  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_TRUE(app.state().project->edits.empty());
  d.Frames(1);
  ASSERT_TRUE(app.state().tracking.Current(app.state().edits_version));
  ExpectSameTracks(*app.state().tracking.result, initial);

  d.Key(GLFW_KEY_Z, true, /*shift=*/true);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  d.Frames(1);
  ExpectSameTracks(*app.state().tracking.result, edited);
}

TEST(Player, GuiRetrackEqualsCliForTheSameEdits) {
  ui::GuiApp app(PlayerOptions(8));
  Driver d(&app);
  d.Frames(2);
  const Target t = PointInBiggestSegment(app, 1);
  d.Click(t.screen.x, t.screen.y);
  const int person = app.view().player.selection.person;
  ASSERT_GE(person, 0);
  // Swap the selected person with another tracked one from frame 8, then seed.
  int other = -1;
  for (const auto& q : app.state().tracking.result->frames[8].people)
    if (q.id != person) other = q.id;
  ASSERT_GE(other, 0);
  app.view().player.other_person = other;
  d.Key(GLFW_KEY_W);
  d.Key(GLFW_KEY_RIGHT);
  d.Key(GLFW_KEY_RIGHT);
  app.view().player.selection.person = other;
  app.view().player.occluded_frames = 5;
  d.Key(GLFW_KEY_O);
  ASSERT_EQ(app.state().project->edits.size(), 2u);
  d.Frames(1);
  ASSERT_TRUE(app.state().tracking.Current(app.state().edits_version));

  TempDir dir;
  const auto file = dir.path() / "edited.json";
  app.commands().Emplace<ui::SaveProjectCommand>(file);
  d.Frames(1);
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto tracks = dir.path() / "tracks.json";
  const std::string cmd = std::string(PANOPOSE_BINARY) + " track " + file.string() + " --out " + tracks.string() +
                          " --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ExpectSameTracks(*app.state().tracking.result, ReadTracks(tracks).result);
}

TEST(Player, EditCommandsAreUndoableAndDescribed) {
  ui::GuiApp app(PlayerOptions(3));
  Edit e;
  e.kind = EditKind::kOccluded;
  e.frame = 3;
  e.frame_end = 7;
  e.person = 2;
  app.commands().Emplace<ui::AddEditCommand>(e);
  app.Frame();
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().history.NextUndo()->Name(), "P2 occluded in frames 3\xE2\x80\x93" "7");
  Edit bad = e;
  bad.frame = 1000;  // outside the project: refused, nothing recorded
  app.commands().Emplace<ui::AddEditCommand>(bad);
  app.Frame();
  EXPECT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_TRUE(app.state().status.is_error);
}

TEST(PlayerGolden, MainWithOverlays) {
  ui::GuiApp app(PlayerOptions(12));
  ExpectMatchesGolden(app.Capture(), "player_main");
}

TEST(PlayerGolden, SelectedPersonStackedRolled) {
  ui::GuiApp app(PlayerOptions(20));
  Driver d(&app);
  d.Frames(2);
  d.Key(GLFW_KEY_L);  // stacked
  ASSERT_TRUE(app.view().player.stacked);
  d.Frames(1);
  const Target t = PointInBiggestSegment(app, 0);
  d.Click(t.screen.x, t.screen.y);
  app.view().player.views[1].roll = 0.375f;
  ExpectMatchesGolden(app.Capture(), "player_selected");
}

}  // namespace
}  // namespace panopose::test

namespace panopose::test {
namespace {

// The interactive path (not deterministic): tracking and decoding run in the
// background, the draw never waits; both arrive within a few seconds.
TEST(PlayerInteractive, TrackingAndFramesArriveInTheBackground) {
  ChdirToSourceRoot();
  TempDir config;
  ui::GuiOptions o;
  o.project = SmallSynthProject();
  o.width = 1280;
  o.height = 720;
  o.config_dir = config.path();
  ui::GuiApp app(o);
  Driver d(&app);
  app.commands().Emplace<ui::SetFrameCommand>(30);
  const auto& pl = app.central().player();
  bool tracked = false, shown = false;
  for (int i = 0; i < 2000 && !(tracked && shown); ++i) {
    d.Frames(1);
    tracked = app.state().tracking.Current(app.state().edits_version);
    shown = pl.shown_frame(0) == 30 && pl.shown_frame(1) == 30;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(tracked);
  EXPECT_TRUE(shown);
  EXPECT_EQ(app.state().frame, 30);
  // An edit re-tracks in the background too.
  Edit e;
  e.kind = EditKind::kOccluded;
  e.frame = 30;
  e.frame_end = 35;
  e.person = app.state().tracking.result->frames[30].people.at(0).id;
  app.commands().Emplace<ui::AddEditCommand>(e);
  d.Frames(1);
  bool retracked = false;
  for (int i = 0; i < 2000 && !retracked; ++i) {
    d.Frames(1);
    retracked = app.state().tracking.Current(app.state().edits_version);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(retracked);
  for (const auto& q : app.state().tracking.result->frames[32].people)
    EXPECT_FALSE(q.id == e.person && (q.segment[0] >= 0 || q.segment[1] >= 0)) << "occluded person took a segment";
  // Interactive mode autosaves by default; remove it so later tests open the project clean.
  const auto autosave = ui::AutosavePath(o.project);
  EXPECT_TRUE(std::filesystem::exists(autosave));
  std::filesystem::remove(autosave);
  std::filesystem::remove(BackupPath(autosave));
}

}  // namespace
}  // namespace panopose::test

namespace panopose::test {
namespace {

TEST(Player, SplitAndMergeFromTheSelection) {
  ui::GuiApp app(PlayerOptions(10));
  Driver d(&app);
  d.Frames(2);
  const Target t = PointInBiggestSegment(app, 0);
  d.Click(t.screen.x, t.screen.y);
  const int person = app.view().player.selection.person;
  ASSERT_GE(person, 0);
  app.view().player.other_person = 12;
  d.Key(GLFW_KEY_X);  // split: from frame 10 on, the track is P12
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0].kind, EditKind::kSplit);
  d.Frames(1);
  const TrackResult& split = *app.state().tracking.result;
  EXPECT_EQ(split.frames[10].segment_person[t.camera][t.segment], 12);
  EXPECT_EQ(app.view().player.selection.person, 12);
  ExpectSameTracks(split, EngineTrack(*app.state().project));
  // Merge P12 back into the original id: the segment is the original person again.
  app.view().player.target_person = person;
  d.Key(GLFW_KEY_M);
  ASSERT_EQ(app.state().project->edits.size(), 2u);
  EXPECT_EQ(app.state().project->edits[1].kind, EditKind::kMerge);
  EXPECT_EQ(app.state().project->edits[1].other_person, 12);
  d.Frames(1);
  EXPECT_EQ(app.state().tracking.result->frames[10].segment_person[t.camera][t.segment], person);
  ExpectSameTracks(*app.state().tracking.result, EngineTrack(*app.state().project));
}

}  // namespace
}  // namespace panopose::test

namespace panopose::test {
namespace {

TEST(Player, WheelZoomsAboutTheMouseAndRightDragPans) {
  ui::GuiApp app(PlayerOptions(6));
  Driver d(&app);
  d.Frames(2);
  const ui::ScreenRect r = app.central().player().view_rect(1);
  const float mx = r.x + 0.3f * r.w, my = r.y + 0.6f * r.h;
  const int w = 480, h = 240;
  const ui::ViewMapping before(w, h, r, app.view().player.views[1]);
  const double ix = before.ImageX(mx), iy = before.ImageY(my);
  d.Wheel(mx, my, 2.f);
  const ui::PlayerViewState& v = app.view().player.views[1];
  EXPECT_NEAR(v.zoom, 1.25f * 1.25f, 1e-4);
  EXPECT_FLOAT_EQ(app.view().player.views[0].zoom, 1.f) << "only the view under the mouse";
  const ui::ViewMapping after(w, h, r, v);
  EXPECT_NEAR(after.ImageX(mx), ix, 0.5) << "the pixel under the mouse stays there";
  EXPECT_NEAR(after.ImageY(my), iy, 0.5);
  // Right drag by 100 screen px moves the image 100 px with the mouse.
  const float pan0 = v.pan_x;
  d.Drag(mx, my, mx + 100.f, my, 5, /*button=*/1);
  const ui::ViewMapping panned(w, h, r, v);
  EXPECT_NEAR(panned.ScreenX(ix) - after.ScreenX(ix), 100.f, 1.5f);
  EXPECT_LT(v.pan_x, pan0);
  EXPECT_TRUE(app.view().player.selection.segment < 0) << "a drag is not a click";
}

TEST(Player, ChangingASyncOffsetReloadsTracking) {
  ui::GuiApp app(PlayerOptions());
  app.Capture(1);
  const auto before = app.state().tracking.result;
  ASSERT_TRUE(before);
  app.commands().Emplace<ui::SetVideoOffsetCommand>(app.state().project->videos[0].camera, 2);
  app.Frame();
  app.Frame();
  ASSERT_TRUE(app.state().tracking.result);
  EXPECT_NE(app.state().tracking.result, before) << "features depend on the offset: re-loaded";
  ExpectSameTracks(*app.state().tracking.result, EngineTrack(*app.state().project));
}

}  // namespace
}  // namespace panopose::test

namespace panopose::test {
namespace {

TEST(PlayerGolden, TrackedPeopleIn3DView) {
  ui::GuiOptions o = PlayerOptions(12);
  o.view = "3d";
  ui::GuiApp app(o);
  const cv::Mat with = app.Capture().clone();
  int on_floor = 0;
  for (const auto& q : app.state().tracking.result->frames[12].people) on_floor += q.floor_valid;
  EXPECT_GE(on_floor, 2);
  ExpectMatchesGolden(with, "tracked_3d");
}

}  // namespace
}  // namespace panopose::test
