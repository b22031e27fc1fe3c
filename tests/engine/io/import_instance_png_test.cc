#include "engine/io/import_instance_png.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

TEST(ImportInstancePng, SixteenBitIdsAndSeamWrap) {
  test::TempDir dir;
  cv::Mat1w ids(20, 40, ushort(0));
  ids(cv::Rect(5, 2, 4, 6)) = 3;
  ids(cv::Rect(0, 10, 2, 5)) = 700;  // straddles the seam
  ids(cv::Rect(37, 10, 3, 5)) = 700;
  ASSERT_TRUE(cv::imwrite((dir / "cam_000000000004.png").string(), ids));
  cv::Mat1b other(20, 40, uchar(0));
  other(cv::Rect(10, 10, 2, 2)) = 1;
  ASSERT_TRUE(cv::imwrite((dir / "cam_000000000001.png").string(), other));

  std::vector<std::vector<int>> id_lists;
  const CameraDetections d = ImportInstancePngs(dir.path(), "cam_a", {}, 0, &id_lists);
  ASSERT_EQ(d.frames.size(), 5u);
  EXPECT_EQ(d.frames[1].segments.size(), 1u);
  EXPECT_EQ(d.frames[2].segments.size(), 0u);
  ASSERT_EQ(d.frames[4].segments.size(), 2u);
  EXPECT_EQ(id_lists[4], (std::vector<int>{3, 700}));
  EXPECT_EQ(d.frames[4].segments[0].mask.Area(), 24);
  const WrappedMask& w = d.frames[4].segments[1].mask;
  EXPECT_TRUE(w.wraps());
  EXPECT_EQ(w.x0, 37);
  EXPECT_EQ(w.Area(), 25);
}

TEST(ImportInstancePng, ColourIdsIgnoreAndRoundTrip) {
  cv::Mat3b img(10, 10, cv::Vec3b(0, 0, 0));
  img(cv::Rect(1, 1, 2, 2)) = cv::Vec3b(1, 0, 0);    // B=1 -> id 1
  img(cv::Rect(5, 5, 2, 2)) = cv::Vec3b(0, 0, 255);  // R=255 -> id 255 * 65536
  InstancePngOptions opt;
  opt.ignore_ids = {255 << 16};
  const InstanceFrame f = InstancesFromIdImage(InstanceIdImage(img), opt);
  ASSERT_EQ(f.ids, std::vector<int>{1});

  test::TempDir dir;
  WriteInstancePng(dir / "r.png", f.detections, 10, 10);
  const InstanceFrame back = ImportInstancePngFile(dir / "r.png", {});
  ASSERT_EQ(back.detections.segments.size(), 1u);
  EXPECT_EQ(back.detections.segments[0].mask.Area(), 4);
}

TEST(ImportInstancePng, ClearErrors) {
  test::TempDir dir;
  test::WriteText(dir / "bad_000001.png", "not a png");
  try {
    ImportInstancePngs(dir.path(), "a", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_000001.png"), std::string::npos) << e.what();
  }
  cv::Mat1b m(4, 4, uchar(0));
  cv::imwrite((dir / "size.png").string(), m);
  InstancePngOptions opt;
  opt.image_width = 8;
  opt.image_height = 4;
  EXPECT_THROW(ImportInstancePngFile(dir / "size.png", opt), Error);
}

}  // namespace
}  // namespace panopose
