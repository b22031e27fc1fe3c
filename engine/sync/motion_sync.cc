#include "engine/sync/motion_sync.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/video/video_reader.h"

namespace panopose {

std::vector<double> MotionEnergy(const std::filesystem::path& video, const MotionEnergyOptions& o,
                                 const std::function<bool(int, int)>& progress) {
  VideoReader reader(video);  // throws naming the file
  int total = reader.info().frame_count;
  if (o.max_frames > 0) total = std::min(total, o.max_frames);
  std::vector<double> e;
  cv::Mat frame, grey, small, prev, diff;
  for (int n = 0; n < total || total <= 0; ++n) {
    if (!reader.Read(n, &frame)) break;  // the container may overestimate the count
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    const int w = std::max(8, std::min(o.width, grey.cols));
    const int h = std::max(4, grey.rows * w / std::max(1, grey.cols));
    cv::resize(grey, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    small.convertTo(small, CV_32F);
    if (prev.empty()) {
      e.push_back(0.0);
    } else {
      cv::absdiff(small, prev, diff);
      e.push_back(cv::mean(diff)[0]);
    }
    std::swap(prev, small);
    if (progress && !progress(n + 1, total)) break;
    if (o.max_frames > 0 && static_cast<int>(e.size()) >= o.max_frames) break;
  }
  if (e.size() < 2) throw Error(video.string() + ": fewer than two frames could be read");
  return e;
}

std::string SyncEstimate::Describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "offset %+d frames (correlation %.2f, peak ratio %.2f, %d frames compared)%s",
                offset_frames, correlation, peak_ratio, overlap,
                confident() ? "" : " \xE2\x80\x94 low confidence");
  return buf;
}

namespace {

double StdDev(const std::vector<double>& v, size_t from) {
  double s = 0, s2 = 0;
  if (v.size() <= from) return 0;
  const size_t n = v.size() - from;
  for (size_t i = from; i < v.size(); ++i) s += v[i], s2 += v[i] * v[i];
  const double m = s / n;
  return std::sqrt(std::max(0.0, s2 / n - m * m));
}

// Pearson correlation of a[i] and b[i + lag] over the common frames (frame 0, which
// has no previous frame, is left out of both).
double Correlation(const std::vector<double>& a, const std::vector<double>& b, int lag,
                   int* overlap) {
  const int i0 = std::max(1, 1 - lag),
            i1 = std::min<int>(a.size(), static_cast<int>(b.size()) - lag);
  *overlap = std::max(0, i1 - i0);
  if (*overlap < 3) return 0;
  double sa = 0, sb = 0;
  for (int i = i0; i < i1; ++i) sa += a[i], sb += b[i + lag];
  const double ma = sa / *overlap, mb = sb / *overlap;
  double sab = 0, saa = 0, sbb = 0;
  for (int i = i0; i < i1; ++i) {
    const double da = a[i] - ma, db = b[i + lag] - mb;
    sab += da * db, saa += da * da, sbb += db * db;
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
}

}  // namespace

SyncEstimate EstimateOffset(const std::vector<double>& a, const std::vector<double>& b,
                            const SyncOptions& o, const std::string& name_a,
                            const std::string& name_b) {
  for (const auto* v : {&a, &b}) {
    const std::string& name = v == &a ? name_a : name_b;
    if (static_cast<int>(v->size()) < o.min_overlap + 1)
      throw Error(name + ": " + std::to_string(v->size()) +
                  " frames are too few to estimate the sync (need " +
                  std::to_string(o.min_overlap + 1) + ")");
    if (StdDev(*v, 1) < o.flat_std)
      throw Error(
          name +
          ": no motion to sync on (the frame-difference signal is flat); set the offset by hand");
  }
  std::vector<std::pair<int, double>> corr;  // (lag, correlation)
  SyncEstimate best;
  best.correlation = -2;
  for (int lag = -o.max_offset; lag <= o.max_offset; ++lag) {
    int overlap = 0;
    const double c = Correlation(a, b, lag, &overlap);
    if (overlap < o.min_overlap) continue;
    corr.emplace_back(lag, c);
    if (c > best.correlation)
      best.offset_frames = lag, best.correlation = c, best.overlap = overlap;
  }
  if (corr.empty())
    throw Error(name_a + " and " + name_b + ": no lag within \xC2\xB1" +
                std::to_string(o.max_offset) + " frames leaves " + std::to_string(o.min_overlap) +
                " common frames");
  double second = 0;
  for (const auto& [lag, c] : corr)
    if (std::abs(lag - best.offset_frames) > 2) second = std::max(second, c);
  best.peak_ratio = second > 1e-9 ? best.correlation / second : (best.correlation > 0 ? 99.0 : 0.0);
  return best;
}

ProjectSyncEstimate EstimateProjectSync(
    const Project& project, const SyncOptions& options, const MotionEnergyOptions& energy,
    const std::function<bool(double, const std::string&)>& progress) {
  if (project.videos.size() < 2)
    throw Error(project.file.string() + ": the project needs two videos to estimate their sync");
  const VideoSource& va = project.videos[0];
  const VideoSource& vb = project.videos[1];
  std::vector<double> sig[2];
  const VideoSource* v[2] = {&va, &vb};
  for (int k = 0; k < 2; ++k) {
    const auto file = project.Resolve(v[k]->path);
    bool stopped = false;
    sig[k] = MotionEnergy(file, energy, [&](int done, int total) {
      const double f = 0.5 * k + 0.5 * (total > 0 ? double(done) / total : 0.0);
      if (progress && !progress(f, v[k]->camera + ": frame " + std::to_string(done)))
        stopped = true;
      return !stopped;
    });
    if (stopped) throw Error("sync estimate cancelled");
  }
  ProjectSyncEstimate out;
  out.camera_a = va.camera;
  out.camera_b = vb.camera;
  out.estimate = EstimateOffset(sig[0], sig[1], options, project.Resolve(va.path).string(),
                                project.Resolve(vb.path).string());
  out.proposed_offset_b = va.time_offset_frames + out.estimate.offset_frames;
  return out;
}

}  // namespace panopose
