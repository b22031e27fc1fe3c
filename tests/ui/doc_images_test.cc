// Not a check: regenerates docs/images/gui_{player,edit,joint_fix,occluded_range,
// joint_delete,3d}.png from the built-in demo scene when
// PANOPOSE_DOC_IMAGES=<dir> is set (skipped otherwise). Run:
//   PANOPOSE_DOC_IMAGES=docs/images xvfb-run -a build/tests/ui_tests --gtest_filter='DocImages*'
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <map>

#include "engine/synth/demo.h"
#include "tests/ui/ui_test_util.h"
#include "ui/player_view.h"
#include "ui/tracking.h"

namespace panopose::test {
namespace {

TEST(DocImages, PlayerAnd3DAndEditInProgress) {
  const char* out = std::getenv("PANOPOSE_DOC_IMAGES");
  if (!out) GTEST_SKIP() << "set PANOPOSE_DOC_IMAGES=<dir> to regenerate the documentation images";
  const std::filesystem::path dir = out;
  ui::GuiOptions o = DeterministicOptions(1600, 900);
  o.project = synth::EnsureDemoProject();
  o.frame = 150;
  {
    ui::GuiApp app(o);
    ASSERT_TRUE(cv::imwrite((dir / "gui_player.png").string(), app.Capture()));
    Driver d(&app);
    // An edit in progress: select the biggest person in cam_a, roll cam_b, seed them
    // as a new identity and show the edit history.
    const auto& pl = app.central().player();
    const auto& segs = *app.state().tracking.segments;
    const auto& frame = segs.detections[0].frames[app.state().frame];
    int big = 0;
    for (size_t i = 0; i < frame.segments.size(); ++i)
      if (frame.segments[i].mask.Area() > frame.segments[big].mask.Area()) big = int(i);
    const WrappedMask& mk = frame.segments[big].mask;
    const int r = mk.crop.rows / 2;
    int c = 0;
    while (c < mk.crop.cols && !mk.crop(r, c)) ++c;
    const ui::ViewMapping m(mk.image_width, mk.image_height, pl.view_rect(0), app.view().player.views[0]);
    d.Click(m.ScreenX((mk.x0 + c + 2) % mk.image_width + 0.5), m.ScreenY(mk.y0 + r + 0.5));
    app.view().player.views[1].roll = 0.25f;
    app.view().player.target_person = 7;
    d.Key(GLFW_KEY_S);
    ASSERT_TRUE(cv::imwrite((dir / "gui_edit.png").string(), app.Capture()));
  }
  {
    // A joint fix: cam_a zoomed 3x onto the biggest tracked person, Move joints on,
    // one joint dragged 30 px (the ring marks the fixed joint).
    ui::GuiApp app(o);
    app.view().auto_refit = false;  // a picture, not a fit of the cached demo
    Driver d(&app);
    app.Capture(2);
    const auto& pl = app.central().player();
    const auto& s = app.state();
    const auto& frame = s.tracking.segments->detections[0].frames[s.frame];
    int big = -1;
    for (size_t i = 0; i < frame.segments.size(); ++i)
      if (frame.segments[i].pose && s.tracking.result->frames[s.frame].segment_person[0][i] >= 0 &&
          (big < 0 || frame.segments[i].mask.Area() > frame.segments[big].mask.Area()))
        big = int(i);
    ASSERT_GE(big, 0);
    const WrappedMask& mk = frame.segments[big].mask;
    const Keypoint2D& wrist = frame.segments[big].pose->joints[kRWrist].present()
                                  ? frame.segments[big].pose->joints[kRWrist]
                                  : frame.segments[big].pose->joints[kNeck];
    ui::PlayerViewState& v = app.view().player.views[0];
    v.zoom = 3.f;
    v.pan_x = float((mk.x0 + 0.5 * mk.crop.cols) / mk.image_width - 0.5);
    v.pan_y = float((mk.y0 + 0.5 * mk.crop.rows) / mk.image_height - 0.5);
    app.view().player.move_joints = true;
    app.Capture(2);
    const ui::ViewMapping m(mk.image_width, mk.image_height, pl.view_rect(0), v);
    const auto shifts = m.Shifts(wrist.px.x(), wrist.px.x());
    ASSERT_FALSE(shifts.empty());
    const float sx = m.ScreenX(wrist.px.x(), shifts[0]), sy = m.ScreenY(wrist.px.y());
    d.Drag(sx, sy, sx + 30.f, sy - 20.f, 6);
    ASSERT_EQ(app.state().project->edits.size(), 1u);
    ASSERT_TRUE(cv::imwrite((dir / "gui_joint_fix.png").string(), app.Capture()));
  }
  {
    // An occluded range being picked: a drag across the busiest identity's timeline
    // lane (frames 120-175); the range menu is open at the mouse.
    ui::GuiApp app(o);
    app.view().auto_refit = false;
    Driver d(&app);
    app.Capture(2);
    std::map<int, int> seen;
    for (const auto& f : app.state().tracking.result->frames)
      for (const auto& q : f.people) ++seen[q.id];
    int id = seen.begin()->first;
    for (const auto& [pid, n] : seen)
      if (n > seen[id]) id = pid;
    const ui::ScreenRect lane = app.central().player().lane_rect(id);
    ASSERT_GT(lane.w, 0.f);
    const int n = app.state().FrameCount();
    auto fx = [&](int f) { return lane.x + (f + 0.5f) / n * lane.w; };
    d.Drag(fx(120), lane.y + 0.5f * lane.h, fx(175), lane.y + 0.5f * lane.h, 8);
    ASSERT_TRUE(app.view().player.range.valid());
    d.Frames(2);
    ASSERT_TRUE(cv::imwrite((dir / "gui_occluded_range.png").string(), app.Capture()));
  }
  {
    // A deleted joint: cam_a zoomed 3x onto the biggest tracked person, Move joints on,
    // Delete pressed over one joint (red cross), the mouse then over another (ringed).
    ui::GuiApp app(o);
    app.view().auto_refit = false;
    Driver d(&app);
    app.Capture(2);
    const auto& pl = app.central().player();
    const auto& s = app.state();
    const auto& frame = s.tracking.segments->detections[0].frames[s.frame];
    int big = -1;
    for (size_t i = 0; i < frame.segments.size(); ++i)
      if (frame.segments[i].pose && s.tracking.result->frames[s.frame].segment_person[0][i] >= 0 &&
          (big < 0 || frame.segments[i].mask.Area() > frame.segments[big].mask.Area()))
        big = int(i);
    ASSERT_GE(big, 0);
    const WrappedMask& mk = frame.segments[big].mask;
    const Pose2D& pose = *frame.segments[big].pose;
    ui::PlayerViewState& v = app.view().player.views[0];
    v.zoom = 3.f;
    v.pan_x = float((mk.x0 + 0.5 * mk.crop.cols) / mk.image_width - 0.5);
    v.pan_y = float((mk.y0 + 0.5 * mk.crop.rows) / mk.image_height - 0.5);
    d.Key(GLFW_KEY_J);
    app.Capture(2);
    const ui::ViewMapping m(mk.image_width, mk.image_height, pl.view_rect(0), v);
    auto screen = [&](int j) {
      const Eigen::Vector2d px = pose.joints[j].px;
      const auto shifts = m.Shifts(px.x(), px.x());
      return ImVec2(m.ScreenX(px.x(), shifts.empty() ? 0 : shifts[0]), m.ScreenY(px.y()));
    };
    const int del = pose.joints[kLKnee].present() ? kLKnee : kNeck;
    const ImVec2 a = screen(del);
    d.MoveTo(a.x, a.y);
    d.Key(GLFW_KEY_DELETE);
    ASSERT_EQ(app.state().project->edits.size(), 1u);
    const int hov = pose.joints[kRShoulder].present() ? kRShoulder : kNose;
    const ImVec2 b = screen(hov);
    d.MoveTo(b.x, b.y);
    ASSERT_TRUE(cv::imwrite((dir / "gui_joint_delete.png").string(), app.Capture()));
  }
  o.view = "3d";
  ui::GuiApp app3d(o);
  ASSERT_TRUE(cv::imwrite((dir / "gui_3d.png").string(), app3d.Capture()));
}

}  // namespace
}  // namespace panopose::test
