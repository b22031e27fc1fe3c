// The Project tab's sync estimate: on two synthetic videos with a known offset the
// task proposes the second video's offset; Apply sets it through the undoable
// offset command; a still video gives an error status naming it.
#include "ui/sync_estimate.h"

#include "engine/session/project.h"
#include "tests/engine/sync/sync_test_videos.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

fs::path SyncProject(const TempDir& dir, bool still_b) {
  WriteSyncTestVideo(dir / "a.mp4", 20, 120);
  if (still_b) {
    VideoFileWriter w(dir / "b.mp4", cv::Size(160, 80), 30.0);
    for (int n = 0; n < 120; ++n) w.Write(SyncTestScene(0));
  } else {
    WriteSyncTestVideo(dir / "b.mp4", 20 + 4, 120);  // the same moment: b frame = a frame - 4
  }
  Stereo360RigOptions ro;
  ro.width = 160;
  ro.height = 80;
  Project p;
  p.name = "sync";
  p.rig = MakeStereo360Rig(ro);
  p.frame_count = 120;
  p.videos = {{p.rig.cameras[0].name, "a.mp4", 0}, {p.rig.cameras[1].name, "b.mp4", 0}};
  const fs::path file = dir / "sync.panopose.json";
  SaveProject(&p, file);
  return file;
}

TEST(SyncEstimate, ProposesTheOffsetAndApplyIsUndoable) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiOptions o = DeterministicOptions();
  o.project = SyncProject(dir, false);
  ui::GuiApp app(o);
  app.view().tab = ui::CentralTab::kProject;
  app.view().tab_changed = true;
  app.Capture(2);
  SyncOptions so;
  so.max_offset = 30;
  ui::SubmitSyncEstimate(app.tasks(), app.state(), so);
  app.tasks().WaitIdle();
  app.Capture(2);
  ASSERT_TRUE(app.state().confirm) << app.state().status.text;
  EXPECT_NE(app.state().confirm->text.find("offset -4 frames"), std::string::npos)
      << app.state().confirm->text;
  EXPECT_EQ(app.state().confirm->accept_label, "Apply");
  const std::string cam_b = app.state().project->videos[1].camera;
  // "Apply" (the dialog's button pushes on_discard()).
  app.commands().Push(app.state().confirm->on_discard());
  app.commands().Emplace<ui::DismissConfirmCommand>();
  app.Capture(2);
  EXPECT_EQ(app.state().project->VideoFor(cam_b)->time_offset_frames, -4);
  EXPECT_TRUE(app.state().Dirty());
  app.commands().Emplace<ui::UndoCommand>();
  app.Capture(1);
  EXPECT_EQ(app.state().project->VideoFor(cam_b)->time_offset_frames, 0);
}

TEST(SyncEstimate, AStillVideoIsAnErrorNamingIt) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiOptions o = DeterministicOptions();
  o.project = SyncProject(dir, true);
  ui::GuiApp app(o);
  app.Capture(2);
  ui::SubmitSyncEstimate(app.tasks(), app.state());
  app.tasks().WaitIdle();
  app.Capture(2);
  EXPECT_FALSE(app.state().confirm);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("b.mp4: no motion to sync on"), std::string::npos)
      << app.state().status.text;
}

}  // namespace
}  // namespace panopose::test
