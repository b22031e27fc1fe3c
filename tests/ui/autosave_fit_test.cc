// Autosave + crash recovery (ui/autosave.h) and the fitted-skeleton overlay, on copies
// of the small synthetic project.
#include <opencv2/imgproc.hpp>

#include "engine/fit/fit_results_io.h"
#include "engine/session/project.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"
#include "ui/autosave.h"
#include "ui/player_view.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

TEST(Autosave, WrittenWhileDirtyOfferedOnReopenRecoveredAndRemovedOnSave) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiOptions o = DeterministicOptions();
  o.project = CopySmallProject(dir.path());
  o.autosave_s = 0;  // every change
  const fs::path autosave = ui::AutosavePath(o.project);
  Edit e;
  e.kind = EditKind::kOccluded;
  e.frame = 2;
  e.frame_end = 6;
  e.person = 1;
  {
    ui::GuiApp app(o);
    app.Frame();
    EXPECT_FALSE(fs::exists(autosave)) << "nothing to autosave while clean";
    app.commands().Emplace<ui::AddEditCommand>(e);
    app.Frame();
    app.Frame();
    ASSERT_TRUE(fs::exists(autosave));
  }  // destroyed without a clean exit, as a crash would
  ui::GuiApp app(o);
  ASSERT_TRUE(app.state().confirm.has_value()) << "recovery is offered";
  EXPECT_EQ(app.state().confirm->accept_label, "Recover");
  EXPECT_TRUE(app.state().project->edits.empty()) << "the saved file is what opened";
  app.commands().Push(app.state().confirm->on_discard());
  app.Frame();
  app.Frame();
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0], e);
  EXPECT_TRUE(app.state().Dirty());
  EXPECT_EQ(app.state().project->file, o.project);
  EXPECT_TRUE(app.state().tracking.Current(app.state().edits_version)) << "re-tracked with the recovered edits";
  app.commands().Emplace<ui::SaveProjectCommand>();
  app.Frame();
  app.Frame();
  EXPECT_FALSE(app.state().Dirty());
  EXPECT_FALSE(fs::exists(autosave)) << "saving leaves nothing to recover";
  EXPECT_EQ(LoadProject(o.project).edits.size(), 1u);
}

TEST(PlayerOverlay, FittedSkeletonIsReprojectedIntoEachView) {
  ChdirToSourceRoot();
  TempDir dir;
  // One made-up fitted person: a vertical neck-to-hip bone 3 m in front of cam_a.
  const Project src = LoadProject(SmallSynthProject());
  const RigCamera& cam = src.rig.cameras[src.rig.InputCameras()[0]];
  const Eigen::Vector3d forward = cam.world_from_model.col(0);
  const Eigen::Vector3d base = cam.position + 3.0 * Eigen::Vector3d(forward.x(), forward.y(), 0).normalized();
  FitResults fits;
  PersonFit pf;
  pf.person_id = 1;
  pf.frames.resize(kSmallFrames);
  for (FitFrame& f : pf.frames) {
    f.status = FitStatus::kFitted;
    for (int j = 0; j < kNumJoints; ++j) {
      f.pose.joints[j] = Eigen::Vector3d(base.x(), base.y(), 1.0);  // hips and legs
      f.pose.valid[j] = true;
    }
    f.pose.joints[kNeck] = Eigen::Vector3d(base.x(), base.y(), 1.5);
    f.pose.joints[kNose] = f.pose.joints[kREye] = f.pose.joints[kLEye] = f.pose.joints[kREar] =
        f.pose.joints[kLEar] = Eigen::Vector3d(base.x(), base.y(), 1.7);
  }
  fits.people.push_back(pf);
  SaveFitResults(fits, dir.path() / "skeletons.json");
  ASSERT_NO_THROW(LoadFitResults(dir.path() / "skeletons.json"));
  ui::GuiOptions o = DeterministicOptions();
  o.project = CopySmallProject(dir.path(), dir.path() / "skeletons.json");
  o.frame = 4;
  ui::GuiApp app(o);
  const cv::Mat on = app.Capture(2).clone();
  ASSERT_TRUE(app.state().tracking.fits) << app.state().project->results.skeletons << " "
                                         << app.state().project->Resolve(app.state().project->results.skeletons);
  app.view().player.overlays.skeleton = false;
  const cv::Mat off = app.Capture(2).clone();
  // Where the neck-hip midpoint projects in the view of cam_a, the overlay changed the image.
  const auto& pl = app.central().player();
  const int view = pl.cameras()[0] == cam.name ? 0 : 1;
  const auto mid = cam.ProjectWorld(Eigen::Vector3d(base.x(), base.y(), 1.25));
  ASSERT_TRUE(mid);
  const ui::ViewMapping m(cam.model->width(), cam.model->height(), pl.view_rect(view), app.view().player.views[view]);
  const int sx = int(std::lround(m.ScreenX(mid->x()))), sy = int(std::lround(m.ScreenY(mid->y())));
  const cv::Rect around(sx - 3, sy - 3, 7, 7);
  EXPECT_GT(MeanAbsDiff(on(around), off(around)), 20.0) << "no skeleton drawn at " << sx << "," << sy;
  // And nowhere far from it (a 60 px band above the head is untouched).
  const cv::Rect above(sx - 30, std::max(0, sy - 140), 60, 40);
  EXPECT_LT(MeanAbsDiff(on(above), off(above)), 0.5);
}

TEST(View3D, FittedSkeletonsAndTrailAreDrawn) {
  ChdirToSourceRoot();
  TempDir dir;
  // A made-up fitted person walking along +y at the rig's centre: a standing stick
  // figure (neck 1.5 m, head 1.7 m, hips and legs 1.0 m) moving 2 cm per frame.
  const Project src = LoadProject(SmallSynthProject());
  FitResults fits;
  PersonFit pf;
  pf.person_id = 2;
  pf.frames.resize(kSmallFrames);
  for (int n = 0; n < kSmallFrames; ++n) {
    FitFrame& f = pf.frames[n];
    f.status = FitStatus::kFitted;
    const double y = 1.0 + 0.02 * n;
    for (int j = 0; j < kNumJoints; ++j) {
      f.pose.joints[j] = Eigen::Vector3d(0.1 * (j % 3 - 1), y, 1.0);
      f.pose.valid[j] = true;
    }
    f.pose.joints[kNeck] = Eigen::Vector3d(0, y, 1.5);
    f.pose.joints[kNose] = Eigen::Vector3d(0, y, 1.7);
  }
  fits.people.push_back(pf);
  SaveFitResults(fits, dir.path() / "skeletons.json");
  ui::GuiOptions o = DeterministicOptions();
  o.project = CopySmallProject(dir.path(), dir.path() / "skeletons.json");
  o.frame = 30;
  o.view = "3d";
  ui::GuiApp app(o);
  const cv::Mat all = app.Capture(2).clone();
  ASSERT_TRUE(app.state().tracking.fits);
  app.view().player.overlays.trail = false;
  const cv::Mat no_trail = app.Capture(2).clone();
  app.view().player.overlays.skeleton = false;
  const cv::Mat none = app.Capture(2).clone();
  auto changed = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    cv::Mat g;
    cv::cvtColor(d, g, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(g > 30);
  };
  const int skeleton_px = changed(no_trail, none);
  const int trail_px = changed(all, no_trail);
  EXPECT_GT(skeleton_px, 40) << "no skeleton in the 3D view";
  EXPECT_GT(trail_px, 10) << "no trail in the 3D view";
  // A stick figure, not a repaint of the view.
  EXPECT_LT(skeleton_px, all.rows * all.cols / 50);
}

}  // namespace
}  // namespace panopose::test
