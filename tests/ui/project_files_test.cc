// File › New project from videos, Import detections and Export results, driven
// through the commands and tasks their dialogs emit, with files in a temp folder:
// the project the wizard writes opens in the CLI; importing the small project's
// detection sources into a bare project gives it tracking (undo removes them); the
// exported tracks and skeletons are the GUI's; bad input is an error naming the file.
#include "ui/project_files.h"

#include <cstdlib>
#include <fstream>

#include "engine/camera/rig.h"
#include "engine/core/error.h"
#include "engine/fit/fit_results_io.h"
#include "engine/track/track_project.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"
#include "ui/fitting.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

// Runs the app until its background tasks finished and their results are applied.
void Settle(ui::GuiApp& app) {
  app.tasks().WaitIdle();
  app.Capture(2);
}

ui::NewProjectForm FormOnSmallVideos(const fs::path& dir) {
  const Project small = LoadProject(SmallSynthProject());
  ui::NewProjectForm f;
  f.name = "from videos";
  f.video_a = small.Resolve(small.videos[0].path).string();
  f.video_b = small.Resolve(small.videos[1].path).string();
  f.baseline_m = 2.5;
  f.height_m = 1.2;
  f.project_file = (dir / "sub" / "new.panopose.json").string();
  fs::create_directories(dir / "sub");
  return f;
}

TEST(ProjectFiles, NewProjectFromTwoVideosAndARig) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiApp app(DeterministicOptions());
  app.view().show_new_project = true;  // File › New project from videos…
  app.Capture(2);
  const ui::NewProjectForm form = FormOnSmallVideos(dir.path());
  app.commands().Emplace<ui::CreateProjectCommand>(form);
  app.Capture(2);
  ASSERT_TRUE(app.state().HasProject()) << app.state().status.text;
  EXPECT_FALSE(app.state().status.is_error) << app.state().status.text;
  const Project& p = *app.state().project;
  EXPECT_EQ(p.name, "from videos");
  EXPECT_EQ(p.frame_count, kSmallFrames);
  ASSERT_EQ(p.videos.size(), 2u);
  EXPECT_TRUE(p.videos[0].path.is_relative()) << p.videos[0].path;
  EXPECT_TRUE(fs::exists(p.Resolve(p.videos[0].path)));
  const auto in = p.rig.InputCameras();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_NEAR((p.rig.cameras[in[0]].position - p.rig.cameras[in[1]].position).norm(), 2.5, 1e-9);
  EXPECT_NEAR(p.rig.cameras[in[0]].position.z(), 1.2, 1e-9);
  EXPECT_FALSE(app.state().Dirty());
  // The CLI opens it.
  const std::string cmd =
      std::string(PANOPOSE_BINARY) + " info " + form.project_file + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(app.view().tab, ui::CentralTab::kPlayer);  // its videos exist

  // With a rig file instead: the rig's cameras.
  Stereo360RigOptions ro;
  ro.baseline_m = 4.0;
  ro.width = 480;
  ro.height = 240;
  const fs::path rig_file = dir.path() / "rig.json";
  SaveRig(MakeStereo360Rig(ro), rig_file);
  ui::NewProjectForm f2 = form;
  f2.rig_file = rig_file.string();
  f2.project_file = (dir.path() / "second.panopose.json").string();
  const Project p2 = ui::ProjectFromForm(f2);
  const auto in2 = p2.rig.InputCameras();
  EXPECT_NEAR((p2.rig.cameras[in2[0]].position - p2.rig.cameras[in2[1]].position).norm(), 4.0,
              1e-9);

  // A missing video: an error naming the file, the open project stays.
  ui::NewProjectForm bad = form;
  bad.video_b = (dir.path() / "nope.mp4").string();
  bad.project_file = (dir.path() / "bad.panopose.json").string();
  app.commands().Emplace<ui::CreateProjectCommand>(bad);
  app.Capture(1);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("nope.mp4"), std::string::npos) << app.state().status.text;
  EXPECT_EQ(app.state().project->name, "from videos");
  EXPECT_FALSE(fs::exists(bad.project_file));
  // A broken rig file: named.
  std::ofstream(dir.path() / "broken_rig.json") << "{ \"cameras\": 3 }";
  bad = form;
  bad.rig_file = (dir.path() / "broken_rig.json").string();
  try {
    ui::ProjectFromForm(bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken_rig.json"), std::string::npos) << e.what();
  }
}

TEST(ProjectFiles, ImportDetectionsGivesTrackingAndUndoRemovesThem) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiApp app(DeterministicOptions());
  app.commands().Emplace<ui::CreateProjectCommand>(FormOnSmallVideos(dir.path()));
  app.Capture(2);
  ASSERT_TRUE(app.state().HasProject());
  EXPECT_FALSE(app.state().tracking.result);  // no detections yet
  app.view().show_import = true;              // File › Import detections…
  app.Capture(1);
  // The small project's sources (COCO segments, OpenPose joints per camera), mapped to
  // the new rig's camera names (the same: both are MakeStereo360Rig).
  const Project small = LoadProject(SmallSynthProject());
  // (Until both cameras have segments the tracking says what is missing.)
  for (size_t i = 0; i < small.detections.size(); ++i) {
    DetectionSource s = small.detections[i];
    s.path = small.Resolve(s.path);
    ui::SubmitImportDetections(app.tasks(), *app.state().project, s);
    Settle(app);
    ASSERT_EQ(app.state().project->detections.size(), i + 1) << app.state().status.text;
    EXPECT_EQ(app.state().history.NextUndo()->Name(),
              std::string("Import ") + ToString(s.format) + " detections for " + s.camera);
  }
  Settle(app);
  EXPECT_FALSE(app.state().status.is_error) << app.state().status.text;
  ASSERT_TRUE(app.state().tracking.result) << app.state().tracking.error;
  EXPECT_EQ(app.state().tracking.result->frames.size(), size_t(kSmallFrames));
  EXPECT_TRUE(app.state().Dirty());
  // Importing the same source again is refused.
  DetectionSource again = small.detections[0];
  again.path = small.Resolve(again.path);
  ui::SubmitImportDetections(app.tasks(), *app.state().project, again);
  Settle(app);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_EQ(app.state().project->detections.size(), small.detections.size());

  // Undo removes the last import.
  app.commands().Emplace<ui::UndoCommand>();
  app.Capture(1);
  EXPECT_EQ(app.state().project->detections.size(), small.detections.size() - 1);

  // Bad input: named in the error status, nothing added.
  const size_t n = app.state().project->detections.size();
  ui::SubmitImportDetections(
      app.tasks(), *app.state().project,
      {small.detections[0].camera, DetectionFormat::kOpenPoseJson, dir.path() / "missing"});
  Settle(app);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("missing"), std::string::npos) << app.state().status.text;
  const fs::path broken = dir.path() / "broken_coco.json";
  std::ofstream(broken) << "{ \"images\": [ { \"id\": 1 ";
  ui::SubmitImportDetections(app.tasks(), *app.state().project,
                             {small.detections[0].camera, DetectionFormat::kCocoJson, broken});
  Settle(app);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("broken_coco.json"), std::string::npos)
      << app.state().status.text;
  EXPECT_EQ(app.state().project->detections.size(), n);
}

TEST(ProjectFiles, ExportTracksAndSkeletons) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiOptions o = DeterministicOptions();
  o.project = CopySmallProject(dir.path());
  ui::GuiApp app(o);
  app.Capture(2);
  ASSERT_TRUE(app.state().tracking.result);
  app.view().show_export = true;  // File › Export results…
  app.Capture(1);
  // Skeletons before any fit: a clear error.
  ui::SubmitExportResults(app.tasks(), app.state(), "out", {});
  Settle(app);
  EXPECT_TRUE(app.state().status.is_error);
  EXPECT_NE(app.state().status.text.find("no fitted skeletons"), std::string::npos)
      << app.state().status.text;
  app.commands().Emplace<ui::RequestFitCommand>();
  app.Capture(2);
  ASSERT_TRUE(app.state().tracking.fits);
  ui::SubmitExportResults(app.tasks(), app.state(), "out", {});
  Settle(app);
  ASSERT_FALSE(app.state().status.is_error) << app.state().status.text;
  const fs::path out = dir.path() / "out";
  EXPECT_NE(app.state().status.text.find(out.string()), std::string::npos)
      << app.state().status.text;
  // Tracks: the GUI's result; MOT CSV per camera.
  const TracksFile tracks = ReadTracks(out / "tracks.json");
  ASSERT_EQ(tracks.result.frames.size(), app.state().tracking.result->frames.size());
  for (size_t n = 0; n < tracks.result.frames.size(); ++n)
    for (int c = 0; c < 2; ++c)
      EXPECT_EQ(tracks.result.frames[n].segment_person[c],
                app.state().tracking.result->frames[n].segment_person[c]);
  for (const auto& cam : app.state().tracking.segments->cameras) {
    EXPECT_TRUE(fs::exists(out / (cam + ".mot.txt")));
    EXPECT_GT(fs::file_size(out / (cam + ".mot.txt")), 0u);
  }
  // Skeletons: BVH, TRC, CSV, JSON per fitted person.
  for (const PersonFit& p : app.state().tracking.fits->people)
    for (const char* ext : {"bvh", "trc", "csv", "json"}) {
      const fs::path f = out / ("person_" + std::to_string(p.person_id) + "." + ext);
      EXPECT_TRUE(fs::exists(f)) << f;
    }
}

TEST(ProjectFiles, BrowseFillsTheDialogsPathFields) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiApp app(DeterministicOptions());
  app.view().show_new_project = true;
  app.Capture(1);
  // "Browse…" beside a field opens the file browser in pick mode (any file, folders
  // too); its choice fills that field.
  using Panel = ui::FilesDialogsPanel;
  app.view().pick_field = Panel::kVideoA;
  app.view().file_browser = ui::FileBrowserMode::kPick;
  app.Capture(2);
  EXPECT_EQ(app.view().file_browser, ui::FileBrowserMode::kPick);
  app.view().picked = (dir.path() / "left.mp4").string();  // what "Choose" sets
  app.view().file_browser = ui::FileBrowserMode::kClosed;
  app.Capture(1);
  EXPECT_EQ(app.files_dialogs().new_project_form().video_a, (dir.path() / "left.mp4").string());
  EXPECT_FALSE(app.view().picked);
  app.view().pick_field = Panel::kRigFile;
  app.view().picked = (dir.path() / "rig.json").string();
  app.Capture(1);
  EXPECT_EQ(app.files_dialogs().new_project_form().rig_file, (dir.path() / "rig.json").string());
  EXPECT_EQ(app.files_dialogs().new_project_form().video_a, (dir.path() / "left.mp4").string());
}

}  // namespace
}  // namespace panopose::test
