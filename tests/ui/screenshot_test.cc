// `panopose --screenshot` end to end, through the real binary (needs a display:
// run under xvfb-run -a).
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_util.h"

namespace panopose::test {
namespace {
namespace fs = std::filesystem;

// A screenshot is "non-trivial" when it is the requested size and has real content:
// many distinct grey levels and a spread of brightness (not a blank clear colour).
void ExpectNonTrivialImage(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  EXPECT_GT(fs::file_size(png), 10000u);
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_EQ(img.rows, 900);
  cv::Mat grey;
  cv::extractChannel(img, grey, 1);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_GT(stddev[0], 3.0) << "the image is nearly uniform";
  int hist[256] = {0};
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) hist[grey.at<uchar>(y, x)]++;
  int levels = 0;
  for (int h : hist) levels += h > 0;
  EXPECT_GT(levels, 20) << "too few distinct levels: no text or widgets drawn?";
}

TEST(Screenshot, NoProjectWritesPng) {
  TempDir tmp;
  std::string out;
  const fs::path png = tmp / "empty.png";
  ASSERT_EQ(RunPanopose("--screenshot '" + png.string() + "'", &out), 0) << out;
  ExpectNonTrivialImage(png);
}

TEST(Screenshot, ProjectMainAnd3DViews) {
  TempDir tmp;
  const std::string project = std::string(PANOPOSE_SOURCE_DIR) + "/tests/ui/data/tiny_project.json";
  std::string out;
  const fs::path main_png = tmp / "main.png", view3d_png = tmp / "sub/3d.png";
  ASSERT_EQ(RunPanopose("'" + project + "' --frame 12 --screenshot '" + main_png.string() + "'", &out), 0)
      << out;
  ExpectNonTrivialImage(main_png);
  ASSERT_EQ(RunPanopose("'" + project + "' --view 3d --screenshot '" + view3d_png.string() + "'", &out), 0)
      << out;
  ExpectNonTrivialImage(view3d_png);
  const cv::Mat a = cv::imread(main_png.string()), b = cv::imread(view3d_png.string());
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / a.total(), 1.0) << "the two views look the same";
}

TEST(Screenshot, BadProjectFailsWithMessage) {
  TempDir tmp;
  WriteText(tmp / "bad.json", "{\"schema\": \"something.else\", \"version\": 1}");
  std::string out;
  const int rc = RunPanopose("'" + (tmp / "bad.json").string() + "' --screenshot '" +
                                 (tmp / "x.png").string() + "'",
                             &out);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("not a panopose project"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(tmp / "x.png"));
}

}  // namespace
}  // namespace panopose::test
