#include "engine/io/coco_rle.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/synth/rng.h"

namespace panopose {
namespace {

TEST(CocoRle, HandComputedExample) {
  // [[0, 1], [1, 1]] column-major: 0, 1, 1, 1 -> counts [1, 3] -> "13".
  cv::Mat m = (cv::Mat_<uint8_t>(2, 2) << 0, 1, 1, 1);
  const CocoRle rle = EncodeRle(m);
  ASSERT_EQ(rle.counts, (std::vector<uint32_t>{1, 3}));
  EXPECT_EQ(RleToString(rle), "13");
  EXPECT_EQ(rle.Area(), 3u);
  const CocoRle back = RleFromString("13", 2, 2);
  EXPECT_EQ(back.counts, rle.counts);
}

TEST(CocoRle, LeadingOnesStartWithAnEmptyZeroRun) {
  cv::Mat m(3, 1, CV_8UC1, cv::Scalar(1));
  EXPECT_EQ(EncodeRle(m).counts, (std::vector<uint32_t>{0, 3}));
}

TEST(CocoRle, RandomRoundTripThroughStringAndJson) {
  synth::Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int h = 1 + rng.Int(40), w = 1 + rng.Int(60);
    cv::Mat m(h, w, CV_8UC1);
    const double p = rng.Uniform();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) m.at<uint8_t>(y, x) = rng.Chance(p) ? 3 : 0;
    // Restricting the scanned rows to a band that holds every pixel changes nothing.
    int r0 = h, r1 = -1;
    for (int y = 0; y < h; ++y) {
      if (cv::countNonZero(m.row(y))) {
        r0 = std::min(r0, y);
        r1 = y;
      }
    }
    const CocoRle full = EncodeRle(m);
    if (r1 >= 0) {
      EXPECT_EQ(EncodeRle(m, 3, r0, r1 + 1).counts, full.counts);
    }
    // ... and so does skipping the empty columns.
    std::vector<uint8_t> cols(w, 0);
    for (int x = 0; x < w; ++x) cols[x] = cv::countNonZero(m.col(x)) > 0;
    if (r1 >= 0) {
      EXPECT_EQ(EncodeRle(m, 3, r0, r1 + 1, &cols).counts, full.counts);
    }
    const CocoRle parsed = RleFromString(RleToString(full), h, w);
    ASSERT_EQ(parsed.counts, full.counts);
    const Json j = RleToJson(full);
    const CocoRle from_json = RleFromJson(JsonCursor(j, "test"));
    const cv::Mat decoded = DecodeRle(from_json);
    ASSERT_EQ(cv::countNonZero(decoded != (m != 0) / 255), 0) << "trial " << trial;
  }
}

// RleToWrappedMask must give exactly what the full-size decode and FromFullImage
// give: random blobs, masks on both edges (across the seam), runs spanning whole
// columns, a full column, single pixels at the corners; wrapped and not.
TEST(CocoRle, DecodingStraightIntoTheCropEqualsTheFullImagePath) {
  cv::RNG rng(7);
  const int h = 48, w = 96;
  int cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    cv::Mat1b full(h, w, uchar(0));
    const int kind = trial % 6;
    if (kind == 0) {  // a blob somewhere
      cv::ellipse(full, cv::Point(rng.uniform(0, w), rng.uniform(0, h)), cv::Size(rng.uniform(1, 20), rng.uniform(1, 20)),
                  0, 0, 360, 255, -1);
    } else if (kind == 1) {  // across the seam: pieces at both edges
      cv::rectangle(full, cv::Rect(0, rng.uniform(0, h / 2), rng.uniform(1, 8), rng.uniform(1, h / 2)), 255, -1);
      cv::rectangle(full, cv::Rect(w - rng.uniform(1, 8), rng.uniform(0, h / 2), 8, rng.uniform(1, h / 2)), 255, -1);
    } else if (kind == 2) {  // whole columns: runs that span several columns
      const int c = rng.uniform(0, w - 4);
      full.colRange(c, c + rng.uniform(1, 4)).setTo(255);
    } else if (kind == 3) {  // single pixels, corners included
      for (int k = 0; k < 4; ++k) full(rng.uniform(0, 2) * (h - 1), rng.uniform(0, 2) * (w - 1)) = 255;
    } else if (kind == 4) {  // random speckle
      for (int k = 0; k < rng.uniform(1, 40); ++k) full(rng.uniform(0, h), rng.uniform(0, w)) = 255;
    }  // kind 5: empty
    const CocoRle rle = EncodeRle(full);
    for (const bool wrap : {false, true}) {
      const WrappedMask want = WrappedMask::FromFullImage(DecodeRle(rle) > 0, wrap);
      const WrappedMask got = RleToWrappedMask(rle, wrap);
      ASSERT_EQ(got.image_width, w);
      ASSERT_EQ(got.image_height, h);
      ASSERT_EQ(got.empty(), want.empty()) << "trial " << trial;
      if (want.empty()) continue;
      ASSERT_EQ(got.x0, want.x0) << "trial " << trial << " wrap " << wrap;
      ASSERT_EQ(got.y0, want.y0) << "trial " << trial;
      ASSERT_EQ(got.crop.size(), want.crop.size()) << "trial " << trial;
      ASSERT_EQ(cv::countNonZero(got.crop != want.crop), 0) << "trial " << trial << " wrap " << wrap;
      ++cases;
    }
  }
  EXPECT_GT(cases, 400);
}

TEST(CocoRle, RejectsMalformedInput) {
  EXPECT_THROW(RleFromString("1\x7f", 2, 2), Error);
  CocoRle bad;
  bad.height = 2;
  bad.width = 2;
  bad.counts = {1, 5};
  EXPECT_THROW(DecodeRle(bad), Error);
}

}  // namespace
}  // namespace panopose
