// A bounded, thread-safe cache of decoded frames shared by several streams.
// When full it evicts the frame farthest from its stream's playhead (not the
// least recently used one), which keeps both directions around the current frame
// warm while scrubbing.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace panopose {

using FramePtr = std::shared_ptr<const cv::Mat>;

class FrameCache {
 public:
  explicit FrameCache(size_t budget_bytes);

  FramePtr Get(int stream, int frame) const;
  bool Contains(int stream, int frame) const;
  void Put(int stream, int frame, FramePtr image);
  // The playhead of a stream; eviction keeps frames near it.
  void SetFocus(int stream, int frame);

  size_t bytes() const;
  size_t budget_bytes() const { return budget_; }
  size_t size() const;
  void Clear();

 private:
  void EvictLocked(int keep_stream, int keep_frame);

  size_t budget_;
  mutable std::mutex mu_;
  std::map<std::pair<int, int>, FramePtr> frames_;
  std::map<int, int> focus_;
  size_t bytes_ = 0;
};

}  // namespace panopose
