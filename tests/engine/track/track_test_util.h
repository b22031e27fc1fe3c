// Helpers shared by the tracking tests: run the tracker on a synthetic bed scene
// and score it.
#pragma once

#include <opencv2/imgproc.hpp>

#include "engine/eval/track_metrics.h"
#include "engine/track/synthetic_bed.h"
#include "engine/track/tracker.h"

namespace panopose::test {

inline TrackEvalInput BedEvalInput(const BedSequence& seq, const TrackResult& result) {
  TrackEvalInput in;
  in.cameras = {seq.detections[0].camera, seq.detections[1].camera};
  in.frames.resize(2);
  for (int c = 0; c < 2; ++c)
    for (size_t n = 0; n < result.frames.size(); ++n) {
      TrackEvalFrame f;
      f.segment_gt = seq.truth[c][n].segment_person;
      f.segment_track = result.frames[n].segment_person[c];
      f.visible = seq.truth[c][n].visible;
      in.frames[c].push_back(f);
    }
  return in;
}

// A BGR colour from hue (degrees), saturation and value (0-255), for bed clothes.
inline cv::Vec3b Hsv(int h_deg, int s, int v) {
  cv::Mat3b px(1, 1, cv::Vec3b(static_cast<uchar>(h_deg / 2), static_cast<uchar>(s), static_cast<uchar>(v)));
  cv::cvtColor(px, px, cv::COLOR_HSV2BGR);
  return px(0, 0);
}

inline Tracker MakeBedTracker(const BedSequence& seq, const TrackerOptions& options = {}) {
  const auto inputs = seq.rig.InputCameras();
  TrackerOptions o = options;
  return Tracker(seq.rig.cameras[inputs[0]], seq.rig.cameras[inputs[1]], &seq.features, o);
}

}  // namespace panopose::test
