#include "engine/data/wrapped_mask.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace panopose {
namespace {

TEST(WrappedMask, PlainBox) {
  cv::Mat1b full(40, 80, uchar(0));
  cv::rectangle(full, cv::Rect(10, 5, 7, 9), cv::Scalar(255), cv::FILLED);
  const WrappedMask m = WrappedMask::FromFullImage(full, true);
  EXPECT_EQ(m.x0, 10);
  EXPECT_EQ(m.y0, 5);
  EXPECT_EQ(m.crop.cols, 7);
  EXPECT_EQ(m.crop.rows, 9);
  EXPECT_FALSE(m.wraps());
  EXPECT_EQ(m.Area(), 63);
  EXPECT_TRUE(m.Contains(12, 6));
  EXPECT_FALSE(m.Contains(20, 6));
  EXPECT_EQ(cv::countNonZero(m.ToFullImage() != full), 0);
}

TEST(WrappedMask, AcrossTheSeamIsOneBox) {
  cv::Mat1b full(40, 80, uchar(0));
  cv::rectangle(full, cv::Rect(75, 10, 5, 10), cv::Scalar(255), cv::FILLED);  // right edge
  cv::rectangle(full, cv::Rect(0, 12, 3, 6), cv::Scalar(255), cv::FILLED);    // left edge
  const WrappedMask m = WrappedMask::FromFullImage(full, true);
  EXPECT_TRUE(m.wraps());
  EXPECT_EQ(m.x0, 75);
  EXPECT_EQ(m.crop.cols, 8);
  EXPECT_TRUE(m.Contains(1, 14));
  EXPECT_TRUE(m.Contains(81, 14));  // x wraps
  EXPECT_TRUE(m.Contains(-3, 14));
  EXPECT_FALSE(m.Contains(40, 14));
  EXPECT_EQ(cv::countNonZero(m.ToFullImage() != full), 0);
  // Without wrap it is one wide box.
  const WrappedMask flat = WrappedMask::FromFullImage(full, false);
  EXPECT_EQ(flat.x0, 0);
  EXPECT_EQ(flat.crop.cols, 80);
}

TEST(WrappedMask, EmptyAndFullWidth) {
  EXPECT_TRUE(WrappedMask::FromFullImage(cv::Mat1b(4, 8, uchar(0)), true).empty());
  cv::Mat1b band(4, 8, uchar(0));
  band.row(2).setTo(255);
  const WrappedMask m = WrappedMask::FromFullImage(band, true);
  EXPECT_EQ(m.crop.cols, 8);
  EXPECT_EQ(m.Area(), 8);
}

}  // namespace
}  // namespace panopose
