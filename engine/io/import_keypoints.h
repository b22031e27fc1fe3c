// Shared helpers of the importers: the COCO-17 -> COCO-18 joint map, the rule that
// turns a raw (x, y, confidence) into a present or missing joint, and per-frame
// file listing.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/data/pose2d.h"

namespace panopose {

// For each COCO-18 joint, its index in the 17-keypoint COCO order (nose, eyes, ears,
// shoulders, elbows, wrists, hips, knees, ankles; left before right); -1 for the
// neck, which COCO lacks and which is the shoulders' midpoint.
constexpr std::array<int, kNumJoints> kCoco18FromCoco17 = {0,  -1, 6,  8, 10, 5, 7, 9, 12,
                                                           14, 16, 11, 13, 15, 2, 1, 4, 3};

struct KeypointFilter {
  int image_width = 0, image_height = 0;  // 0: unknown (only negative positions are outside)
  double min_confidence = 0.0;
  // A joint: present when finite, confidence > min_confidence and inside the image
  // (pixel centres at integers, so the image spans [-0.5, w - 0.5)); otherwise
  // missing (position zero, confidence 0).
  Keypoint2D Make(double x, double y, double confidence) const;
};

// Sets the neck to the shoulders' midpoint (confidence: the smaller of the two)
// when both shoulders are present; otherwise the neck is missing.
void SetNeckFromShoulders(Pose2D* pose);

// Frame number of a per-frame file: the last run of digits in the stem after
// removing a trailing "_keypoints" ("cam_000000000012_keypoints.json" -> 12,
// "cam01.0003.json" -> 3); -1 when there is none.
int FrameNumberInName(const std::filesystem::path& file);

struct FrameFiles {
  std::vector<std::filesystem::path> files;  // sorted by frame
  std::vector<int> frame_numbers;            // one per file
};
// The files of a directory whose extension (case-insensitive, with the dot) is one
// of `extensions`, numbered by FrameNumberInName when every file has a distinct
// number, else in sorted name order. A regular file is a one-file sequence (frame
// 0). Throws Error naming `path` when it does not exist or holds no such file;
// `what` names the kind of file in that message ("OpenPose *.json").
FrameFiles ListFrameFiles(const std::filesystem::path& path, const std::vector<std::string>& extensions,
                          const std::string& what);

}  // namespace panopose
