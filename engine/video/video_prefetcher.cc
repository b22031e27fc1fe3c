#include "engine/video/video_prefetcher.h"

#include <algorithm>
#include <chrono>

namespace panopose {

VideoPrefetcher::VideoPrefetcher(const std::filesystem::path& file, int stream_id,
                                 std::shared_ptr<FrameCache> cache, const PrefetchOptions& options)
    : cache_(std::move(cache)), stream_(stream_id), options_(options) {
  reader_ = std::make_unique<VideoReader>(file);
  info_ = reader_->info();
  cache_->SetFocus(stream_, 0);
  worker_ = std::thread([this] { Run(); });
}

VideoPrefetcher::~VideoPrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  frame_ready_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void VideoPrefetcher::SetFocus(int frame, int direction) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    focus_ = std::clamp(frame, 0, std::max(0, info_.frame_count - 1));
    direction_ = direction < 0 ? -1 : 1;
    ++generation_;
  }
  cache_->SetFocus(stream_, frame);
  wake_.notify_all();
}

FramePtr VideoPrefetcher::TryGet(int frame) const { return cache_->Get(stream_, frame); }

FramePtr VideoPrefetcher::Get(int frame, int timeout_ms) {
  if (FramePtr f = cache_->Get(stream_, frame)) return f;
  if (frame < 0 || frame >= info_.frame_count) return nullptr;
  SetFocus(frame, direction_);
  std::unique_lock<std::mutex> lock(mu_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!stop_) {
    if (FramePtr f = cache_->Get(stream_, frame)) return f;
    if (!last_error_.empty() && focus_ == frame) return nullptr;
    if (frame_ready_.wait_until(lock, deadline) == std::cv_status::timeout)
      return cache_->Get(stream_, frame);
  }
  return nullptr;
}

std::string VideoPrefetcher::last_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_error_;
}

int VideoPrefetcher::NextMissing(int focus, int direction) const {
  const int n = info_.frame_count;
  auto missing = [&](int f) { return f >= 0 && f < n && !cache_->Contains(stream_, f); };
  if (missing(focus)) return focus;
  const int ahead = direction > 0 ? options_.ahead : options_.behind;
  const int behind = direction > 0 ? options_.behind : options_.ahead;
  // Interleave by distance, the playback direction first at each distance.
  for (int k = 1; k <= std::max(ahead, behind); ++k) {
    if (k <= ahead && missing(focus + direction * k)) return focus + direction * k;
    if (k <= behind && missing(focus - direction * k)) return focus - direction * k;
  }
  return -1;
}

void VideoPrefetcher::Run() {
  cv::Mat frame;
  std::unique_lock<std::mutex> lock(mu_);
  std::vector<int> failed;  // frames that could not be decoded (stop retrying them)
  while (!stop_) {
    const int focus = focus_, direction = direction_;
    const long gen = generation_;
    lock.unlock();
    int target = NextMissing(focus, direction);
    if (target >= 0 && std::find(failed.begin(), failed.end(), target) != failed.end()) target = -1;
    if (target < 0) {
      lock.lock();
      wake_.wait(lock, [&] { return stop_ || generation_ != gen; });
      continue;
    }
    // Start of the contiguous run of missing frames that ends at `target`, so a
    // backward fill decodes forward through the run after a single seek.
    int start = target;
    const int next = reader_->next_index();
    if (next >= 0 && target >= next && target - next <= 8) {
      start = next;  // decoding a few frames beats a seek
    } else {
      while (start > 0 && target - start < 16 && !cache_->Contains(stream_, start - 1)) --start;
    }
    bool interrupted = false;
    for (int f = start; f <= target && !interrupted; ++f) {
      const int seeks_before = reader_->seeks();
      std::string err;
      if (!reader_->Read(f, &frame, &err)) {
        lock.lock();
        last_error_ = err;
        lock.unlock();
        failed.push_back(f);
        frame_ready_.notify_all();
        break;
      }
      seeks_ += reader_->seeks() - seeks_before;
      ++decoded_;
      cache_->Put(stream_, f, std::make_shared<const cv::Mat>(frame.clone()));
      frame_ready_.notify_all();
      lock.lock();
      interrupted = stop_ || (generation_ != gen && f != target);
      lock.unlock();
    }
    lock.lock();
  }
}

}  // namespace panopose
