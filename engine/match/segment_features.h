// What matching and tracking read about one segment: its geometry (segment_stats.h)
// and its colour models (appearance.h). Computed once per segment, independent of
// tracking, so re-tracking after an edit never recomputes them.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "engine/appearance/appearance.h"
#include "engine/data/detections.h"
#include "engine/segment/segment_stats.h"

namespace panopose {

struct SegmentFeatures {
  SegmentStats stats;
  Appearance app;
  double score = 1.0;
  bool usable() const { return stats.valid && !app.empty(); }
};

// Features of every segment of one camera frame. `image` is the full BGR frame;
// when it is empty (no video) the colour models are empty and only geometry is
// available. Empty masks give unusable features (never a crash).
std::vector<SegmentFeatures> ComputeFrameFeatures(const cv::Mat3b& image,
                                                  const FrameDetections& detections,
                                                  const AppearanceSettings& settings);

// Per input camera (index 0 = camera a, 1 = camera b), per frame, per segment.
struct SequenceFeatures {
  std::vector<std::vector<SegmentFeatures>> cam[2];
  int image_width = 0;  // pixels (both cameras share it)
  int frame_count() const { return static_cast<int>(cam[0].size()); }
};

}  // namespace panopose
