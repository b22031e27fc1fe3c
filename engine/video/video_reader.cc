#include "engine/video/video_reader.h"

#include <cmath>

#include "engine/core/error.h"

namespace panopose {

VideoReader::VideoReader(const std::filesystem::path& file) : file_(file) {
  if (!std::filesystem::exists(file)) throw Error(file.string() + ": video file does not exist");
  // FFmpeg only: the other backends (GStreamer, ...) add nothing for files, print
  // noise on corrupt input and leak in their own initialisation.
  if (!cap_.open(file.string(), cv::CAP_FFMPEG))
    throw Error(file.string() + ": cannot open as a video (unknown or corrupt format)");
  info_.width = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
  info_.height = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
  info_.fps = cap_.get(cv::CAP_PROP_FPS);
  const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
  info_.frame_count = std::isfinite(n) && n > 0 ? static_cast<int>(std::lround(n)) : 0;
  cv::Mat first;
  if (!cap_.read(first) || first.empty())
    throw Error(file.string() + ": cannot decode the first frame (corrupt or empty video)");
  if (info_.width <= 0 || info_.height <= 0) {
    info_.width = first.cols;
    info_.height = first.rows;
  }
  if (!(info_.fps > 0) || !std::isfinite(info_.fps)) info_.fps = 30.0;
  if (info_.frame_count <= 0) info_.frame_count = 1;
  next_ = 1;
}

bool VideoReader::Read(int index, cv::Mat* frame, std::string* error) {
  if (index < 0 || index >= info_.frame_count) {
    if (error)
      *error = file_.string() + ": frame " + std::to_string(index) + " out of range (0.." +
               std::to_string(info_.frame_count - 1) + ")";
    return false;
  }
  if (index != next_) {
    ++seeks_;
    if (!cap_.set(cv::CAP_PROP_POS_FRAMES, index)) {
      if (error) *error = file_.string() + ": cannot seek to frame " + std::to_string(index);
      next_ = -1;
      return false;
    }
  }
  if (!cap_.read(*frame) || frame->empty()) {
    if (error)
      *error = file_.string() + ": cannot decode frame " + std::to_string(index) +
               " (truncated or corrupt video)";
    next_ = -1;
    return false;
  }
  next_ = index + 1;
  return true;
}

}  // namespace panopose
