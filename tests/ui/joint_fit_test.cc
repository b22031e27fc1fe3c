// Dragging a 2D joint (joint_fix edits) and fitting from the GUI, on the small
// synthetic project: the drag through the real input path (Ctrl + drag, J mode,
// a rolled and zoomed view), undo/redo, the overlay; Fit skeletons equal to the
// engine's and `panopose run`'s fit, re-fit after a joint fix using the fixed joint,
// and cancelling a fit.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>

#include "engine/core/error.h"
#include "engine/fit/fit_inputs.h"
#include "engine/fit/fit_results_io.h"
#include "engine/session/joint_fixes.h"
#include "engine/session/result_paths.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/app_commands.h"
#include "ui/fitting.h"
#include "ui/player_view.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

// A tracked person's present 2D joint in view `view` at the current frame, as shown
// on screen (the first copy the view shows).
struct JointTarget {
  int tracker_camera = -1, segment = -1, person = -1, joint = -1;
  Eigen::Vector2d px;
  ImVec2 screen;
};

ui::ViewMapping Mapping(ui::GuiApp& app, int view) {
  const auto& pl = app.central().player();
  const Project& p = *app.state().project;
  const auto& model = p.rig.cameras[p.rig.Find(pl.cameras()[view])].model;
  return ui::ViewMapping(model->width(), model->height(), pl.view_rect(view),
                         app.view().player.views[view]);
}

JointTarget FindJoint(ui::GuiApp& app, int view, int skip_person = -1) {
  const auto& pl = app.central().player();
  const ui::AppState& s = app.state();
  JointTarget t;
  for (int c = 0; c < 2; ++c)
    if (s.tracking.segments->cameras[c] == pl.cameras()[view]) t.tracker_camera = c;
  const auto& frame = s.tracking.segments->detections[t.tracker_camera].frames[s.frame];
  const ui::ViewMapping m = Mapping(app, view);
  const ui::ScreenRect r = m.rect();
  for (size_t i = 0; i < frame.segments.size(); ++i) {
    const int person = s.tracking.result->frames[s.frame].segment_person[t.tracker_camera][i];
    if (!frame.segments[i].pose || person < 0 || person == skip_person) continue;
    for (int j : {kNeck, kRHip, kLHip, kRShoulder, kLShoulder}) {
      const Keypoint2D& k = frame.segments[i].pose->joints[j];
      if (!k.present()) continue;
      const std::vector<int> shifts = m.Shifts(k.px.x(), k.px.x());
      if (shifts.empty()) continue;
      const ImVec2 sp(m.ScreenX(k.px.x(), shifts[0]), m.ScreenY(k.px.y()));
      // Away from the view's edges, so that a 20 px drag stays inside.
      if (sp.x < r.x + 30 || sp.x > r.x + r.w - 30 || sp.y < r.y + 30 || sp.y > r.y + r.h - 30)
        continue;
      // And no other joint on top of it (the grab takes the nearest).
      bool crowded = false;
      for (size_t i2 = 0; i2 < frame.segments.size() && !crowded; ++i2)
        if (frame.segments[i2].pose)
          for (int j2 = 0; j2 < kNumJoints; ++j2) {
            if ((i2 == i && j2 == j) || !frame.segments[i2].pose->joints[j2].present()) continue;
            const Eigen::Vector2d q = frame.segments[i2].pose->joints[j2].px;
            for (int k2 : m.Shifts(q.x(), q.x()))
              crowded =
                  crowded || std::hypot(m.ScreenX(q.x(), k2) - sp.x, m.ScreenY(q.y()) - sp.y) < 3.f;
          }
      if (crowded) continue;
      t.segment = static_cast<int>(i);
      t.person = person;
      t.joint = j;
      t.px = k.px;
      t.screen = sp;
      return t;
    }
  }
  return t;
}

ui::GuiOptions Options(const fs::path& project, int frame) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions(1280, 720);
  o.project = project;
  o.frame = frame;
  return o;
}

TEST(JointDrag, CtrlDragAddsOneJointFixUndoRedo) {
  ui::GuiApp app(Options(SmallSynthProject(), 6));
  Driver d(&app);
  d.Frames(2);
  const JointTarget t = FindJoint(app, 0);
  ASSERT_GE(t.joint, 0) << "no draggable joint in view 0";
  const ui::ViewMapping m = Mapping(app, 0);
  const cv::Mat before = app.Capture(1).clone();
  // ImGui floors the mouse position.
  const ImVec2 to(std::floor(t.screen.x) + 20.f, std::floor(t.screen.y) - 12.f);
  d.Hold(/*ctrl=*/true, false);
  d.Drag(t.screen.x, t.screen.y, to.x, to.y, 6);
  d.Hold(false, false);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit e = app.state().project->edits[0];
  EXPECT_EQ(e.kind, EditKind::kJointFix);
  EXPECT_EQ(e.person, t.person);
  EXPECT_EQ(e.camera, app.state().tracking.segments->cameras[t.tracker_camera]);
  EXPECT_EQ(e.frame, 6);
  EXPECT_EQ(e.joint, t.joint);
  EXPECT_NEAR(e.position.x(), m.ImageX(to.x), 1e-3);
  EXPECT_NEAR(e.position.y(), m.ImageY(to.y), 1e-3);
  EXPECT_NEAR((e.position - t.px).norm(), std::hypot(20.0, 12.0) / m.scale(), 1.0);
  EXPECT_EQ(app.state().history.NextUndo()->Name(), ui::DescribeEdit(e));
  EXPECT_FALSE(app.central().player().joint_drag().active);
  // The overlay shows the joint where it was dropped (a ring marks the fix).
  const cv::Mat after = app.Capture(1).clone();
  const cv::Rect at(int(to.x) - 6, int(to.y) - 6, 13, 13);
  EXPECT_GT(MeanAbsDiff(after(at), before(at)), 10.0);
  // No segment was selected by the drag.
  EXPECT_EQ(app.view().player.selection.segment, -1);

  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_TRUE(app.state().project->edits.empty());
  const cv::Mat undone = app.Capture(1).clone();
  EXPECT_LT(MeanAbsDiff(undone(at), before(at)), 1.0);
  d.Key(GLFW_KEY_Z, true, /*shift=*/true);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0], e);
  // The tracker ignores joint fixes; the re-track is current again.
  d.Frames(1);
  EXPECT_TRUE(app.state().tracking.Current(app.state().edits_version));
}

TEST(JointDelete, DeleteKeyOnAHoveredJointInMoveJointsModeUndoRedo) {
  ui::GuiApp app(Options(SmallSynthProject(), 6));
  Driver d(&app);
  d.Frames(2);
  const JointTarget t = FindJoint(app, 0);
  ASSERT_GE(t.joint, 0) << "no joint in view 0";
  const std::string cam = app.state().tracking.segments->cameras[t.tracker_camera];
  // Without Move joints mode, pointing at a joint and pressing Delete does nothing.
  d.MoveTo(t.screen.x, t.screen.y);
  EXPECT_FALSE(app.view().player.hover_joint.valid());
  d.Key(GLFW_KEY_DELETE);
  EXPECT_TRUE(app.state().project->edits.empty());
  EXPECT_FALSE(app.state().status.is_error);

  d.MoveTo(-1000.f, -1000.f);
  const cv::Mat clean = app.Capture(1).clone();
  d.Key(GLFW_KEY_J);
  ASSERT_TRUE(app.view().player.move_joints);
  d.MoveTo(t.screen.x + 1.f, t.screen.y);
  const ui::JointRef h = app.view().player.hover_joint;
  ASSERT_TRUE(h.valid()) << "the joint under the mouse is found";
  EXPECT_EQ(h.person, t.person);
  EXPECT_EQ(h.joint, t.joint);
  EXPECT_EQ(h.camera, cam);
  const cv::Mat before = app.Capture(1).clone();
  d.Key(GLFW_KEY_DELETE);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit e = app.state().project->edits[0];
  EXPECT_EQ(e.kind, EditKind::kJointFix);
  EXPECT_TRUE(e.missing);
  EXPECT_EQ(e.person, t.person);
  EXPECT_EQ(e.camera, cam);
  EXPECT_EQ(e.frame, 6);
  EXPECT_EQ(e.joint, t.joint);
  EXPECT_EQ(app.state().history.NextUndo()->Name(),
            "Delete joint " + std::to_string(t.joint) + " of P" + std::to_string(t.person) + " at frame 6");
  // The overlay: a red cross where the joint was (and no white joint dot).
  d.MoveTo(-1000.f, -1000.f);  // no hover ring
  const cv::Mat after = app.Capture(1).clone();
  const cv::Rect at(int(t.screen.x) - 5, int(t.screen.y) - 5, 11, 11);
  EXPECT_GT(MeanAbsDiff(after(at), before(at)), 10.0);
  int red = 0;
  for (int y = at.y; y < at.y + at.height; ++y)
    for (int x = at.x; x < at.x + at.width; ++x) {
      const cv::Vec3b p = after.at<cv::Vec3b>(y, x);  // BGR
      red += p[2] > 200 && p[1] < 120 && p[0] < 120;
    }
  EXPECT_GT(red, 4) << "no red cross at the deleted joint";
  // The fit's input (ObservationsFromTracks, as Fit skeletons builds it) lacks it.
  const ui::AppState& s = app.state();
  ASSERT_TRUE(s.tracking.Current(s.edits_version));
  const Project& p = *s.project;
  const int ci = p.rig.Find(cam);
  const LoadedObservations with = ObservationsFromTracks(p.rig, *s.tracking.segments, *s.tracking.result, &p.edits);
  const LoadedObservations without = ObservationsFromTracks(p.rig, *s.tracking.segments, *s.tracking.result);
  auto view_of = [&](const LoadedObservations& o) -> const Pose2D* {
    for (const PersonObservations& po : o.people)
      if (po.person_id == t.person && po.frames[6][ci]) return &*po.frames[6][ci];
    return nullptr;
  };
  ASSERT_TRUE(view_of(without) && view_of(with));
  EXPECT_TRUE(view_of(without)->joints[t.joint].present());
  EXPECT_FALSE(view_of(with)->joints[t.joint].present());
  EXPECT_EQ(view_of(with)->NumPresent(), view_of(without)->NumPresent() - 1);
  // A deleted joint cannot be grabbed or deleted again: nothing is under the mouse.
  d.MoveTo(t.screen.x, t.screen.y);
  const ui::JointRef h2 = app.view().player.hover_joint;
  EXPECT_FALSE(h2.valid() && h2.person == t.person && h2.joint == t.joint);

  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_TRUE(app.state().project->edits.empty());
  d.MoveTo(-1000.f, -1000.f);
  const cv::Mat undone = app.Capture(1).clone();
  EXPECT_LT(MeanAbsDiff(undone(at), clean(at)), 1.0) << "undo restores the joint";
  d.Key(GLFW_KEY_Z, true, /*shift=*/true);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0], e);
}

// An unassigned (grey) skeleton: in Move joints mode, A gives it to the edit bar's
// person (a pose_attach edit); it is then drawn in that person's colour, its joints
// can be grabbed as theirs, and the fit's input takes it. Undo removes it.
TEST(PoseAttach, AKeyGivesTheHoveredGreySkeletonToPUndoRedo) {
  ui::GuiApp app(Options(SmallSynthProject(), 6));
  Driver d(&app);
  d.Frames(2);
  const JointTarget t = FindJoint(app, 0);
  ASSERT_GE(t.joint, 0);
  // A detected skeleton no segment took: a copy of a tracked one, 40 px towards the
  // view's centre.
  auto segs = std::make_shared<ProjectSegments>(*app.state().tracking.segments);
  FrameDetections& fd = segs->detections[t.tracker_camera].frames[6];
  Pose2D extra = *fd.segments[t.segment].pose;
  const ui::ScreenRect rect = Mapping(app, 0).rect();
  const double dx = t.screen.x < rect.x + 0.5f * rect.w ? 40 : -40;
  const double w = Mapping(app, 0).image_w();
  for (Keypoint2D& k : extra.joints)
    if (k.present()) k.px.x() = std::fmod(k.px.x() + dx + w, w);
  fd.poses.push_back(extra);
  app.state().tracking.segments = segs;
  const std::string cam = segs->cameras[t.tracker_camera];
  d.Frames(1);
  const ui::ViewMapping m = Mapping(app, 0);
  const Eigen::Vector2d jp = extra.joints[t.joint].px;  // a joint to point at
  const std::vector<int> shifts = m.Shifts(jp.x(), jp.x());
  ASSERT_FALSE(shifts.empty());
  const ImVec2 at(m.ScreenX(jp.x(), shifts[0]), m.ScreenY(jp.y()));
  // Not in Move joints mode: A does nothing.
  d.MoveTo(at.x, at.y);
  EXPECT_FALSE(app.view().player.hover_skeleton.valid());
  d.Key(GLFW_KEY_A);
  EXPECT_TRUE(app.state().project->edits.empty());
  d.Key(GLFW_KEY_J);
  d.MoveTo(at.x + 1.f, at.y);
  ASSERT_TRUE(app.view().player.hover_skeleton.valid()) << "the grey skeleton under the mouse";
  EXPECT_FALSE(app.view().player.hover_joint.valid());
  const int target = 7;
  app.view().player.target_person = target;
  d.MoveTo(-1000.f, -1000.f);
  const cv::Mat grey = app.Capture(1).clone();
  d.MoveTo(at.x + 1.f, at.y);
  d.Key(GLFW_KEY_A);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit e = app.state().project->edits[0];
  EXPECT_EQ(e.kind, EditKind::kPoseAttach);
  EXPECT_EQ(e.person, target);
  EXPECT_EQ(e.camera, cam);
  EXPECT_EQ(e.frame, 6);
  EXPECT_NEAR((e.position - *PoseReferencePoint(extra, m.image_w())).norm(), 0.0, 1e-9);
  EXPECT_EQ(app.state().history.NextUndo()->Name(), "Attach " + cam + " skeleton at frame 6 to P7");
  d.Frames(2);
  app.state().tracking.segments = segs;  // (a re-track may have reloaded them)
  d.Frames(1);
  // Drawn in P7's colour now: the pixels around that joint changed.
  d.MoveTo(-1000.f, -1000.f);
  const cv::Mat coloured = app.Capture(1).clone();
  const cv::Rect box(int(at.x) - 6, int(at.y) - 6, 13, 13);
  EXPECT_GT(MeanAbsDiff(coloured(box), grey(box)), 3.0);
  // Its joints are P7's to move: the joint under the mouse is found as P7's.
  d.MoveTo(at.x + 1.f, at.y);
  const ui::JointRef h = app.view().player.hover_joint;
  ASSERT_TRUE(h.valid());
  EXPECT_EQ(h.person, target);
  EXPECT_EQ(h.joint, t.joint);
  // The fit's input: P7 has that skeleton in that view.
  const ui::AppState& s = app.state();
  const Project& p = *s.project;
  const LoadedObservations obs = ObservationsFromTracks(p.rig, *s.tracking.segments, *s.tracking.result, &p.edits);
  const int ci = p.rig.Find(cam);
  const PersonObservations* p7 = nullptr;
  for (const PersonObservations& po : obs.people)
    if (po.person_id == target) p7 = &po;
  ASSERT_NE(p7, nullptr);
  ASSERT_TRUE(p7->frames[6][ci]);
  EXPECT_EQ(p7->frames[6][ci]->joints[t.joint].px, jp);
  d.Key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_TRUE(app.state().project->edits.empty());
  d.Key(GLFW_KEY_Z, true, /*shift=*/true);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  EXPECT_EQ(app.state().project->edits[0], e);
}

TEST(JointDrag, MoveJointsModeOnARolledZoomedViewIsWrapAware) {
  ui::GuiApp app(Options(SmallSynthProject(), 9));
  Driver d(&app);
  d.Frames(2);
  d.Key(GLFW_KEY_J);
  ASSERT_TRUE(app.view().player.move_joints);
  app.view().player.views[0].roll = 0.55f;
  app.view().player.views[0].zoom = 1.5f;
  d.Frames(2);
  const JointTarget t = FindJoint(app, 0);
  ASSERT_GE(t.joint, 0);
  const ui::ViewMapping m = Mapping(app, 0);
  const ImVec2 to(std::floor(t.screen.x) - 25.f, std::floor(t.screen.y) + 8.f);
  d.Drag(t.screen.x, t.screen.y, to.x, to.y, 5);  // no modifier: the mode
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  const Edit& e = app.state().project->edits[0];
  EXPECT_EQ(e.joint, t.joint);
  EXPECT_GE(e.position.x(), 0.0);
  EXPECT_LT(e.position.x(), m.image_w());
  EXPECT_NEAR(e.position.x(), m.ImageX(to.x), 1e-3);
  EXPECT_NEAR(e.position.y(), m.ImageY(to.y), 1e-3);
  // The fixed joint is 25 screen px left of the original, whatever the roll: measured
  // on the circle (shortest difference), in source pixels.
  const double dx = ui::UnwrapNear(e.position.x(), t.px.x(), m.image_w()) - t.px.x();
  EXPECT_NEAR(dx, -25.0 / m.scale(), 1.0);
  // A plain click (no drag) in the mode adds nothing.
  d.Click(t.screen.x + 200.f, t.screen.y);
  EXPECT_EQ(app.state().project->edits.size(), 1u);
}

// Tracks + fit by the engine alone, as `panopose run` does it.
FitResults EngineFit(const Project& p, const ProjectSegments& segs, const TrackResult& tracks) {
  auto r = ui::FitFromTracks(p, segs, tracks);
  return *r;
}

double MaxJointDifference(const FitResults& a, const FitResults& b) {
  double worst = 0;
  EXPECT_EQ(a.people.size(), b.people.size());
  for (size_t i = 0; i < std::min(a.people.size(), b.people.size()); ++i) {
    EXPECT_EQ(a.people[i].person_id, b.people[i].person_id);
    for (size_t f = 0; f < std::min(a.people[i].frames.size(), b.people[i].frames.size()); ++f)
      for (int j = 0; j < kNumJoints; ++j)
        if (a.people[i].frames[f].pose.valid[j] && b.people[i].frames[f].pose.valid[j])
          worst = std::max(
              worst,
              (a.people[i].frames[f].pose.joints[j] - b.people[i].frames[f].pose.joints[j]).norm());
  }
  return worst;
}

TEST(FitFromGui, FitSkeletonsThenRefitAfterAJointFix) {
  TempDir dir;
  ui::GuiApp app(Options(CopySmallProject(dir.path()), 6));
  Driver d(&app);
  d.Frames(2);
  ASSERT_TRUE(app.state().tracking.Current(app.state().edits_version));
  ASSERT_FALSE(app.state().tracking.fits);
  d.Key(GLFW_KEY_F, /*ctrl=*/true);  // Fit skeletons
  d.Frames(1);
  ASSERT_TRUE(app.state().tracking.fits) << app.state().status.text;
  EXPECT_FALSE(app.state().status.is_error) << app.state().status.text;
  const FitResults first = *app.state().tracking.fits;
  EXPECT_GE(first.people.size(), 2u);
  // Written where `panopose fit` / `run` write, and equal to the engine's fit.
  const fs::path file = SkeletonsResultPath(*app.state().project);
  ASSERT_TRUE(fs::exists(file)) << file;
  EXPECT_LT(MaxJointDifference(LoadFitResults(file), first), 1e-6);
  EXPECT_LT(MaxJointDifference(EngineFit(*app.state().project, *app.state().tracking.segments,
                                         *app.state().tracking.result),
                               first),
            1e-9);
  // ... and equal to `panopose run` on the same project.
  {
    TempDir other;
    const fs::path copy = CopySmallProject(other.path());
    const std::string cmd = std::string(PANOPOSE_BINARY) + " run " + copy.string() + " --quiet";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_LT(MaxJointDifference(LoadFitResults(other.path() / "results/skeletons.json"), first),
              1e-6);
  }

  // Drag a joint: the edit re-fits in the background (fits are shown), with the fix.
  const JointTarget t = FindJoint(app, 0);
  ASSERT_GE(t.joint, 0);
  d.Hold(true, false);
  d.Drag(t.screen.x, t.screen.y, t.screen.x + 30.f, t.screen.y, 6);
  d.Hold(false, false);
  ASSERT_EQ(app.state().project->edits.size(), 1u);
  d.Frames(2);
  EXPECT_EQ(app.state().tracking.fits_edits_version, app.state().edits_version);
  const FitResults refit = *app.state().tracking.fits;
  EXPECT_GT(MaxJointDifference(refit, first), 1e-4) << "the joint fix did not change the fit";
  EXPECT_LT(MaxJointDifference(EngineFit(*app.state().project, *app.state().tracking.segments,
                                         *app.state().tracking.result),
                               refit),
            1e-9);
  // The fitted skeleton of that person moved towards the fix at that frame: its
  // reprojection of the joint is nearer the fixed position than before.
  const Project& p = *app.state().project;
  const Edit& e = p.edits[0];
  const RigCamera& cam = p.rig.cameras[p.rig.Find(e.camera)];
  auto reproj_error = [&](const FitResults& r) {
    for (const PersonFit& pf : r.people)
      if (pf.person_id == e.person) {
        const auto px = cam.ProjectWorld(pf.frames[e.frame].pose.joints[e.joint]);
        return px ? cam.model->PixelDifference(*px, e.position).norm() : 1e9;
      }
    return 1e9;
  };
  EXPECT_LT(reproj_error(refit), reproj_error(first));

  // Undo: the re-fit gives the first fit back.
  d.Key(GLFW_KEY_Z, true);
  d.Frames(2);
  EXPECT_EQ(app.state().tracking.fits_edits_version, app.state().edits_version);
  EXPECT_LT(MaxJointDifference(*app.state().tracking.fits, first), 1e-9);
}

TEST(FitFromGui, CancelAndNothingToFit) {
  TempDir dir;
  ui::GuiApp app(Options(CopySmallProject(dir.path()), 0));
  app.Capture(2);
  const ui::AppState& s = app.state();
  ASSERT_TRUE(s.tracking.result);
  int calls = 0;
  const auto cancelled = ui::FitFromTracks(*s.project, *s.tracking.segments, *s.tracking.result,
                                           [&](float, const std::string&) { return ++calls < 1; });
  EXPECT_FALSE(cancelled);
  EXPECT_EQ(calls, 1);
  // A project without tracked skeletons: a clear error naming the project.
  ProjectSegments bare = *s.tracking.segments;
  for (auto& cam : bare.detections)
    for (auto& f : cam.frames) {
      f.poses.clear();
      for (auto& seg : f.segments) seg.pose.reset();
    }
  try {
    ui::FitFromTracks(*s.project, bare, *s.tracking.result);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("copy.panopose.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing to fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panopose::test
