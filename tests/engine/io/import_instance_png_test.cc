#include "engine/io/import_instance_png.h"

#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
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

// The two-pass import gives exactly what one full-size mask per id and
// WrappedMask::FromFullImage give (the earlier implementation, kept here as the
// reference): random ids, instances across the seam, interleaved pixels, small
// instances under min_area_px, ignored ids; wrapped and not.
TEST(ImportInstancePng, TwoPassImportEqualsOneFullMaskPerId) {
  cv::RNG rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    cv::Mat1i ids(30, 64, 0);
    const int n = rng.uniform(0, 6);
    for (int k = 0; k < n; ++k) {
      const int id = rng.uniform(1, 1000);
      cv::rectangle(ids, cv::Rect(rng.uniform(0, 60), rng.uniform(0, 26), rng.uniform(1, 20), rng.uniform(1, 10)),
                    id, -1);
      if (k % 2 == 0) cv::rectangle(ids, cv::Rect(0, rng.uniform(0, 26), rng.uniform(1, 4), 4), id, -1);
    }
    for (int k = 0; k < 30; ++k) ids(rng.uniform(0, 30), rng.uniform(0, 64)) = rng.uniform(1, 5);  // speckle
    for (const bool wrap : {false, true}) {
      InstancePngOptions o;
      o.wrap_horizontal = wrap;
      o.min_area_px = 3;
      o.ignore_ids = {2};
      const InstanceFrame got = InstancesFromIdImage(ids, o);
      std::map<int, int> area;
      for (int y = 0; y < ids.rows; ++y)
        for (int x = 0; x < ids.cols; ++x)
          if (ids(y, x) != 0) ++area[ids(y, x)];
      std::vector<int> want_ids;
      std::vector<WrappedMask> want;
      for (const auto& [id, a] : area) {
        if (a < o.min_area_px || id == 2) continue;
        want_ids.push_back(id);
        want.push_back(WrappedMask::FromFullImage(ids == id, wrap));
      }
      ASSERT_EQ(got.ids, want_ids) << "trial " << trial;
      ASSERT_EQ(got.detections.segments.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        const WrappedMask& g = got.detections.segments[i].mask;
        ASSERT_EQ(g.x0, want[i].x0) << "trial " << trial << " id " << want_ids[i] << " wrap " << wrap;
        ASSERT_EQ(g.y0, want[i].y0);
        ASSERT_EQ(g.crop.size(), want[i].crop.size());
        ASSERT_EQ(cv::countNonZero(g.crop != want[i].crop), 0) << "trial " << trial << " id " << want_ids[i];
        ASSERT_EQ(g.image_width, 64);
        ASSERT_EQ(g.image_height, 30);
      }
    }
  }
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
