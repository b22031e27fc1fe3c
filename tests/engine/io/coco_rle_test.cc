#include "engine/io/coco_rle.h"

#include <gtest/gtest.h>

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
