// Bottom-up decoding of OpenPose's COCO output (Cao et al., "Realtime Multi-Person
// 2D Pose Estimation using Part Affinity Fields", CVPR 2017), our own implementation:
//
//   19 heatmaps (18 COCO-18 joints + background) and 38 PAF channels (19 limbs x
//   (x, y) unit-vector fields), all at one resolution
//   -> peaks per joint heatmap: above `peak_threshold`, the maximum of their 3x3
//      neighbourhood (ties broken in raster order), refined by a parabola through the log values (exact for Gaussians)
//   -> per limb, every (A, B) candidate pair scored by the line integral of the PAF
//      along A->B (`paf_samples` samples: mean of PAF . unit(B - A), plus OpenPose's
//      distance prior min(0.5 H / |B - A| - 1, 0)); a pair is kept when at least
//      `min_sample_fraction` of the samples exceed `paf_threshold` and the score > 0
//   -> per limb, greedy bipartite matching (best score first, each candidate once)
//   -> people assembled limb by limb along the COCO tree (a connection extends the
//      person holding one end, merges two people with disjoint joints, or starts a
//      person; the two redundant shoulder-ear limbs never start one)
//   -> people with fewer than `min_joints` joints or a mean score (peak scores plus
//      limb scores over the joint count) below `min_mean_score` are dropped.
// Joints come out in map pixels (centres at integers), confidence = peak value.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/data/pose2d.h"

namespace panopose {

constexpr int kOpenPoseHeatmaps = 19;  // 18 joints + background
constexpr int kOpenPosePafs = 38;
constexpr int kOpenPoseChannels = kOpenPoseHeatmaps + kOpenPosePafs;  // net_output of COCO
constexpr int kOpenPoseLimbs = 19;

struct OpenPoseLimb {
  int a, b;          // COCO-18 joints (the PAF points from a to b)
  int paf_x, paf_y;  // channels within the 38 PAF channels
};
// OpenPose's COCO_18 body-part pairs and PAF indices (poseParameters.cpp), in its order.
extern const std::array<OpenPoseLimb, kOpenPoseLimbs> kOpenPoseCocoLimbs;

struct OpenPoseDecodeOptions {
  double peak_threshold = 0.1;  // OpenPose's defaults
  double paf_threshold = 0.05;
  int paf_samples = 10;
  double min_sample_fraction = 0.8;
  int min_joints = 4;
  double min_mean_score = 0.4;
  // Height used by the distance prior (0: the maps' height).
  double prior_height = 0.0;
};

struct OpenPosePeak {
  Eigen::Vector2d px;
  double score;
};

// Peaks of one heatmap (map pixels), strongest first.
std::vector<OpenPosePeak> FindHeatmapPeaks(const cv::Mat1f& heatmap, double threshold);

// `heatmaps`: 18 or 19 maps (a 19th, the background, is ignored); `pafs`: 38 maps of
// the same size. Throws Error when the counts or sizes are wrong.
std::vector<Pose2D> DecodeOpenPose(const std::vector<cv::Mat1f>& heatmaps, const std::vector<cv::Mat1f>& pafs,
                                   const OpenPoseDecodeOptions& options = {});

// Ground-truth style maps of known people (map pixels), as OpenPose trains on them:
// heatmap = max over people of a Gaussian (sigma) at each present joint, background =
// 1 - max of the joint maps; PAF = unit vector from a to b on pixels within
// `limb_half_width` of the limb segment, averaged where people overlap. For tests
// and synthetic data.
void RenderOpenPoseMaps(const std::vector<Pose2D>& people, cv::Size size, double sigma, double limb_half_width,
                        std::vector<cv::Mat1f>* heatmaps, std::vector<cv::Mat1f>* pafs);

}  // namespace panopose
