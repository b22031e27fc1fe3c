// Automatic sync estimate between two videos by motion energy (issue 6): each video's
// per-frame mean absolute difference to the previous frame (grey, downscaled) is a
// 1D signal; the offset is the lag of the best normalised cross-correlation within
// +/- max_offset frames. Videos of the same scene move at the same moments (people
// walking, a clap, a door), so the signals line up at the true offset. Works where
// the scene has motion; a flat signal (a still scene) is refused with a message.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/session/project.h"

namespace panopose {

struct MotionEnergyOptions {
  int width = 160;     // frames are downscaled to this width (aspect kept)
  int max_frames = 0;  // read at most this many frames (0: all)
};

// Per-frame motion energy of a video: e[0] = 0, e[n] = mean |grey(n) - grey(n - 1)|
// (0..255). `progress(done, total)` may return false to stop (returns what was read).
// Throws Error naming the file when it cannot be read.
std::vector<double> MotionEnergy(const std::filesystem::path& video,
                                 const MotionEnergyOptions& options = {},
                                 const std::function<bool(int, int)>& progress = {});

struct SyncEstimate {
  // The same moment is source frame i of A and i + offset_frames of B.
  int offset_frames = 0;
  double correlation = 0;  // normalised cross-correlation at the best lag, [-1, 1]
  // Best correlation over the best one more than 2 frames away (the second peak);
  // > ~1.3 with correlation > ~0.5 is a clear estimate.
  double peak_ratio = 0;
  int overlap = 0;  // frames compared at the best lag
  bool confident() const { return correlation >= 0.5 && peak_ratio >= 1.3; }
  std::string Describe() const;  // "offset +12 frames (correlation 0.93, peak ratio 2.4)"
};

struct SyncOptions {
  int max_offset = 150;    // search lags in [-max_offset, max_offset]
  int min_overlap = 20;    // lags leaving fewer common frames are skipped
  double flat_std = 0.05;  // a signal whose standard deviation is below this is flat
};

// Cross-correlates two motion-energy signals. `name_a`/`name_b` name them in errors
// (flat signal, too short). Throws Error.
SyncEstimate EstimateOffset(const std::vector<double>& a, const std::vector<double>& b,
                            const SyncOptions& options, const std::string& name_a = "video A",
                            const std::string& name_b = "video B");

struct ProjectSyncEstimate {
  std::string camera_a, camera_b;  // the first two videos of the project
  SyncEstimate estimate;
  // time_offset_frames for camera_b that lines it up with camera_a's current offset.
  int proposed_offset_b = 0;
};

// Motion energy of the project's first two videos, cross-correlated. `progress`
// gets (fraction, detail) and may return false to cancel (throws Error "cancelled").
ProjectSyncEstimate EstimateProjectSync(
    const Project& project, const SyncOptions& options = {}, const MotionEnergyOptions& energy = {},
    const std::function<bool(double, const std::string&)>& progress = {});

}  // namespace panopose
