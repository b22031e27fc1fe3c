// Synthetic videos for the sync estimate tests (engine, CLI, GUI): a scene whose
// motion has distinctive moments, written from any scene time, so two videos with a
// known offset are two calls.
#pragma once

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>

#include "engine/io/video_writer.h"

namespace panopose::test {

// Scene time t: a square that jumps to a new random place at random moments (and
// drifts slowly in between), over a noisy background.
inline cv::Mat SyncTestScene(int t) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(0, 1);
  double x = 40, y = 30;
  for (int k = 0; k <= t; ++k) {
    const bool jump = u(rng) < 0.15;
    const double nx = 10 + 130 * u(rng), ny = 10 + 50 * u(rng);
    if (jump) x = nx, y = ny;
    x += 0.3;
  }
  cv::Mat img(80, 160, CV_8UC3, cv::Scalar(60, 70, 80));
  cv::rectangle(img, cv::Rect(int(x) % 150, int(y), 14, 14), cv::Scalar(230, 230, 230), cv::FILLED);
  return img;
}

// `frames` frames of the scene from scene time `start`.
inline void WriteSyncTestVideo(const std::filesystem::path& file, int start, int frames) {
  VideoFileWriter w(file, cv::Size(160, 80), 30.0);
  for (int n = 0; n < frames; ++n) w.Write(SyncTestScene(start + n));
  w.Close();
}

}  // namespace panopose::test
