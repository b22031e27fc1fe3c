// The UI's display-free parts: command stack, task runner, orbit camera, recent
// files, the file browser's listing and the shortcut table.
#include <algorithm>
#include <atomic>
#include <set>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/test_util.h"
#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/app_state.h"
#include "ui/orbit_camera.h"
#include "ui/panels.h"
#include "ui/recent_files.h"
#include "ui/task_runner.h"

namespace panopose::ui {
namespace {
namespace fs = std::filesystem;

AppState WithProject() {
  AppState s;
  s.project = Project{};
  s.project->name = "a";
  return s;
}

TEST(CommandStack, DoUndoRedoAndCleanMark) {
  AppState s = WithProject();
  s.history.Execute(std::make_unique<RenameProjectCommand>("b"), s);
  s.history.Execute(std::make_unique<RenameProjectCommand>("c"), s);
  EXPECT_EQ(s.project->name, "c");
  EXPECT_TRUE(s.Dirty());
  s.history.MarkClean();
  EXPECT_FALSE(s.Dirty());
  s.history.Undo(s);
  EXPECT_EQ(s.project->name, "b");
  EXPECT_TRUE(s.Dirty());
  EXPECT_EQ(s.history.NextRedo()->Name(), "Rename project to \"c\"");
  s.history.Redo(s);
  EXPECT_FALSE(s.Dirty());
  s.history.Undo(s);
  s.history.Undo(s);
  s.history.Undo(s);  // no-op past the start
  EXPECT_EQ(s.project->name, "a");
  // A new command drops the redo tail, and the clean state can no longer be reached.
  s.history.Execute(std::make_unique<RenameProjectCommand>("d"), s);
  EXPECT_FALSE(s.history.CanRedo());
  EXPECT_EQ(s.history.size(), 1u);
  s.history.Undo(s);
  EXPECT_TRUE(s.Dirty());
}

TEST(CommandStack, ThrowingCommandIsNotRecorded) {
  AppState s = WithProject();
  CommandQueue q;
  q.Emplace<RenameProjectCommand>("");  // empty names are refused
  EXPECT_EQ(ApplyCommands(q, s), 0);
  EXPECT_EQ(s.history.size(), 0u);
  EXPECT_EQ(s.project->name, "a");
  EXPECT_TRUE(s.status.is_error);
}

TEST(CommandQueue, NonUndoableCommandsBypassHistory) {
  AppState s = WithProject();
  s.project->frame_count = 10;
  CommandQueue q;
  q.Emplace<SetFrameCommand>(25);
  q.Emplace<SetStatusCommand>("hi", false);
  EXPECT_EQ(ApplyCommands(q, s), 2);
  EXPECT_EQ(s.frame, 9);
  EXPECT_EQ(s.status.text, "hi");
  EXPECT_EQ(s.history.size(), 0u);
}

TEST(Commands, NewProjectOverDirtyAsksThenForces) {
  AppState s = WithProject();
  s.history.Execute(std::make_unique<RenameProjectCommand>("edited"), s);
  NewProjectCommand(false).Do(s);
  ASSERT_TRUE(s.confirm.has_value());
  EXPECT_EQ(s.project->name, "edited");
  CommandPtr forced = s.confirm->on_discard();
  forced->Do(s);
  EXPECT_FALSE(s.confirm.has_value());
  EXPECT_EQ(s.project->name, "untitled");
  EXPECT_EQ(s.history.size(), 0u);
  EXPECT_TRUE(s.Dirty());
}

TEST(Commands, OpenMissingFileKeepsState) {
  AppState s = WithProject();
  EXPECT_THROW(OpenProjectCommand("/nonexistent/p.json").Do(s), Error);
  EXPECT_EQ(s.project->name, "a");
}

TEST(TaskRunner, ProgressCancelAndDrain) {
  TaskRunner runner(1);
  std::atomic<bool> started{false};
  const int id = runner.Submit("spin", [&](TaskContext& ctx) -> CommandPtr {
    ctx.SetProgress(0.25f, "a quarter");
    started = true;
    while (!ctx.Cancelled()) std::this_thread::yield();
    return std::make_unique<SetStatusCommand>("should be dropped", false);
  });
  const int queued = runner.Submit("never runs", [](TaskContext&) -> CommandPtr {
    return std::make_unique<SetStatusCommand>("nope", false);
  });
  while (!started) std::this_thread::yield();
  auto snap = runner.Snapshot();
  ASSERT_EQ(snap.size(), 2u);
  EXPECT_TRUE(snap[0].running);
  EXPECT_FLOAT_EQ(snap[0].progress, 0.25f);
  EXPECT_EQ(snap[0].detail, "a quarter");
  EXPECT_FALSE(snap[1].running);
  runner.Cancel(queued);
  runner.Cancel(id);
  runner.WaitIdle();
  CommandQueue q;
  EXPECT_EQ(runner.Drain(q), 0);
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(runner.Busy());
}

TEST(TaskRunner, ExceptionBecomesErrorStatus) {
  TaskRunner runner(2);
  runner.Submit("broken", [](TaskContext&) -> CommandPtr { throw Error("disk on fire"); });
  runner.WaitIdle();
  CommandQueue q;
  EXPECT_EQ(runner.Drain(q), 1);
  AppState s;
  ApplyCommands(q, s);
  EXPECT_TRUE(s.status.is_error);
  EXPECT_EQ(s.status.text, "broken failed: disk on fire");
}

TEST(OrbitCamera, LooksAtTargetAndClamps) {
  OrbitView v;
  v.yaw_deg = 0;
  v.pitch_deg = 0;
  v.distance_m = 5;
  v.target[0] = v.target[1] = v.target[2] = 0;
  EXPECT_TRUE(OrbitEye(v).isApprox(Eigen::Vector3d(5, 0, 0)));
  // The target is straight ahead: camera space (0, 0, -5).
  const Eigen::Vector4d t = OrbitViewMatrix(v) * Eigen::Vector4d(0, 0, 0, 1);
  EXPECT_TRUE(t.head<3>().isApprox(Eigen::Vector3d(0, 0, -5), 1e-12));
  // +Z (up) projects above the centre of the viewport.
  Eigen::Vector2d px;
  const Eigen::Matrix4d clip = PerspectiveMatrix(45, 1.0, 0.1, 100) * OrbitViewMatrix(v);
  ASSERT_TRUE(ProjectToViewport(clip, {0, 0, 1}, {100, 100}, &px));
  EXPECT_NEAR(px.x(), 50, 1e-9);
  EXPECT_LT(px.y(), 50);
  EXPECT_FALSE(ProjectToViewport(clip, {10, 0, 0}, {100, 100}, &px)) << "behind the eye";

  OrbitRotate(&v, 0, 1e6);
  EXPECT_DOUBLE_EQ(v.pitch_deg, kMaxPitchDeg);
  OrbitZoom(&v, 1000);
  EXPECT_DOUBLE_EQ(v.distance_m, kMinDistanceM);
  OrbitRotate(&v, 1300, 0);  // yaw wraps into (-180, 180]
  EXPECT_LE(std::abs(v.yaw_deg), 180.0);
}

TEST(OrbitCamera, PanMovesTargetInViewPlane) {
  OrbitView v;
  v.yaw_deg = 0;
  v.pitch_deg = 0;
  v.distance_m = 10;
  v.target[0] = v.target[1] = v.target[2] = 0;
  OrbitPan(&v, 100, 0, 800);  // drag right: the scene follows, the target moves left
  EXPECT_NEAR(v.target[0], 0, 1e-12);
  EXPECT_LT(v.target[1], 0);  // looking down -X, "right" is -Y
  EXPECT_NEAR(v.target[2], 0, 1e-12);
}

TEST(RecentFiles, OrderDedupeLimitAndRoundTrip) {
  test::TempDir tmp;
  std::vector<fs::path> list;
  for (int i = 0; i < 12; ++i) AddRecentFile(&list, tmp / ("p" + std::to_string(i) + ".json"));
  AddRecentFile(&list, tmp / "p5.json");
  ASSERT_EQ(list.size(), static_cast<size_t>(kMaxRecentFiles));
  EXPECT_EQ(list.front(), tmp / "p5.json");
  EXPECT_EQ(std::count(list.begin(), list.end(), tmp / "p5.json"), 1);
  SaveRecentFiles(tmp / "cfg", list);
  EXPECT_EQ(LoadRecentFiles(tmp / "cfg"), list);
  test::WriteText(tmp / "cfg/recent.json", "garbage");
  EXPECT_TRUE(LoadRecentFiles(tmp / "cfg").empty());
}

TEST(FileBrowser, ListsFoldersFirstAndFilters) {
  test::TempDir tmp;
  fs::create_directory(tmp / "zdir");
  fs::create_directory(tmp / ".hidden");
  test::WriteText(tmp / "b.json", "{}");
  test::WriteText(tmp / "a.txt", "x");
  auto all = FileBrowserPanel::List(tmp.path(), false);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].name, "zdir");
  EXPECT_TRUE(all[0].is_dir);
  EXPECT_EQ(all[1].name, "a.txt");
  auto projects = FileBrowserPanel::List(tmp.path(), true);
  ASSERT_EQ(projects.size(), 2u);
  EXPECT_EQ(projects[1].name, "b.json");
  EXPECT_EQ(projects[1].size, 2u);
  EXPECT_TRUE(FileBrowserPanel::List(tmp / "missing", false).empty());
}

TEST(Shortcuts, UniqueAndDocumented) {
  std::set<std::tuple<int, bool, bool>> seen;
  for (const Shortcut& s : Shortcuts()) {
    EXPECT_TRUE(seen.insert({s.key, s.ctrl, s.shift}).second) << s.keys << " bound twice";
    EXPECT_STRNE(s.description, "");
  }
  EXPECT_STREQ(ShortcutKeys(Action::kRedo), "Ctrl+Shift+Z");
  EXPECT_STREQ(ShortcutKeys(Action::kHelp), "F1");
  EXPECT_STREQ(ShortcutKeys(Action::kToggleStatusBar), "");
}

}  // namespace
}  // namespace panopose::ui
