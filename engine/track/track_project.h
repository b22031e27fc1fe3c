// Tracking a whole project: segments (io/segments_project.h) + video frames ->
// segment features -> Tracker under the project's edits -> tracks file (JSON) and
// MOTChallenge CSVs. Format of the tracks file: docs/tracking.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/tracker.h"

namespace panopose {

// Tracker options from the project's settings (paper defaults).
TrackerOptions TrackerOptionsFromProject(const Project& project);

// Features of every segment. Colour comes from the camera's video when the
// project has one (project frame n = video frame n + time_offset_frames); without
// a video only geometry is used (warning). A frame that cannot be decoded keeps
// geometry only for that frame (warning).
SequenceFeatures ComputeProjectFeatures(const Project& project, const ProjectSegments& segments,
                                        std::vector<std::string>* warnings);

struct TracksFile {
  std::array<std::string, 2> cameras;
  TrackResult result;
};

// "swap" / "transfer": a repair's kind as the tracks file and the CLI name it.
const char* RepairKindName(TrackRepair::Kind kind);

Json TracksToJson(const std::array<std::string, 2>& cameras, const TrackResult& result);
TracksFile TracksFromJson(const JsonCursor& root);
void WriteTracks(const std::filesystem::path& file, const std::array<std::string, 2>& cameras,
                 const TrackResult& result);
TracksFile ReadTracks(const std::filesystem::path& file);

// MOTChallenge CSV (frame 1-based, id, bb_left, bb_top, bb_width, bb_height, conf,
// -1, -1, -1). A box crossing the seam has bb_left + bb_width > image width.
std::string TracksToMotCsv(const CameraDetections& detections, const TrackResult& result, int camera);

}  // namespace panopose
