// Ground-truth skeletons in the 3D view (ViewSettings::show_ground_truth, key G), on
// the small synthetic project, whose `panopose synth` ground truth has 3D joints.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <opencv2/imgproc.hpp>

#include "engine/fit/fit_inputs.h"
#include "engine/skeleton/skeleton_def.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"
#include "ui/panels.h"
#include "ui/player_view.h"

namespace panopose::test {
namespace {

// Distance from p to the segment [a, b].
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

TEST(View3D, GroundTruthSkeletonsAreDrawnWhereTheyAreWithAToggle) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = SmallSynthProject();
  o.frame = 12;
  o.view = "3d";
  ui::GuiApp app(o);
  const cv::Mat on = app.Capture(2).clone();
  ASSERT_TRUE(app.state().tracking.ground_truth) << "the synth project's ground truth was not loaded";
  const GroundTruth gt = LoadGroundTruth(*app.state().project);
  ASSERT_FALSE(gt.joints3d.empty());
  EXPECT_TRUE(app.view().show_ground_truth) << "shown by default when the project has it";

  Driver d(&app);
  d.Key(GLFW_KEY_G);
  EXPECT_FALSE(app.view().show_ground_truth);
  const cv::Mat off = app.Capture(2).clone();
  d.Key(GLFW_KEY_G);
  EXPECT_TRUE(app.view().show_ground_truth);
  EXPECT_LT(MeanAbsDiff(app.Capture(2), on), 0.01) << "toggled back: the same image";

  // Every GT bone at frame 12, projected with the 3D view's camera.
  const ui::View3DPanel& v3 = app.central().view3d();
  std::vector<std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>> bones;  // per person
  for (const auto& seq : gt.joints3d) {
    if (seq.size() <= 12) continue;
    const Pose3D& pose = seq[12];
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> b2;
    for (const Bone& b : kBones) {
      Eigen::Vector2d a, c;
      if (pose.valid[b.parent] && pose.valid[b.child] && v3.ProjectToScreen(pose.joints[b.parent], &a) &&
          v3.ProjectToScreen(pose.joints[b.child], &c))
        b2.emplace_back(a, c);
    }
    if (!b2.empty()) bones.push_back(std::move(b2));
  }
  ASSERT_GE(bones.size(), 2u) << "the demo preset has several people in view";

  cv::Mat diff;
  cv::Mat1b grey;
  cv::absdiff(on, off, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  std::vector<int> near_person(bones.size(), 0);
  int changed = 0, near_any = 0;
  double chroma = 0, value = 0;
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      if (grey(y, x) <= 30) continue;
      ++changed;
      const cv::Vec3b px = on.at<cv::Vec3b>(y, x);
      chroma += std::max({px[0], px[1], px[2]}) - std::min({px[0], px[1], px[2]});
      value += std::max({px[0], px[1], px[2]});
      bool any = false;
      for (size_t p = 0; p < bones.size(); ++p)
        for (const auto& [a, b] : bones[p])
          if (SegmentDistance(Eigen::Vector2d(x + 0.5, y + 0.5), a, b) < 4.0) {
            ++near_person[p];
            any = true;
            break;
          }
      near_any += any;
    }
  ASSERT_GT(changed, 100) << "no ground-truth skeleton drawn";
  EXPECT_GE(near_any, 0.97 * changed) << "drawn away from where the ground truth is";
  for (size_t p = 0; p < bones.size(); ++p) EXPECT_GT(near_person[p], 15) << "GT person " << p << " not drawn";
  // Their style: white (unsaturated and bright), unlike the identity colours.
  EXPECT_LT(chroma / changed, 40.0);
  EXPECT_GT(value / changed, 140.0);
  // A stick figure per person, not a repaint of the view.
  EXPECT_LT(changed, on.rows * on.cols / 40);
}

// The Player's ground-truth overlay (View › Ground-truth joints, off by default): the
// GT 2D joints of each view's camera drawn white where they are.
TEST(PlayerGroundTruth, JointsAreDrawnAtTheirPixelsWhenTurnedOn) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = SmallSynthProject();
  o.frame = 12;
  ui::GuiApp app(o);
  const cv::Mat off = app.Capture(2).clone();
  ASSERT_TRUE(app.state().tracking.ground_truth);
  EXPECT_FALSE(app.view().player.overlays.ground_truth) << "off by default";
  app.view().player.overlays.ground_truth = true;
  const cv::Mat on = app.Capture(2).clone();
  const GroundTruth gt = LoadGroundTruth(*app.state().project);
  const auto& pl = app.central().player();
  const Project& p = *app.state().project;
  int joints = 0, changed_near = 0;
  for (int view = 0; view < 2; ++view) {
    const int ci = p.rig.Find(pl.cameras()[view]);
    ASSERT_GE(ci, 0);
    ASSERT_LT(ci, static_cast<int>(gt.joints2d.size()));
    const auto& model = p.rig.cameras[ci].model;
    const ui::ViewMapping m(model->width(), model->height(), pl.view_rect(view), app.view().player.views[view]);
    for (const Pose2D& pose : gt.joints2d[ci][12])
      for (const Keypoint2D& k : pose.joints) {
        if (!k.present()) continue;
        for (int shift : m.Shifts(k.px.x(), k.px.x())) {
          const int x = static_cast<int>(m.ScreenX(k.px.x(), shift)), y = static_cast<int>(m.ScreenY(k.px.y()));
          if (x < 5 || y < 5 || x >= on.cols - 5 || y >= on.rows - 5) continue;
          ++joints;
          const cv::Rect box(x - 4, y - 4, 9, 9);
          changed_near += MeanAbsDiff(on(box), off(box)) > 5.0;
        }
      }
  }
  ASSERT_GT(joints, 20) << "the small project's people are in view at frame 12";
  EXPECT_GT(changed_near, 0.8 * joints) << "GT joints not drawn where they are";
  // Only there: most of the image is unchanged.
  cv::Mat diff;
  cv::Mat1b grey;
  cv::absdiff(on, off, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::countNonZero(grey > 30), on.rows * on.cols / 40);
  app.view().player.overlays.ground_truth = false;
  EXPECT_LT(MeanAbsDiff(app.Capture(2), off), 0.01) << "off again: the same image";
}

TEST(View3D, NoGroundTruthNoOverlay) {
  ChdirToSourceRoot();
  TempDir dir;
  Project p = LoadProject(SmallSynthProject());
  p.ground_truth.clear();
  SaveProject(&p, dir.path() / "no_gt.panopose.json");
  ui::GuiOptions o = DeterministicOptions();
  o.project = dir.path() / "no_gt.panopose.json";
  o.frame = 12;
  o.view = "3d";
  ui::GuiApp app(o);
  const cv::Mat on = app.Capture(2).clone();
  ASSERT_TRUE(app.state().tracking.result);
  EXPECT_FALSE(app.state().tracking.ground_truth);
  app.view().show_ground_truth = false;
  EXPECT_LT(MeanAbsDiff(app.Capture(2), on), 0.01) << "nothing to toggle";
}

}  // namespace
}  // namespace panopose::test
