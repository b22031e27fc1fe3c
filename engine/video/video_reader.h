// One video file, frame-accurate random access on top of OpenCV's decoder.
// Sequential reads decode one frame; any other index seeks (CAP_PROP_POS_FRAMES,
// which OpenCV 4.6 makes exact but slow on long-GOP files; see FINDINGS.md), so
// interactive use goes through FrameCache / VideoPrefetcher instead.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace panopose {

struct VideoInfo {
  int width = 0, height = 0;
  int frame_count = 0;  // as the container reports it (may overestimate for broken files)
  double fps = 0;
};

class VideoReader {
 public:
  // Throws Error naming the file when it does not exist, cannot be opened, or its
  // first frame cannot be decoded (a corrupt or non-video file).
  explicit VideoReader(const std::filesystem::path& file);

  const VideoInfo& info() const { return info_; }
  const std::filesystem::path& file() const { return file_; }

  // Decodes frame `index` (0-based, BGR 8-bit). Returns false when the index is out
  // of range or the frame cannot be decoded (truncated file); `error` says why.
  bool Read(int index, cv::Mat* frame, std::string* error = nullptr);
  // The index the next sequential Read would decode without seeking.
  int next_index() const { return next_; }
  // Number of seeks performed (for benchmarks and tests).
  int seeks() const { return seeks_; }

 private:
  std::filesystem::path file_;
  cv::VideoCapture cap_;
  VideoInfo info_;
  int next_ = 0;
  int seeks_ = 0;
};

}  // namespace panopose
