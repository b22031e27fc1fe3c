// Golden-image comparisons of whole-window screenshots (deterministic mode, in-process).
// Regenerate with: PANOPOSE_UPDATE_GOLDENS=1 xvfb-run -a ctest -L gui
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "tests/ui/ui_test_util.h"

namespace panopose::test {
namespace {

TEST(Golden, EmptyMainWindow) {
  ChdirToSourceRoot();
  ui::GuiApp app(DeterministicOptions());
  ExpectMatchesGolden(app.Capture(), "empty_main");
}

TEST(Golden, ProjectSummary) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = kTinyProjectRelative;
  o.frame = 41;
  ui::GuiApp app(o);
  ExpectMatchesGolden(app.Capture(), "project_main");
}

TEST(Golden, Project3DView) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = kTinyProjectRelative;
  o.view = "3d";
  ui::GuiApp app(o);
  ExpectMatchesGolden(app.Capture(), "project_3d");
}

TEST(Golden, HelpPanel) {
  ChdirToSourceRoot();
  ui::GuiOptions o = DeterministicOptions();
  o.project = kTinyProjectRelative;
  ui::GuiApp app(o);
  Driver d(&app);
  d.Key(GLFW_KEY_F1);
  ASSERT_TRUE(app.view().show_help);
  ExpectMatchesGolden(app.Capture(), "help_panel");
}

}  // namespace
}  // namespace panopose::test
