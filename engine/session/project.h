// The project document: one versioned JSON file that references the inputs
// (videos, rig, detections), holds every setting and the edit list, and points at
// the result caches. Relative paths resolve against the project file's directory.
// Format: docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/camera/rig.h"
#include "engine/session/edit.h"
#include "engine/session/settings.h"

namespace panopose {

struct VideoSource {
  std::string camera;            // a rig camera name
  std::filesystem::path path;    // as written in the file (may be relative)
  // Consumer 360 cameras start recording at different moments: project frame n
  // reads source frame n + time_offset_frames of this video.
  int time_offset_frames = 0;
  bool operator==(const VideoSource& o) const {
    return camera == o.camera && path == o.path && time_offset_frames == o.time_offset_frames;
  }
};

enum class DetectionFormat { kOpenPoseJson, kCocoJson, kInstancePng, kSynth };
const char* ToString(DetectionFormat f);

struct DetectionSource {
  std::string camera;
  DetectionFormat format = DetectionFormat::kOpenPoseJson;
  std::filesystem::path path;  // file or directory
  bool operator==(const DetectionSource& o) const {
    return camera == o.camera && format == o.format && path == o.path;
  }
};

struct ResultPaths {
  std::filesystem::path tracks;     // tracking result cache
  std::filesystem::path skeletons;  // fitted 3D skeleton cache
};

struct Project {
  static constexpr int kSchemaVersion = 1;

  std::string name = "untitled";
  std::filesystem::path file;      // where it lives (not stored in the file)
  std::filesystem::path rig_file;  // empty: the rig is stored inline
  Rig rig;
  double fps = 30.0;
  int frame_count = 0;  // 0: unknown (taken from the videos)
  std::vector<VideoSource> videos;
  std::vector<DetectionSource> detections;
  std::filesystem::path ground_truth;  // optional directory with ground truth
  Settings settings;
  std::vector<Edit> edits;
  ResultPaths results;

  // An absolute path for a path stored in the project (relative ones resolve
  // against the project file's directory).
  std::filesystem::path Resolve(const std::filesystem::path& p) const;
  const VideoSource* VideoFor(const std::string& camera) const;
};

Json ProjectToJson(const Project& project);
// `file` is used in messages and to resolve an external rig file.
Project ProjectFromJson(const JsonCursor& root, const std::filesystem::path& file);
Project LoadProject(const std::filesystem::path& file);
// Atomic save with one backup. When the project moves to another directory,
// relative paths are rewritten so they still point at the same files.
void SaveProject(Project* project, const std::filesystem::path& file);

// A multi-line human summary (used by `panopose info`), noting missing files.
std::string DescribeProject(const Project& project);

}  // namespace panopose
