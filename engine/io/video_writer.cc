#include "engine/io/video_writer.h"

#include <opencv2/videoio.hpp>

#include "engine/core/error.h"

namespace panopose {

struct VideoFileWriter::Impl {
  cv::VideoWriter writer;
};

VideoFileWriter::VideoFileWriter(const std::filesystem::path& file, cv::Size size, double fps)
    : impl_(std::make_unique<Impl>()), file_(file), size_(size) {
  impl_->writer.open(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                     fps, size, true);
  if (!impl_->writer.isOpened())
    throw Error(file.string() + ": cannot open a video writer (FFmpeg, mp4v, " +
                std::to_string(size.width) + "x" + std::to_string(size.height) + ")");
}

VideoFileWriter::~VideoFileWriter() {
  try {
    Close();
  } catch (...) {
  }
}

void VideoFileWriter::Write(const cv::Mat& frame) {
  if (frame.type() != CV_8UC3 || frame.size() != size_)
    throw Error(file_.string() + ": frame has the wrong size or type");
  impl_->writer.write(frame);
  ++frames_;
}

void VideoFileWriter::Close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

}  // namespace panopose
