// Every weight and threshold of the pipeline, with the paper's values as defaults.
// Each paper term is a cost (lower is better); docs/algorithms.md records how each
// of the paper's similarity-style terms was turned into a cost.
#pragma once

#include <string>
#include <vector>

#include "engine/core/json_file.h"

namespace panopose {

struct AppearanceSettings {  // section 3.1
  int hist_bins = 20;           // B
  int bands = 4;                // b
  int normalised_height = 128;  // kappa, pixels; width scales proportionally
  double phi_glo = 2.0;
  double phi_reg = 1.0;
  double phi_loc = 3.0;
  double lambda_hue_deg = 10.0;  // lambda: per-row hue threshold, degrees
  double zeta_sat = 50.0;        // zeta: per-row saturation threshold (0..255 scale)
};

struct MatchSettings {  // eq. 3, eq. 5
  double phi_scale = 1.0;
  double reject_cost = 6.0;  // pairs costlier than this are not matched
  // Height agreement (ours, not in eq. 3; docs/tracking.md "Height agreement"; 0 =
  // off, variant no-height-agreement): the standing height that each camera's
  // segment top implies at the pair's floor point must agree; adds
  // phi_height x min(1, max(0, |ln(H_a / H_b)| - e_a - e_b) / ln 1.5), e_c the
  // relative height change a 2-pixel error in camera c's top row makes. Eq. 5 only
  // asks the point to be about a baseline away; this asks the two segments to be
  // one person's.
  double phi_height = 3.0;
  // Visible extent (ours, not in eq. 3; docs/tracking.md "Visible extent"; 0 = off,
  // variant no-extent): at the pair's floor point, the height span from each
  // segment's top row to its bottom row must be a person's. E_hi, the larger of the
  // two cameras' spans, below extent_min_m (a person seen only from the chest up is
  // still more), or E_lo, the smaller, above extent_max_m, adds
  // phi_extent x min(1, excess / ln 1.5), the excess |ln| beyond the bound. A wrong
  // pair of far people meets nearer or farther than both, and its spans shrink or
  // grow with that distance; eq. 5 and the height agreement do not see it, because
  // the top rows of far people are near the horizon at any depth.
  double phi_extent = 3.0;
  double extent_min_m = 0.5;
  double extent_max_m = 2.5;
};

struct TrackSettings {  // eq. 6
  double phi_p = 2.0;  // against the previous frame
  double phi_o = 2.0;  // against the first appearance s_0
  double phi_d = 1.0;  // height prediction
  double phi_a = 2.0;  // azimuth prediction
  double reject_threshold = 0.6;  // the paper's F < 0.6 rule (see docs/algorithms.md)
  int jump_min_frames = 15;       // a "jump" lasts more than this many frames
  // (ours, docs/tracking.md) Track management around eq. 6.
  int max_lost_frames = 150;          // a person unseen in both cameras this long is retired
  double lost_gate_growth = 0.1;      // position terms divided by 1 + this per missed frame
  double max_speed_mps = 3.0;         // fastest plausible walk (triangulation validity)
  double triangulation_slack_m = 1.0;  // allowed floor-point jump beyond max_speed
  double position_gate = 0.6;  // recovery pass: max Phi_D D + Phi_A A (0 = no recovery pass)
  // Re-identification: eq. 3's colour cost col against a track's first appearance.
  double reid_gate = 6.0;    // at most this to recover, adopt or re-identify a lost track
  double reid_margin = 0.5;  // ... and no other track's first appearance closer by this
};

struct SkeletonSettings {  // section 3.3, bone lengths
  double trim_fraction = 0.10;  // 10 % trimmed at each end
};

struct FitSettings {  // eq. 7
  double s = 2.0;  // exponent: 2 indoor, 0.5 outdoor
  // The paper gives no weights; these are the preset ablation's (docs/fitting.md):
  // lambda_mv at 1 over-smooths and lambda_ac at 1 locked one walker into a mirrored pose.
  double weight_cv = 1.0;
  double weight_mv = 0.3;
  double weight_ac = 0.1;
  double robust_loss_px = 20.0;  // Cauchy loss scale against mis-detections
  double min_confidence = 0.1;   // 2D joints below this are treated as missing
  int max_iterations = 50;
  // (ours, docs/fitting.md "Windowed smoother") frames solved jointly after the
  // per-frame pass; 0 = off (the paper's per-frame fit only, about half the time).
  int smoother_window = 40;
};

// (ours, docs/detection.md) The built-in detector of `panopose detect`. Model paths
// are relative to the project file's directory; "" = the default (BlazePose: the
// converted model in the cache; the others have none and must be given).
struct DetectSettings {
  std::vector<std::string> proposers = {"background"};  // any of background, darknet, onnx, maskrcnn
  std::string pose_model = "blazepose";                // blazepose, openpose-caffe, onnx
  // Top-down crops (BlazePose, ONNX heatmap models; OpenPose with placement "proposals").
  double crop_scale = 1.25;
  double min_pose_score = 0.5;
  int refine_passes = 1;  // BlazePose only
  double mask_threshold = 0.5;
  // Proposers.
  int background_samples = 25;
  double background_threshold = 30.0;
  std::string darknet_cfg, darknet_weights;
  double darknet_min_score = 0.35;
  int darknet_input_size = 320;
  std::string onnx_detector;  // boxes model, output contract in docs/detection.md
  int onnx_detector_input_size = 320;
  double onnx_detector_min_score = 0.5;
  // Mask R-CNN (TF frozen graph + OpenCV's text graph); its masks are the segments,
  // thresholded at mask_threshold.
  std::string maskrcnn_graph, maskrcnn_pbtxt;
  int maskrcnn_input_size = 800;
  double maskrcnn_min_score = 0.5;
  int views = 6;  // gnomonic views around the horizon for box detectors and OpenPose tiles
  double view_half_fov_deg = 50.0;
  double view_elevation_deg = -10.0;
  // Pose models.
  std::string blazepose_variant = "full";  // lite, full, heavy
  std::string blazepose_model;
  std::string openpose_prototxt, openpose_caffemodel;
  std::string openpose_placement = "views";  // views (tiles around the horizon) or proposals
  int openpose_input_size = 368;
  double openpose_peak_threshold = 0.1;
  double openpose_paf_threshold = 0.05;
  int openpose_min_joints = 4;
  double openpose_min_mean_score = 0.4;
  std::string onnx_pose_model;
  std::string onnx_pose_layout = "heatmaps";  // heatmaps (K = 17 or 18) or openpose (57 channels)
  int onnx_pose_input_size = 256;
  double onnx_pose_scale = 1.0 / 255.0;  // blob = (pixel - mean) * scale, RGB order
  double onnx_pose_mean = 0.0;
  double onnx_pose_min_confidence = 0.1;
};

struct Settings {
  AppearanceSettings appearance;
  MatchSettings match;
  TrackSettings track;
  SkeletonSettings skeleton;
  FitSettings fit;
  DetectSettings detect;
};

Json SettingsToJson(const Settings& s);
// Missing members keep their defaults; unknown members and wrong types are errors
// naming the JSON path.
Settings SettingsFromJson(const JsonCursor& node);

}  // namespace panopose
