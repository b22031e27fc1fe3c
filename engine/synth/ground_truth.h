// Per-camera ground truth of a rendered frame: 2D joints with visibility and the
// wrapped bounding box of each person's instance mask.
//
// Visibility of a joint (v): 2 = visible: its pixel (the projection rounded to the
// nearest pixel centre, column wrapped) shows this person at a depth no more than
// `tolerance` in front of the joint; 1 = self-occluded: the pixel shows a closer
// surface of the same person; 0 = occluded by another person or the scene, not
// imaged at all, or too thin to cover its pixel.
//
// Wrapped boxes: [x0, y0, x1, y1] in inclusive pixel indices. x0 > x1 means the box
// crosses the seam and covers columns x0..w-1 and 0..x1. The box is the smallest
// circular column interval holding every mask pixel.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/camera/rig.h"
#include "engine/synth/body.h"
#include "engine/synth/render.h"

namespace panopose::synth {

struct GtJoint2D {
  double x = 0.0, y = 0.0;  // RigCamera::ProjectWorld, pixels
  int v = 0;                // 2 visible, 1 self-occluded, 0 otherwise
  bool in_image = false;
};

struct GtPersonView {
  int id = 0;  // person index (mask value id + 1)
  std::array<GtJoint2D, kNumJoints> joints;
  int pixels = 0;  // mask area
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // wrapped box; x1 < 0 when the mask is empty
  bool wraps() const { return pixels > 0 && x0 > x1; }
};

// Joint depth tolerance (metres) for a person of height `height_m`.
inline double VisibilityTolerance(double height_m) { return 0.06 * height_m; }

// `people`: one geometry per scene person (index = id); `shapes` their heights.
std::vector<GtPersonView> ComputeGroundTruthViews(const RigCamera& camera, const CameraRays& rays,
                                                  const FrameBuffers& frame,
                                                  const std::vector<BodyPose>& poses,
                                                  const std::vector<PersonGeometry>& people,
                                                  const std::vector<double>& heights_m);

// Wrapped bounding box of the pixels where ids == value, scanning rows
// [row0, row1] (all when row1 < 0) and the unwrapped columns [col0, col1] (taken
// modulo the width; all when col1 < col0). Returns false when there are none.
bool WrappedMaskBox(const cv::Mat& ids, int value, int* x0, int* y0, int* x1, int* y1,
                    int* pixels, int row0 = 0, int row1 = -1, int col0 = 0, int col1 = -1);
// The smallest circular interval [x0, x1] holding every occupied column
// (x0 > x1: it wraps). False when no column is occupied.
bool WrappedColumnsBox(const std::vector<uint8_t>& occupied, int* x0, int* x1);

// Pixel index of a sub-pixel position: round to the nearest centre, wrap columns.
inline void PixelIndex(double x, double y, int width, int height, int* col, int* row) {
  int c = static_cast<int>(std::floor(x + 0.5)) % width;
  if (c < 0) c += width;
  *col = c;
  *row = std::min(std::max(static_cast<int>(std::floor(y + 0.5)), 0), height - 1);
}

}  // namespace panopose::synth
