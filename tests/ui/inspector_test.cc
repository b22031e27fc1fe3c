// The inspector panel (ui/inspector_panel.cc) on the small synthetic project: it shows
// the selected person's cost terms and a click on a plot moves to that frame.
#include <opencv2/imgcodecs.hpp>

#include "engine/track/tracker.h"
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

}  // namespace
}  // namespace panopose::test
