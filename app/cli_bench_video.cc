// panopose bench video: what playback and scrubbing cost with the decoded-frame
// cache and prefetch workers, against OpenCV's plain seek.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/cli.h"
#include "engine/core/error.h"
#include "engine/video/synced_videos.h"

namespace panopose::cli {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// A moving test pattern (textured, so the codec has real work to do).
void WriteTestVideo(const fs::path& file, int w, int h, int frames, int gop, int seed) {
  cv::VideoWriter out(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0,
                      cv::Size(w, h));
  if (!out.isOpened()) throw Error(file.string() + ": cannot create test video");
  out.set(cv::VIDEOWRITER_PROP_QUALITY, 90);
  (void)gop;
  cv::Mat noise(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 60);
  cv::Mat img;
  for (int i = 0; i < frames; ++i) {
    img = cv::Mat(h, w, CV_8UC3, cv::Scalar(90, 110, 130)) + noise;
    for (int k = 0; k < 6; ++k) {
      const int x = (i * (3 + k) + k * w / 6) % w;
      cv::rectangle(img, cv::Rect(x, h / 3 + k * 20, w / 30, h / 3), cv::Scalar(40 * k, 200, 255 - 30 * k),
                    cv::FILLED);
    }
    out.write(img);
  }
}

}  // namespace

void RegisterBenchVideo(CLI::App& app, Registry& reg) {
  struct Opts {
    std::string a, b;
    int frames = 300, width = 1920, height = 960, cache_mb = 1024;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = BenchCommand(app)->add_subcommand(
      "video", "Playback fps of two streams, step-back latency, cache memory");
  sub->add_option("--video-a", o->a, "First video (default: a generated test video)");
  sub->add_option("--video-b", o->b, "Second video");
  sub->add_option("--frames", o->frames, "Frames in generated videos")->check(CLI::Range(60, 100000));
  sub->add_option("--width", o->width, "Width of generated videos");
  sub->add_option("--height", o->height, "Height of generated videos");
  sub->add_option("--cache-mb", o->cache_mb, "Frame cache budget (MiB)")->check(CLI::Range(16, 65536));
  reg.Add(sub, [o]() {
    fs::path dir = fs::temp_directory_path() / ("panopose-bench-video-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    Project p;
    p.file = dir / "bench.panopose.json";
    Stereo360RigOptions ro;
    ro.width = o->width;
    ro.height = o->height;
    p.rig = MakeStereo360Rig(ro);
    if (o->a.empty() || o->b.empty()) {
      std::printf("generating two %dx%d mp4v test videos of %d frames...\n", o->width, o->height,
                  o->frames);
      WriteTestVideo(dir / "a.mp4", o->width, o->height, o->frames, 12, 1);
      WriteTestVideo(dir / "b.mp4", o->width, o->height, o->frames, 12, 2);
      p.videos = {{"cam_a", dir / "a.mp4", 0}, {"cam_b", dir / "b.mp4", 0}};
    } else {
      p.videos = {{"cam_a", fs::absolute(o->a), 0}, {"cam_b", fs::absolute(o->b), 0}};
    }
    SyncedVideosOptions so;
    so.cache_bytes = size_t(o->cache_mb) << 20;
    SyncedVideos videos(p, so);
    const int n = videos.frame_count();
    const int w = videos.info(0).width, h = videos.info(0).height;

    // 1. Playback: request each frame of both streams in order, as the player does.
    auto t0 = Clock::now();
    const int play = std::min(n, 240);
    for (int f = 0; f < play; ++f) {
      videos.SetFocus(f, +1);
      if (!videos.Get(0, f) || !videos.Get(1, f)) throw Error("decode failed at frame " + std::to_string(f));
    }
    const double play_ms = Ms(t0, Clock::now());

    // 2. Step back inside the cache, one frame at a time (the prefetcher keeps
    //    frames behind the playhead).
    double worst_back = 0, sum_back = 0;
    int steps = 0;
    for (int f = play - 1; f > play - 21 && f >= 0; --f) {
      const auto s = Clock::now();
      videos.SetFocus(f, -1);
      if (!videos.Get(0, f) || !videos.Get(1, f)) throw Error("step back failed");
      const double ms = Ms(s, Clock::now());
      worst_back = std::max(worst_back, ms);
      sum_back += ms;
      ++steps;
    }
    // 3. A jump far outside the cache (one seek per stream).
    const int far = n / 3;
    const auto sj = Clock::now();
    videos.SetFocus(far, +1);
    videos.Get(0, far);
    videos.Get(1, far);
    const double jump_ms = Ms(sj, Clock::now());
    const size_t cache_bytes = videos.cache().bytes();

    // 4. Baseline: OpenCV seek + read for each step back.
    cv::VideoCapture cap(p.Resolve(p.videos[0].path).string(), cv::CAP_FFMPEG);
    cv::Mat img;
    double naive_sum = 0;
    for (int k = 0; k < 5; ++k) {
      const int f = play - 1 - k;
      const auto s = Clock::now();
      cap.set(cv::CAP_PROP_POS_FRAMES, f);
      cap.read(img);
      naive_sum += Ms(s, Clock::now());
    }

    std::printf("\nbench video: two %dx%d streams, %d frames each, cache budget %d MiB, %u cores\n", w,
                h, n, o->cache_mb, std::thread::hardware_concurrency());
    std::printf("| measure | value |\n|---|---|\n");
    std::printf("| playback, both streams (frames 0-%d) | %.1f fps (%.1f ms per stereo frame) |\n",
                play - 1, 1000.0 * play / play_ms, play_ms / play);
    std::printf("| step back 1 frame inside the cache, mean / worst | %.2f / %.2f ms |\n",
                sum_back / std::max(1, steps), worst_back);
    std::printf("| jump outside the cache (both streams) | %.1f ms |\n", jump_ms);
    std::printf("| OpenCV seek + read per step back (one stream, no cache) | %.1f ms |\n",
                naive_sum / 5);
    std::printf("| cache memory in use | %.1f MiB (%zu frames) |\n", cache_bytes / 1048576.0,
                videos.cache().size());
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 0;
  });
}

}  // namespace panopose::cli
