// The inspector panel (ui/inspector_panel.cc) on the small synthetic project: it shows
// the selected person's cost terms and a click on a plot moves to that frame.
#include <GLFW/glfw3.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/fit/skeleton_fitter.h"
#include "engine/track/tracker.h"
#include "ui/panels.h"
#include "tests/ui/player_test_util.h"
#include "tests/ui/ui_test_util.h"

namespace panopose::test {
namespace {

TEST(Inspector, ShowsTheSelectedPersonAndAClickOnAPlotMovesTheFrame) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions(1280, 720);
  o.project = SmallSynthProject();
  o.frame = 5;
  ui::GuiApp app(o);
  Driver d(&app);
  d.Frames(2);
  ASSERT_TRUE(app.state().tracking.result);
  const TrackResult& r = *app.state().tracking.result;
  ASSERT_FALSE(r.frames[5].people.empty());
  const int person = r.frames[5].people[0].id;
  // The engine reports eq. 6 terms for a person tracked across frames.
  int with_terms = 0;
  for (const TrackFrame& f : r.frames)
    for (const TrackedPerson& p : f.people)
      if (p.id == person && (p.terms.temporal[0] >= 0 || p.terms.temporal[1] >= 0)) ++with_terms;
  EXPECT_GT(with_terms, kSmallFrames / 2);

  const cv::Mat hidden = app.Capture(2).clone();
  app.view().player.selection.person = person;
  app.view().show_inspector = true;
  const cv::Mat shown = app.Capture(2).clone();
  // The window opens on the right (500 px wide) and leaves the left half alone.
  const cv::Rect right(1280 - 16 - 500 + 10, 80, 480, 300);
  const cv::Rect left(10, 80, 500, 300);
  EXPECT_GT(MeanAbsDiff(shown(right), hidden(right)), 5.0);
  EXPECT_LT(MeanAbsDiff(shown(left), hidden(left)), 0.5);
  cv::imwrite((std::filesystem::temp_directory_path() / "panopose-inspector.png").string(), shown);

  // The first plot (eq. 6 F over the 40 frames) sits under the Tracking header and
  // its summary line; its middle is frame ~20.
  ASSERT_EQ(app.state().frame, 5);
  d.Click(1280 - 16 - 250, 180);
  EXPECT_NEAR(app.state().frame, (kSmallFrames - 1) / 2, 2);
}

// With a fitted skeleton (Fit skeletons, Ctrl+F), the inspector's fit section names
// what the fit decided at the current frame (its status, the backward pass, legs
// taken from the other pass, ...), next to the summary.
TEST(Inspector, TheSkeletonFitSectionNamesTheFramesStatus) {
  ChdirToSourceRoot();
  TempDir dir;
  ui::GuiOptions o = DeterministicOptions(1280, 1100);
  o.project = CopySmallProject(dir.path());
  o.frame = 6;
  ui::GuiApp app(o);
  Driver d(&app);
  d.Frames(2);
  d.Key(GLFW_KEY_F, /*ctrl=*/true);  // Fit skeletons
  d.Frames(1);
  ASSERT_TRUE(app.state().tracking.fits) << app.state().status.text;
  const PersonFit& fit = app.state().tracking.fits->people.at(0);
  ASSERT_GT(fit.frames.size(), 6u);
  app.view().player.selection.person = fit.person_id;
  app.view().show_inspector = true;
  const cv::Mat shown = app.Capture(2).clone();
  cv::imwrite((std::filesystem::temp_directory_path() / "panopose-inspector-fit.png").string(), shown);
  const std::string line = ui::InspectorFitFrameLine(fit.frames[6], 6);
  EXPECT_EQ(line.rfind("Frame 6: " + std::string(ToString(fit.frames[6].status)), 0), 0u) << line;
  FitFrame f = fit.frames[6];
  f.backward = true;
  f.floor_legs = 1;
  EXPECT_NE(ui::InspectorFitFrameLine(f, 6).find("backward pass, 1 leg(s) from the other pass"), std::string::npos)
      << ui::InspectorFitFrameLine(f, 6);
  f.floor_rebase_m = 0.5;
  EXPECT_NE(ui::InspectorFitFrameLine(f, 6).find("root target moved +0.50 m to the floor depth"), std::string::npos)
      << ui::InspectorFitFrameLine(f, 6);
}

}  // namespace
}  // namespace panopose::test
