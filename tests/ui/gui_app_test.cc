// Builds the whole UI in-process (hidden window, offscreen, deterministic) and drives
// it with scripted mouse and keyboard input.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui_internal.h>  // FindWindowByName, to locate an open menu

#include "engine/core/error.h"
#include "engine/session/project.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

ui::GuiOptions TinyProject() {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = kTinyProjectRelative;
  return o;
}

TEST(GuiApp, OpensProjectFromOptions) {
  ui::GuiApp app(TinyProject());
  ASSERT_TRUE(app.state().HasProject());
  EXPECT_EQ(app.state().project->name, "studio-tiny");
  EXPECT_EQ(app.state().project->rig.cameras.size(), 3u);
  EXPECT_FALSE(app.state().Dirty());
  EXPECT_EQ(app.state().Title(), "studio-tiny \xE2\x80\x94 panopose");
  EXPECT_TRUE(app.Frame());
}

TEST(GuiApp, F1TogglesHelp) {
  ui::GuiApp app(DeterministicOptions());
  Driver d(&app);
  EXPECT_FALSE(app.view().show_help);
  d.Key(GLFW_KEY_F1);
  EXPECT_TRUE(app.view().show_help);
  EXPECT_NE(ImGui::FindWindowByName("Help \xE2\x80\x94 shortcuts"), nullptr);
  d.Key(GLFW_KEY_F1);
  EXPECT_FALSE(app.view().show_help);
}

TEST(GuiApp, CommandUndoRedoWithShortcuts) {
  ui::GuiApp app(TinyProject());
  Driver d(&app);
  app.commands().Emplace<ui::RenameProjectCommand>("renamed");
  d.Frames(1);
  EXPECT_EQ(app.state().project->name, "renamed");
  EXPECT_TRUE(app.state().Dirty());
  EXPECT_EQ(app.state().history.size(), 1u);

  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_EQ(app.state().project->name, "studio-tiny");
  EXPECT_FALSE(app.state().Dirty()) << "undo back to the saved state is clean";

  d.Key(GLFW_KEY_Z, /*ctrl=*/true, /*shift=*/true);
  EXPECT_EQ(app.state().project->name, "renamed");
  EXPECT_TRUE(app.state().Dirty());

  d.Key(GLFW_KEY_Z, true);
  d.Key(GLFW_KEY_Y, true);  // the alternative redo
  EXPECT_EQ(app.state().project->name, "renamed");
}

TEST(GuiApp, FailedCommandChangesNothingAndReports) {
  ui::GuiApp app(TinyProject());
  app.commands().Emplace<ui::SetVideoOffsetCommand>("third", 5);  // has no video
  app.Frame();
  EXPECT_EQ(app.state().history.size(), 0u);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("has no video"), std::string::npos);
}

TEST(GuiApp, ClickFileMenuThenNew) {
  ui::GuiApp app(DeterministicOptions());
  Driver d(&app);
  d.Frames(2);
  ASSERT_FALSE(app.state().HasProject());
  d.Click(20.f, ImGui::GetFrameHeight() * 0.5f);  // "File" in the main menu bar
  ImGuiWindow* menu = ImGui::FindWindowByName("##Menu_00");
  ASSERT_NE(menu, nullptr);
  ASSERT_TRUE(menu->Active) << "the File menu did not open";
  // "New" is the first item.
  d.Click(menu->Pos.x + 30.f, menu->Pos.y + ImGui::GetStyle().WindowPadding.y +
                                  ImGui::GetTextLineHeight() * 0.5f + 2.f);
  ASSERT_TRUE(app.state().HasProject());
  EXPECT_EQ(app.state().project->rig.InputCameras().size(), 2u);
  EXPECT_TRUE(app.state().Dirty()) << "a new project is unsaved";
}

TEST(GuiApp, TabShortcutAndOrbitDrag) {
  ui::GuiApp app(TinyProject());
  Driver d(&app);
  d.Key(GLFW_KEY_2, /*ctrl=*/true);
  d.Frames(1);
  EXPECT_EQ(app.view().tab, ui::CentralTab::k3D);
  const double yaw0 = app.view().orbit.yaw_deg, dist0 = app.view().orbit.distance_m;
  d.Drag(600, 400, 700, 400);  // left drag: orbit, 0.3° per pixel
  EXPECT_NEAR(app.view().orbit.yaw_deg, yaw0 - 30.0, 1e-6);
  d.Wheel(600, 400, 2.f);  // zoom in two notches
  EXPECT_NEAR(app.view().orbit.distance_m, dist0 * 0.81, 1e-6);
  d.Key(GLFW_KEY_1, true);
  d.Frames(1);
  EXPECT_EQ(app.view().tab, ui::CentralTab::kProject);
}

TEST(GuiApp, FrameNavigationKeys) {
  ui::GuiApp app(TinyProject());
  Driver d(&app);
  d.Key(GLFW_KEY_RIGHT);
  EXPECT_EQ(app.state().frame, 1);
  d.Key(GLFW_KEY_END);
  EXPECT_EQ(app.state().frame, 299);
  d.Key(GLFW_KEY_RIGHT);
  EXPECT_EQ(app.state().frame, 299) << "clamped at the last frame";
  d.Key(GLFW_KEY_HOME);
  EXPECT_EQ(app.state().frame, 0);
}

TEST(GuiApp, SaveAsThenReload) {
  TempDir tmp;
  ui::GuiApp app(TinyProject());
  app.commands().Emplace<ui::SetVideoOffsetCommand>("left", -7);
  app.commands().Emplace<ui::SaveProjectCommand>(tmp / "copy.json");
  app.Frame();
  ASSERT_FALSE(app.state().status.is_error) << app.state().status.text;
  EXPECT_FALSE(app.state().Dirty());
  const Project p = LoadProject(tmp / "copy.json");
  EXPECT_EQ(p.VideoFor("left")->time_offset_frames, -7);
  // Relative video paths were rebased so they still point at the same files.
  EXPECT_EQ(p.Resolve(p.VideoFor("right")->path),
            fs::absolute(fs::path(PANOPOSE_SOURCE_DIR) / "tests/ui/data/videos/right.mp4")
                .lexically_normal());
  ASSERT_FALSE(app.state().recent.empty());
  EXPECT_EQ(app.state().recent.front(), fs::absolute(tmp / "copy.json").lexically_normal());
  EXPECT_TRUE(app.state().config_dir.empty()) << "deterministic mode persists nothing";
}

TEST(GuiApp, QuitWithUnsavedChangesAsksFirst) {
  ui::GuiApp app(TinyProject());
  Driver d(&app);
  app.commands().Emplace<ui::RenameProjectCommand>("changed");
  d.Frames(1);
  d.Key(GLFW_KEY_Q, true);
  EXPECT_FALSE(app.state().quit);
  ASSERT_TRUE(app.state().confirm.has_value());
  ImGuiWindow* dialog = ImGui::FindWindowByName("Confirm###confirm");
  ASSERT_NE(dialog, nullptr);
  EXPECT_TRUE(dialog->Active) << "the unsaved-changes dialog is not shown";
  app.commands().Push(app.state().confirm->on_discard());  // what "Discard" emits
  EXPECT_FALSE(app.Frame());
  EXPECT_TRUE(app.state().quit);
}

TEST(GuiApp, BackgroundTaskResultArrivesThroughQueue) {
  ui::GuiApp app(TinyProject());
  app.tasks().Submit("demo job", [](ui::TaskContext& ctx) -> ui::CommandPtr {
    ctx.SetProgress(1.f, "done");
    return std::make_unique<ui::SetStatusCommand>("job finished", false);
  });
  app.tasks().WaitIdle();
  EXPECT_NE(app.state().status.text, "job finished") << "applied only on the UI thread";
  app.Frame();
  EXPECT_EQ(app.state().status.text, "job finished");
}

TEST(GuiApp, OpenShortcutShowsFileBrowser) {
  ui::GuiApp app(TinyProject());
  Driver d(&app);
  d.Key(GLFW_KEY_O, true);
  EXPECT_EQ(app.view().file_browser, ui::FileBrowserMode::kOpen);
  EXPECT_NE(ImGui::FindWindowByName("Open project###filebrowser"), nullptr);
  d.Key(GLFW_KEY_ESCAPE);
  EXPECT_EQ(app.view().file_browser, ui::FileBrowserMode::kClosed);
}

TEST(GuiApp, BadProjectIsAnErrorInDeterministicMode) {
  TempDir tmp;
  WriteText(tmp / "bad.json", "{ not json");
  ui::GuiOptions o = DeterministicOptions();
  o.project = tmp / "bad.json";
  EXPECT_THROW(ui::GuiApp app(o), Error);
}

}  // namespace
}  // namespace panopose::test
