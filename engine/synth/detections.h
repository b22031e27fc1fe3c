// Simulated detector outputs from the ground truth, so later stages are tested the
// way they will be used: OpenPose-style 2D joints and COCO-style instance segments.
//
// Noise model (per camera, frame and person; every draw from its own seeded stream):
//  - pixel noise: Gaussian, sigma = pixel_sigma * apparent height (mask box height);
//  - joints: visible kept with prob 1 - drop_visible; self-occluded kept with
//    keep_self (lower confidence, 2x noise); occluded by others kept with
//    keep_occluded (low confidence, 4x noise);
//  - left/right swap of every L/R pair with prob swap (doubled when the nose is not
//    visible: people seen from behind);
//  - missed people: prob miss, or miss_occluded when under a third of the in-image
//    joints are visible; nobody with fewer than min_pixels mask pixels is detected;
//  - false positives: a Poisson number (mean false_positives per frame) of small
//    low-confidence skeletons (keypoints only);
//  - segments: the instance mask blurred and thresholded against a smooth noise field
//    (boundary noise of about boundary_px pixels); people whose boxes overlap are
//    merged into one segment with prob merge.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/io/coco_rle.h"
#include "engine/io/openpose_json.h"
#include "engine/synth/ground_truth.h"

namespace panopose::synth {

struct NoiseModel {
  double pixel_sigma = 0.0;
  double drop_visible = 0.0, keep_self = 1.0, keep_occluded = 0.0;
  double swap = 0.0, miss = 0.0, miss_occluded = 0.0;
  double false_positives = 0.0;
  double boundary_px = 0.0, merge = 0.0;
  int min_pixels = 20;
};
// "clean" | "openpose-like" | "hard"; throws Error for other names.
NoiseModel NoisePreset(const std::string& name);

struct SimulatedSegment {
  CocoRle rle;
  std::vector<int> gt_ids;  // people it covers (empty: false positive)
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // wrapped box (ground_truth.h convention)
  double score = 0.0;
};

struct SimulatedDetections {
  std::vector<OpenPosePerson> people;
  std::vector<int> people_gt;  // gt id per entry of `people`, -1 for false positives
  std::vector<SimulatedSegment> segments;
};

// `scratch`: a CV_8UC1 zero image of the frame size, reused between calls (it is
// left zeroed).
SimulatedDetections SimulateDetections(const NoiseModel& noise,
                                       const std::vector<GtPersonView>& views,
                                       const cv::Mat& ids, uint64_t seed, cv::Mat* scratch);

}  // namespace panopose::synth
