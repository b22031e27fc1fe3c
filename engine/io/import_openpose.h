// Importing OpenPose keypoint JSON (format versions 1.2 and 1.3) into the 18-joint
// COCO-18 skeleton. Body models: BODY_25, BODY_25B and COCO-18; hands, face and 3D
// keypoints are ignored.
//
// Missing joints: OpenPose writes an undetected joint as (0, 0, 0); a joint with
// confidence 0 (or below `min_confidence`), a non-finite value, or - when the image
// size is known - a position outside the image becomes a missing joint
// (confidence 0), never a joint at (0, 0).
//
// Per-frame files: OpenPose writes <name>_<12-digit frame>_keypoints.json for
// videos and <image stem>_keypoints.json for image folders; other tools (Pose2Sim)
// write <name>.<frame>.json. The frame number is the last integer in the file stem
// (after removing "_keypoints"); when the files carry no distinct numbers they are
// numbered in sorted name order.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/data/detections.h"
#include "engine/data/pose2d.h"

namespace panopose {

enum class OpenPoseBodyModel { kAuto, kBody25, kBody25B, kCoco18 };
const char* ToString(OpenPoseBodyModel m);
// "auto", "body_25", "body_25b", "coco_18" (case-insensitive); throws otherwise.
OpenPoseBodyModel OpenPoseBodyModelFromString(const std::string& s);

struct OpenPoseImportOptions {
  // kAuto: 18 keypoints are COCO-18; 25 are told apart (BODY_25 vs BODY_25B) by
  // geometry: BODY_25's neck (1) and mid-hip (8) lie between the shoulders / hips.
  // ImportOpenPose decides once from the first 20 files of a sequence; a single
  // file decides from its own people (BODY_25 when it cannot tell).
  OpenPoseBodyModel model = OpenPoseBodyModel::kAuto;
  int image_width = 0, image_height = 0;  // 0: unknown, no out-of-image test
  double min_confidence = 0.0;            // joints at or below are missing
};

// The people of one parsed OpenPose document. `detected`, when given, receives the
// body model that was used (never kAuto).
std::vector<Pose2D> OpenPoseFromJson(const JsonCursor& root, const OpenPoseImportOptions& options,
                                     OpenPoseBodyModel* detected = nullptr);
// One file. Throws Error naming the file and JSON position on any problem.
std::vector<Pose2D> ImportOpenPoseFile(const std::filesystem::path& file,
                                       const OpenPoseImportOptions& options,
                                       OpenPoseBodyModel* detected = nullptr);

struct OpenPoseSequence {
  std::vector<std::filesystem::path> files;  // sorted by frame
  std::vector<int> frame_numbers;            // one per file (see FrameNumberInName)
};
// Lists the per-frame *.json files of a directory (a single file is frame 0).
// Throws when the path does not exist or holds none.
OpenPoseSequence ListOpenPoseSequence(const std::filesystem::path& path);

// Imports a whole sequence into per-frame detections: project frame = file number +
// `frame_offset` (files mapping before frame 0 are skipped); frames without a file
// stay empty. Poses go into FrameDetections::poses (OpenPose gives no segments).
CameraDetections ImportOpenPose(const std::filesystem::path& path, const std::string& camera,
                                const OpenPoseImportOptions& options, int frame_offset = 0);

// The BODY_25-vs-BODY_25B evidence of one "people" array: > 0 favours BODY_25.
int OpenPoseBody25Votes(const JsonCursor& people);

// Maps one person's raw keypoints (x, y, c triples in the model's order) to COCO-18.
Pose2D OpenPoseToCoco18(const std::vector<double>& xyc, OpenPoseBodyModel model);

}  // namespace panopose
