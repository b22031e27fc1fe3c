// COCO run-length encoding of binary masks (the pycocotools format).
//
// Runs are counted in column-major (Fortran) order over an h x w mask and start
// with a run of zeros (possibly empty): counts = [zeros, ones, zeros, ...].
// The compressed string form is pycocotools' rleToString: each count (from the
// third on, as a difference to the count two before) is written as 5-bit groups
// with a continuation bit, offset by 48 into printable ASCII.
//
// 360 images: a mask that crosses the left/right seam is still ONE mask (its
// pixels simply lie at both edges); nothing here splits it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/json_file.h"
#include "engine/data/wrapped_mask.h"

namespace panopose {

struct CocoRle {
  int height = 0, width = 0;
  std::vector<uint32_t> counts;
  // Number of foreground pixels.
  uint64_t Area() const;
};

// Encodes pixels where mask == value (CV_8U). When `value` < 0 every non-zero
// pixel counts. Rows outside [row_begin, row_end) (row_end < 0: the image height)
// are known to be background and are not scanned (speed only).
// `columns` (optional, one flag per column): columns flagged 0 are known to be
// background and are not scanned either.
CocoRle EncodeRle(const cv::Mat& mask, int value = -1, int row_begin = 0, int row_end = -1,
                  const std::vector<uint8_t>* columns = nullptr);
// Decodes into a CV_8U mask of 0/1.
cv::Mat DecodeRle(const CocoRle& rle);
// Decodes straight into the mask's tight crop (0/255), exactly
// WrappedMask::FromFullImage(DecodeRle(rle) > 0, wrap_horizontal), without the
// full-size image: time and memory follow the runs and the crop, not the image
// (a 1920 x 960 frame's full-size decode, compare and scan cost ~8 MB of writes per
// segment). The counts must sum to height x width (the importer checks). An empty
// mask gives an empty WrappedMask of the image's size.
WrappedMask RleToWrappedMask(const CocoRle& rle, bool wrap_horizontal);

std::string RleToString(const CocoRle& rle);
// Throws Error on a malformed string.
CocoRle RleFromString(const std::string& counts, int height, int width);

// {"size": [h, w], "counts": "<compressed string>"}
Json RleToJson(const CocoRle& rle);
// Accepts both the compressed string and the plain list form of "counts".
CocoRle RleFromJson(const JsonCursor& c);

}  // namespace panopose
