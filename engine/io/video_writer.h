// A small wrapper over cv::VideoWriter for the project's default output: MPEG-4
// part 2 ("mp4v") in an .mp4 container, BGR 8-bit frames of a fixed size.
#pragma once

#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>

namespace panopose {

class VideoFileWriter {
 public:
  // Throws Error naming the file when the writer cannot be opened.
  VideoFileWriter(const std::filesystem::path& file, cv::Size size, double fps);
  ~VideoFileWriter();
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;

  // frame: CV_8UC3 BGR of the size given at construction.
  void Write(const cv::Mat& frame);
  void Close();
  int frames_written() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path file_;
  cv::Size size_;
  int frames_ = 0;
};

}  // namespace panopose
