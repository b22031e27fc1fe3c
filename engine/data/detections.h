// What detectors (imported files, the built-in detector or the simulator) give the
// later stages: per camera, per project frame, person segments and 2D skeletons.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/data/pose2d.h"
#include "engine/data/wrapped_mask.h"

namespace panopose {

struct Segment {
  WrappedMask mask;
  double score = 1.0;
  // The 2D skeleton assigned to this segment, when one is.
  std::optional<Pose2D> pose;
};

struct FrameDetections {
  std::vector<Segment> segments;
  // 2D skeletons not (yet) assigned to a segment.
  std::vector<Pose2D> poses;
};

struct CameraDetections {
  std::string camera;  // rig camera name
  std::vector<FrameDetections> frames;  // indexed by project frame
};

}  // namespace panopose
