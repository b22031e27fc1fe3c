// Writing OpenPose's per-frame keypoint JSON (format version 1.3, COCO-18 body).
// Files are named the way OpenPose names them: <name>_<12-digit frame>_keypoints.json.
// A missing joint is written as (0, 0, 0), as OpenPose does.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/skeleton/skeleton_def.h"

namespace panopose {

struct OpenPoseKeypoint {
  double x = 0.0, y = 0.0;  // pixels, pixel centres at integers
  double confidence = 0.0;  // 0 = not detected
};

struct OpenPosePerson {
  std::array<OpenPoseKeypoint, kNumJoints> body;  // COCO-18 order
};

// "cam_a", 123 -> "cam_a_000000000123_keypoints.json"
std::string OpenPoseFileName(const std::string& name, int frame);
Json OpenPoseFrameToJson(const std::vector<OpenPosePerson>& people);
void WriteOpenPoseFrame(const std::filesystem::path& file, const std::vector<OpenPosePerson>& people);
// Minimal reader (body keypoints of COCO-18 files only), used by tests; the full
// importer lives elsewhere. Throws Error naming the file and field.
std::vector<OpenPosePerson> ReadOpenPoseFrame(const std::filesystem::path& file);

}  // namespace panopose
