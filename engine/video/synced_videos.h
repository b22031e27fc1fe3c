// The videos of a project, frame-synchronised: project frame n of camera c is
// source frame n + time_offset_frames(c). Each stream decodes on its own worker
// thread into one shared, bounded cache.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/session/project.h"
#include "engine/video/video_prefetcher.h"

namespace panopose {

struct SyncedVideosOptions {
  size_t cache_bytes = size_t(1) << 30;  // 1 GiB for all streams together
  PrefetchOptions prefetch;
};

class SyncedVideos {
 public:
  // Opens every video of the project (throws Error naming the file on failure).
  SyncedVideos(const Project& project, const SyncedVideosOptions& options = {});

  int num_streams() const { return static_cast<int>(streams_.size()); }
  const std::string& camera(int stream) const { return streams_[stream].camera; }
  int offset(int stream) const { return streams_[stream].offset; }
  void set_offset(int stream, int offset_frames);
  const VideoInfo& info(int stream) const { return streams_[stream].prefetcher->info(); }
  // Project frames [0, frame_count()): up to the first stream that runs out. A
  // stream with a negative offset (its camera started later) has no frame before
  // project frame -offset; TryGet/Get return null there.
  int frame_count() const;
  // Source frame of a project frame; -1 when that camera has no frame there.
  int SourceFrame(int stream, int project_frame) const;

  // Moves every stream's playhead to a project frame.
  void SetFocus(int project_frame, int direction = +1);
  // Cached frame (null if not decoded yet or out of range); never blocks.
  FramePtr TryGet(int stream, int project_frame) const;
  // Blocking read (used by the headless pipeline and tests).
  FramePtr Get(int stream, int project_frame, int timeout_ms = 10000);
  const FrameCache& cache() const { return *cache_; }
  std::string last_error(int stream) const { return streams_[stream].prefetcher->last_error(); }

 private:
  struct Stream {
    std::string camera;
    int offset = 0;
    std::unique_ptr<VideoPrefetcher> prefetcher;
  };
  std::shared_ptr<FrameCache> cache_;
  std::vector<Stream> streams_;
};

}  // namespace panopose
