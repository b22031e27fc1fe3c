#include "engine/video/synced_videos.h"

#include <algorithm>
#include <climits>

namespace panopose {

SyncedVideos::SyncedVideos(const Project& project, const SyncedVideosOptions& options)
    : cache_(std::make_shared<FrameCache>(options.cache_bytes)) {
  for (const VideoSource& v : project.videos) {
    Stream s;
    s.camera = v.camera;
    s.offset = v.time_offset_frames;
    s.prefetcher = std::make_unique<VideoPrefetcher>(project.Resolve(v.path),
                                                     static_cast<int>(streams_.size()), cache_,
                                                     options.prefetch);
    streams_.push_back(std::move(s));
  }
}

void SyncedVideos::set_offset(int stream, int offset_frames) { streams_[stream].offset = offset_frames; }

int SyncedVideos::frame_count() const {
  if (streams_.empty()) return 0;
  int end = INT_MAX;
  for (const Stream& s : streams_) end = std::min(end, s.prefetcher->info().frame_count - s.offset);
  return std::max(0, end);
}

int SyncedVideos::SourceFrame(int stream, int project_frame) const {
  const Stream& s = streams_[stream];
  const int f = project_frame + s.offset;
  return f >= 0 && f < s.prefetcher->info().frame_count ? f : -1;
}

void SyncedVideos::SetFocus(int project_frame, int direction) {
  for (int i = 0; i < num_streams(); ++i) {
    const int f = project_frame + streams_[i].offset;
    streams_[i].prefetcher->SetFocus(std::max(0, f), direction);
  }
}

FramePtr SyncedVideos::TryGet(int stream, int project_frame) const {
  const int f = SourceFrame(stream, project_frame);
  return f < 0 ? nullptr : streams_[stream].prefetcher->TryGet(f);
}

FramePtr SyncedVideos::Get(int stream, int project_frame, int timeout_ms) {
  const int f = SourceFrame(stream, project_frame);
  return f < 0 ? nullptr : streams_[stream].prefetcher->Get(f, timeout_ms);
}

}  // namespace panopose
