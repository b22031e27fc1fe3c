// Real video files written with OpenCV, read back frame-accurately.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/error.h"
#include "engine/video/synced_videos.h"
#include "engine/video/video_reader.h"
#include "tests/test_util.h"

namespace panopose {
namespace {
namespace fs = std::filesystem;

constexpr int kW = 256, kH = 128, kBits = 10;

// Frame index as 10 big black/white squares (robust to lossy compression).
cv::Mat MakeFrame(int index) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(40, 90, 160));
  for (int b = 0; b < kBits; ++b) {
    const bool on = (index >> b) & 1;
    cv::rectangle(img, cv::Rect(8 + b * 24, 40, 16, 16),
                  on ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), cv::FILLED);
  }
  return img;
}

int DecodeIndex(const cv::Mat& img) {
  int v = 0;
  for (int b = 0; b < kBits; ++b) {
    const cv::Scalar m = cv::mean(img(cv::Rect(12 + b * 24, 44, 8, 8)));
    if (m[0] + m[1] + m[2] > 3 * 128) v |= 1 << b;
  }
  return v;
}

fs::path WriteVideo(const fs::path& file, int frames) {
  cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0,
                    cv::Size(kW, kH));
  EXPECT_TRUE(w.isOpened());
  for (int i = 0; i < frames; ++i) w.write(MakeFrame(i));
  return file;
}

TEST(VideoReader, SequentialAndRandomAccessAreFrameAccurate) {
  test::TempDir tmp;
  VideoReader r(WriteVideo(tmp / "v.mp4", 60));
  EXPECT_EQ(r.info().frame_count, 60);
  EXPECT_EQ(r.info().width, kW);
  cv::Mat f;
  for (int i : {0, 1, 2, 3, 40, 41, 10, 59, 0, 30}) {
    ASSERT_TRUE(r.Read(i, &f)) << i;
    EXPECT_EQ(DecodeIndex(f), i);
  }
  std::string err;
  EXPECT_FALSE(r.Read(60, &f, &err));
  EXPECT_THAT(err, ::testing::HasSubstr("frame 60 out of range"));
}

TEST(VideoReader, BadFilesNameTheFile) {
  test::TempDir tmp;
  EXPECT_THAT([&] {
    try { VideoReader r(tmp / "absent.mp4"); } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  }(), ::testing::HasSubstr("absent.mp4: video file does not exist"));
  test::WriteText(tmp / "junk.mp4", std::string(5000, 'x'));
  try {
    VideoReader r(tmp / "junk.mp4");
    FAIL() << "junk accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("junk.mp4"));
  }
}

TEST(VideoReader, TruncatedFileFailsCleanly) {
  test::TempDir tmp;
  const fs::path v = WriteVideo(tmp / "v.mp4", 90);
  // Keep the header and some frames; cut the rest.
  fs::resize_file(v, fs::file_size(v) / 2);
  try {
    VideoReader r(v);
    cv::Mat f;
    int ok = 0;
    for (int i = 0; i < r.info().frame_count; ++i) ok += r.Read(i, &f);
    EXPECT_LT(ok, 90);  // some frames are gone, and reading them did not crash
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("v.mp4"));  // or refused at open, naming it
  }
}

TEST(FrameCache, BoundedAndKeepsFramesNearThePlayhead) {
  const size_t one = size_t(kW) * kH * 3;
  FrameCache cache(one * 10);
  cache.SetFocus(0, 50);
  for (int f = 0; f < 100; ++f) cache.Put(0, f, std::make_shared<const cv::Mat>(MakeFrame(f)));
  EXPECT_LE(cache.bytes(), cache.budget_bytes());
  EXPECT_EQ(cache.size(), 10u);
  // What is kept is near frame 50 (plus the last one put).
  EXPECT_TRUE(cache.Contains(0, 50));
  EXPECT_FALSE(cache.Contains(0, 0));
}

TEST(SyncedVideos, TimeOffsetsApplyToEveryRead) {
  test::TempDir tmp;
  WriteVideo(tmp / "a.mp4", 80);
  WriteVideo(tmp / "b.mp4", 70);
  test::WriteText(tmp / "p.panopose.json", R"({"schema": "panopose.project", "version": 1,
    "rig": {"cameras": [
      {"name": "a", "model": "equirect", "width": 256, "height": 128, "position": [-1, 0, 1]},
      {"name": "b", "model": "equirect", "width": 256, "height": 128, "position": [1, 0, 1]}]},
    "videos": [{"camera": "a", "path": "a.mp4", "time_offset_frames": 12},
               {"camera": "b", "path": "b.mp4", "time_offset_frames": -3}]})");
  const Project p = LoadProject(tmp / "p.panopose.json");
  SyncedVideosOptions opt;
  opt.cache_bytes = size_t(kW) * kH * 3 * 40;
  SyncedVideos videos(p, opt);
  EXPECT_EQ(videos.frame_count(), 68);  // a runs out first: 80 - 12
  for (int n : {5, 6, 7, 30, 29, 3, 60, 67}) {
    const FramePtr fa = videos.Get(0, n), fb = videos.Get(1, n);
    ASSERT_TRUE(fa && fb) << n;
    EXPECT_EQ(DecodeIndex(*fa), n + 12);
    EXPECT_EQ(DecodeIndex(*fb), n - 3);
  }
  EXPECT_EQ(videos.Get(1, 2), nullptr);  // camera b had not started yet
  EXPECT_EQ(videos.SourceFrame(1, 2), -1);
  EXPECT_LE(videos.cache().bytes(), opt.cache_bytes);
}

TEST(VideoPrefetcher, SteppingBackIsServedFromTheCache) {
  test::TempDir tmp;
  auto cache = std::make_shared<FrameCache>(size_t(kW) * kH * 3 * 200);
  PrefetchOptions opt;
  opt.ahead = 10;
  opt.behind = 10;
  VideoPrefetcher pf(WriteVideo(tmp / "v.mp4", 120), 0, cache, opt);
  ASSERT_TRUE(pf.Get(60));
  // Wait until the window around 60 is filled (bounded wait, no sleeps in asserts).
  for (int i = 0; i < 200 && !(pf.TryGet(50) && pf.TryGet(70)); ++i) pf.Get(50 + (i % 21), 100);
  for (int f = 59; f >= 50; --f) {
    const FramePtr img = pf.TryGet(f);
    ASSERT_TRUE(img) << "frame " << f << " not prefetched behind the playhead";
    EXPECT_EQ(DecodeIndex(*img), f);
  }
  // Backward fill uses chunked seeks, not one per frame.
  EXPECT_LT(pf.seeks(), 8);
}

}  // namespace
}  // namespace panopose
