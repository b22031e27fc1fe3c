// Decodes one video on a worker thread into a FrameCache around a playhead, in
// both directions: the playhead frame first, then frames ahead in the playback
// direction, then frames behind. Frames behind are decoded in forward chunks
// (seek to the start of the missing run, decode forward), so stepping back costs
// one seek per chunk instead of one per frame.
#pragma once

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "engine/video/frame_cache.h"
#include "engine/video/video_reader.h"

namespace panopose {

struct PrefetchOptions {
  int ahead = 24;   // frames to keep decoded ahead of the playhead (playback direction)
  int behind = 24;  // frames to keep decoded behind it
};

class VideoPrefetcher {
 public:
  // Opens the file (throws Error naming it on failure) and starts the worker.
  VideoPrefetcher(const std::filesystem::path& file, int stream_id,
                  std::shared_ptr<FrameCache> cache, const PrefetchOptions& options = {});
  ~VideoPrefetcher();
  VideoPrefetcher(const VideoPrefetcher&) = delete;
  VideoPrefetcher& operator=(const VideoPrefetcher&) = delete;

  const VideoInfo& info() const { return info_; }
  // Moves the playhead (source frame index); direction +1 forward, -1 backward.
  void SetFocus(int frame, int direction = +1);
  // The decoded frame if it is cached, else null (never blocks).
  FramePtr TryGet(int frame) const;
  // Waits up to `timeout_ms` for the frame (moving the playhead there).
  FramePtr Get(int frame, int timeout_ms = 5000);
  // The last decode error (e.g. a truncated file), empty when none.
  std::string last_error() const;
  int frames_decoded() const { return decoded_.load(); }
  int seeks() const { return seeks_.load(); }

 private:
  void Run();
  // The most urgent missing frame in the window, or -1.
  int NextMissing(int focus, int direction) const;

  std::shared_ptr<FrameCache> cache_;
  int stream_;
  PrefetchOptions options_;
  std::unique_ptr<VideoReader> reader_;
  VideoInfo info_;

  mutable std::mutex mu_;
  std::condition_variable wake_;        // the worker waits on this
  std::condition_variable frame_ready_;  // Get() waits on this
  int focus_ = 0, direction_ = 1;
  long generation_ = 0;  // bumps when the focus moves
  bool stop_ = false;
  std::string last_error_;
  std::atomic<int> decoded_{0}, seeks_{0};
  std::thread worker_;
};

}  // namespace panopose
