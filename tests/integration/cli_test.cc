// The CLI end to end: the real binary, real files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

TEST(Cli, EverySubcommandHasHelp) {
  std::string out;
  ASSERT_EQ(test::RunPanopose("--help", &out), 0) << out;
  // Collect the subcommand names from the top-level help.
  const auto pos = out.find("Subcommands:");
  ASSERT_NE(pos, std::string::npos) << out;
  std::istringstream is(out.substr(pos));
  std::string line;
  std::getline(is, line);
  int n = 0;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::string name;
    if (!(ls >> name)) continue;
    std::string sub;
    EXPECT_EQ(test::RunPanopose(name + " --help", &sub), 0) << name << ": " << sub;
    EXPECT_THAT(sub, HasSubstr("Usage:")) << name;
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(Cli, InfoSummarisesAProject) {
  test::TempDir tmp;
  test::WriteText(tmp / "rig.json", R"({"cameras": [
    {"name": "a", "model": "equirect", "width": 1920, "height": 960, "position": [-1.2, 0, 1.4]},
    {"name": "b", "model": "equirect", "width": 1920, "height": 960, "position": [1.2, 0, 1.4]}]})");
  test::WriteText(tmp / "p.panopose.json", R"({"schema": "panopose.project", "version": 1,
    "name": "seminar", "rig": "rig.json",
    "videos": [{"camera": "a", "path": "a.mp4", "time_offset_frames": 5}]})");
  std::string out;
  ASSERT_EQ(test::RunPanopose("info " + (tmp / "p.panopose.json").string(), &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("seminar"));
  EXPECT_THAT(out, HasSubstr("baseline  2.4 m"));
  EXPECT_THAT(out, HasSubstr("a.mp4 (offset 5 frames)  [MISSING]"));
}

TEST(Cli, InfoErrorsNameTheFile) {
  std::string out;
  EXPECT_EQ(test::RunPanopose("info /nonexistent/p.panopose.json", &out), 1);
  EXPECT_THAT(out, HasSubstr("/nonexistent/p.panopose.json: cannot open"));
  // A typo must not open the GUI (that hung CI once): it is a clear error.
  EXPECT_EQ(test::RunPanopose("no-such-command-xyz", &out), 2);
  EXPECT_THAT(out, HasSubstr("'no-such-command-xyz' is neither a subcommand nor an existing"));
}

}  // namespace
}  // namespace panopose
