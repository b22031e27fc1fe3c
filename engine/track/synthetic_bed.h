// A small self-contained synthetic test bed for matching and tracking: people as
// banded cylinders (head, top, trousers, shoes) walking on the floor, boxes as
// occluders, rendered with a z-buffer into the two equirect cameras of
// MakeStereo360Rig, with seeded detector noise (mask jitter, misses, false
// positives, shuffled segment order). Ground truth: the person behind every
// segment and who is visible in each camera. Used by unit tests, the ablation
// tables and `panopose bench track`; the full scene generator lives in engine/synth.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/camera/rig.h"
#include "engine/data/detections.h"
#include "engine/match/segment_features.h"
#include "engine/session/settings.h"

namespace panopose {

struct BedPerson {
  int id = 0;
  std::array<cv::Vec3b, 4> bands{};  // BGR: head, top, trousers, shoes
  double height_m = 1.75, radius_m = 0.22;
  std::vector<Eigen::Vector2d> waypoints;  // one point: standing still
  bool closed = true;     // loop through the waypoints; false: walk there and back
  double speed_mps = 1.1;
  double start_m = 0;     // distance along the path at frame 0
};

struct BedBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero(), half = Eigen::Vector2d(0.4, 0.3);
  double height_m = 1.2;
  cv::Vec3b colour{40, 90, 140};
};

struct BedNoise {
  double colour_sigma = 5.0;      // per-pixel colour noise (0..255)
  int mask_jitter_px = 2;         // masks randomly eroded/dilated up to this
  double miss_prob = 0.02;        // a visible person gets no segment
  double false_positive_prob = 0.01;  // per camera frame: one spurious segment
  int min_pixels = 60;            // fewer visible pixels: not detectable
  double min_visible_fraction = 0.12;  // of the unoccluded silhouette
};

struct BedScene {
  std::string name = "bed";
  Stereo360RigOptions rig;
  int frames = 300;
  double fps = 30.0;
  std::vector<BedPerson> people;
  std::vector<BedBox> boxes;
  BedNoise noise;
  uint64_t seed = 1;
};

// occluded-crate, double-square-8, random-walk, seminar-room, outdoor-2, outdoor-4,
// outdoor-6 (after the paper's datasets), and crowd-N for any N >= 1 (benchmarks).
// Throws Error for an unknown name.
BedScene MakeBedPreset(const std::string& name, uint64_t seed = 1);
std::vector<std::string> BedPresetNames();

// Floor position of a person at time t (seconds).
Eigen::Vector2d BedPersonPosition(const BedPerson& p, double t);

struct BedGroundTruth {
  std::vector<int> segment_person;  // per segment: person id, -1 = false positive
  std::vector<int> visible;         // people with enough visible pixels
};

struct BedSequence {
  Rig rig;
  std::array<CameraDetections, 2> detections;
  SequenceFeatures features;
  std::array<std::vector<BedGroundTruth>, 2> truth;  // per camera, per frame
  std::vector<std::vector<Eigen::Vector2d>> floor_truth;  // per frame, per person (scene order)
  std::array<std::vector<cv::Mat3b>, 2> images;  // only when keep_images
};

struct BedRenderOptions {
  AppearanceSettings appearance;
  bool keep_images = false;
  bool compute_features = true;
};

BedSequence RenderBed(const BedScene& scene, const BedRenderOptions& options = {});

}  // namespace panopose
