// Importing per-frame instance-id PNG masks: one PNG per frame, each pixel the id of
// the person it belongs to, 0 = background. 8- or 16-bit single-channel PNGs hold
// the id directly; in a colour PNG the id is R * 65536 + G * 256 + B. Each id present
// in a frame becomes one segment (on 360 images a person straddling the seam stays
// one wrapped segment). Frame numbers come from the file names (see
// FrameNumberInName in engine/io/import_keypoints.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/data/detections.h"

namespace panopose {

struct InstancePngOptions {
  bool wrap_horizontal = true;  // equirect input by default
  int min_area_px = 1;          // smaller instances are dropped
  // Expected image size; 0 = any. A mismatch is an error naming the file.
  int image_width = 0, image_height = 0;
  std::vector<int> ignore_ids;  // e.g. 255 for a "void" label
};

// The instance ids of one decoded image (CV_8UC1, CV_16UC1 or CV_8UC3/4) as a
// CV_32S id image.
cv::Mat1i InstanceIdImage(const cv::Mat& image);

struct InstanceFrame {
  std::vector<int> ids;  // parallel to detections.segments, ascending
  FrameDetections detections;
};
InstanceFrame InstancesFromIdImage(const cv::Mat1i& ids, const InstancePngOptions& options);
InstanceFrame ImportInstancePngFile(const std::filesystem::path& file, const InstancePngOptions& options);

// A directory of per-frame PNGs (or one PNG): project frame = file number +
// frame_offset. Each frame's segment ids are returned in `ids_per_frame` if given.
CameraDetections ImportInstancePngs(const std::filesystem::path& path, const std::string& camera,
                                    const InstancePngOptions& options, int frame_offset = 0,
                                    std::vector<std::vector<int>>* ids_per_frame = nullptr);

// Writes one frame's segments as a 16-bit instance PNG (segment i gets id i + 1);
// atomic (temp file + rename).
void WriteInstancePng(const std::filesystem::path& file, const FrameDetections& frame, int width,
                      int height);

}  // namespace panopose
