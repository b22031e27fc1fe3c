// Importing COCO JSON person annotations and detection/keypoint results.
//
// Two layouts are read:
//  - an annotation file {"images": [...], "annotations": [...], "categories": [...]}
//  - a results file: a JSON array of {"image_id", "category_id", "score",
//    "keypoints"?, "segmentation"?, "bbox"?}
// Keypoints: 17 COCO keypoints -> the 18-joint COCO-18 skeleton (neck = shoulders'
// midpoint). In annotations the third value is the visibility flag (0 = not
// labelled -> missing; 1, 2 -> present with confidence 1); in results it is the
// joint score (0 -> missing). Positions outside the image are missing too.
// Segmentation: polygons (rasterised with pixel centres at integers, i.e. COCO's
// continuous coordinates shifted by -0.5), uncompressed RLE ({"counts": [..]})
// and compressed RLE strings ({"counts": "..."}), via engine/io/coco_rle.h.
// Errors name the file and the JSON pointer of the offending value.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/data/detections.h"

namespace panopose {

struct CocoImportOptions {
  int category_id = 1;          // COCO's "person"
  bool skip_crowd = true;       // iscrowd = 1 regions are not one person
  double min_score = 0.0;       // results below are dropped
  bool wrap_horizontal = false;  // 360 images: masks may wrap across the seam
  // Image size for results files, which carry none (RLE masks carry their own).
  int image_width = 0, image_height = 0;
};

struct CocoImage {
  int64_t id = 0;
  std::string file_name;  // empty for results files
  int width = 0, height = 0;  // 0 when unknown
  // One segment per instance with a mask (its pose attached when it has keypoints);
  // instances with keypoints but no mask go to `poses`.
  FrameDetections detections;
  struct Instance {
    int64_t annotation_id = 0;  // 0 when the file gives none
    std::array<double, 4> bbox{0, 0, 0, 0};  // COCO [x, y, w, h]; zeros when absent
    bool is_segment = false;  // in detections.segments (else detections.poses)
    int index = 0;            // into that vector
  };
  std::vector<Instance> instances;  // file order
};

struct CocoDataset {
  bool is_results = false;
  std::vector<CocoImage> images;  // annotation files: "images" order; results: by id
  const CocoImage* Find(int64_t image_id) const;
};

CocoDataset CocoFromJson(const JsonCursor& root, const CocoImportOptions& options);
CocoDataset ImportCocoFile(const std::filesystem::path& file, const CocoImportOptions& options);

// The dataset as per-frame detections: frame i = images[i].
CameraDetections CocoToCameraDetections(const CocoDataset& data, const std::string& camera);

// Rasterises COCO polygons ([x0, y0, x1, y1, ...], continuous coordinates) into an
// h x w mask of 0/255.
cv::Mat1b RasterizeCocoPolygons(const std::vector<std::vector<double>>& polygons, int height,
                                int width);
// The same pixels as a tight (wrapped) crop, WrappedMask::FromFullImage of the
// above without the full-size image.
WrappedMask RasterizeCocoPolygonsToMask(const std::vector<std::vector<double>>& polygons, int height, int width,
                                        bool wrap_horizontal);

}  // namespace panopose
