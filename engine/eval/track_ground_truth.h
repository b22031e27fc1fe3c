// Ground truth for tracking evaluation from a directory laid out as `panopose synth`
// writes it (docs/synth.md): <dir>/<camera>/masks/NNNNNN.png, 8- or 16-bit, pixel =
// person id + 1, 0 = background. Segments are labelled with the person whose mask
// they overlap with IoU >= 0.5.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/eval/track_metrics.h"
#include "engine/io/segments_project.h"
#include "engine/track/tracker.h"

namespace panopose {

struct TrackGroundTruthOptions {
  double min_iou = 0.5;
  int min_visible_px = 60;  // smaller ground-truth instances do not count as visible
};

// Builds the evaluation input for tracks on `segments`. Throws Error when a
// camera's mask directory is missing; frames without a mask file are errors too
// (ground truth must be complete), naming the first missing frame.
TrackEvalInput BuildTrackEvalInput(const std::filesystem::path& gt_dir, const ProjectSegments& segments,
                                   const TrackResult& tracks, int jump_min_frames,
                                   const TrackGroundTruthOptions& options = {});

}  // namespace panopose
