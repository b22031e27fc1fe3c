#include "engine/video/frame_cache.h"

#include <cstdlib>

namespace panopose {
namespace {
size_t BytesOf(const FramePtr& m) { return m ? m->total() * m->elemSize() : 0; }
}  // namespace

FrameCache::FrameCache(size_t budget_bytes) : budget_(budget_bytes) {}

FramePtr FrameCache::Get(int stream, int frame) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = frames_.find({stream, frame});
  return it == frames_.end() ? nullptr : it->second;
}

bool FrameCache::Contains(int stream, int frame) const {
  std::lock_guard<std::mutex> lock(mu_);
  return frames_.count({stream, frame}) > 0;
}

void FrameCache::Put(int stream, int frame, FramePtr image) {
  std::lock_guard<std::mutex> lock(mu_);
  auto& slot = frames_[{stream, frame}];
  bytes_ -= BytesOf(slot);
  slot = std::move(image);
  bytes_ += BytesOf(slot);
  EvictLocked(stream, frame);
}

void FrameCache::SetFocus(int stream, int frame) {
  std::lock_guard<std::mutex> lock(mu_);
  focus_[stream] = frame;
}

void FrameCache::EvictLocked(int keep_stream, int keep_frame) {
  while (bytes_ > budget_ && frames_.size() > 1) {
    auto victim = frames_.end();
    long worst = -1;
    for (auto it = frames_.begin(); it != frames_.end(); ++it) {
      if (it->first.first == keep_stream && it->first.second == keep_frame) continue;
      const auto f = focus_.find(it->first.first);
      const long d = f == focus_.end() ? 0 : std::labs(long(it->first.second) - f->second);
      if (d > worst) {
        worst = d;
        victim = it;
      }
    }
    if (victim == frames_.end()) break;
    bytes_ -= BytesOf(victim->second);
    frames_.erase(victim);
  }
}

size_t FrameCache::bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}

size_t FrameCache::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return frames_.size();
}

void FrameCache::Clear() {
  std::lock_guard<std::mutex> lock(mu_);
  frames_.clear();
  bytes_ = 0;
}

}  // namespace panopose
