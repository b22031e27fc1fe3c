// Loading a project's person segments for tracking: per input camera, from COCO
// JSON (RLE or polygons) or per-frame instance-id PNGs, or, when a camera only has
// OpenPose JSON, segments built from each 2D skeleton (segment/skeleton_segment.h).
// The importers themselves are engine/io/import_coco.h and import_instance_png.h.
//
// Handling of imperfect input (docs/tracking.md, "Bad input"):
//  - a frame with no entry in a segment file: nobody detected in that frame (warning);
//  - cameras with different frame counts: the shorter is padded with empty frames
//    up to the project's frame count (or the longer camera's), with a warning;
//  - detections beyond the project's frame count are dropped (warning);
//  - empty masks are kept (segment indices stay as in the file) but never tracked;
//  - an input camera with no detection source, or only a "synth" source, is an Error.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/data/detections.h"
#include "engine/segment/skeleton_segment.h"
#include "engine/session/project.h"

namespace panopose {

struct ProjectSegments {
  std::array<std::string, 2> cameras;         // the two input cameras tracked
  std::array<CameraDetections, 2> detections;  // equal frame counts
  std::vector<std::string> warnings;
  int frame_count() const { return static_cast<int>(detections[0].frames.size()); }
};

struct ProjectSegmentsOptions {
  SkeletonSegmentOptions skeleton;
};

ProjectSegments LoadProjectSegments(const Project& project, const ProjectSegmentsOptions& options = {});

// Pads or truncates every camera to `frame_count` frames, noting what it did.
void EqualiseFrameCounts(std::array<CameraDetections, 2>* cams, int frame_count,
                         std::vector<std::string>* warnings);

}  // namespace panopose
