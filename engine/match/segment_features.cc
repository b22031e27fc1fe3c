#include "engine/match/segment_features.h"

namespace panopose {

std::vector<SegmentFeatures> ComputeFrameFeatures(const cv::Mat3b& image,
                                                  const FrameDetections& detections,
                                                  const AppearanceSettings& settings) {
  std::vector<SegmentFeatures> out;
  out.reserve(detections.segments.size());
  for (const Segment& seg : detections.segments) {
    SegmentFeatures f;
    f.score = seg.score;
    f.stats = ComputeSegmentStats(seg.mask);
    if (f.stats.valid && !image.empty()) f.app = ComputeSegmentAppearance(image, seg.mask, settings);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace panopose
