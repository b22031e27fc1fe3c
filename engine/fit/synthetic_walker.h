// A small synthetic test bed for the fitter (tests, ablations, `panopose bench
// fit`): people with known bone lengths walking a circle or a line, their COCO-18
// joints projected into every rig camera with seeded OpenPose-like corruption
// (pixel noise, dropouts, left/right swaps, outliers). The full scene generator
// lives in engine/synth; this one needs nothing but a rig.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/camera/rig.h"
#include "engine/fit/skeleton_fitter.h"

namespace panopose {

struct WalkerSpec {
  double height_m = 1.75;
  double arm_ratio = 1.0, leg_ratio = 1.0;
  // Circle path (radius > 0) about `centre`, or a line from `from` to `to` and back.
  Eigen::Vector2d centre = Eigen::Vector2d(0, 3);
  double radius_m = 1.5;
  Eigen::Vector2d from = Eigen::Vector2d(-2, 3), to = Eigen::Vector2d(2, 3);
  double speed_mps = 1.2;
  double phase = 0;  // start offset along the path, radians of the circle / fraction of the line
};

struct Noise2DSpec {
  double sigma_px = 0;       // Gaussian pixel noise (per axis)
  double dropout = 0;        // probability a joint is missing
  double swap = 0;           // probability per frame and camera of a left/right swap (legs or all)
  double outlier = 0;        // probability a joint is displaced by 30..120 px
  double min_confidence = 0.3, max_confidence = 1.0;
  static Noise2DSpec Clean() { return {}; }
  // Roughly OpenPose on 1920x960 equirect people at 2..5 m (our assumption).
  static Noise2DSpec OpenPoseLike() { return {3.0, 0.05, 0.02, 0.01, 0.3, 1.0}; }
};

struct SyntheticSceneSpec {
  std::vector<WalkerSpec> people;
  int frames = 120;
  double fps = 30;
  uint64_t seed = 1;
  Noise2DSpec noise;
  // Person p is unseen (all cameras) for frames [hide_from, hide_to) when set.
  int hide_person = -1, hide_from = 0, hide_to = 0;
};

struct SyntheticScene {
  std::vector<std::vector<Pose3D>> gt;        // [person][frame]
  std::vector<std::array<double, kNumBones>> gt_bones;  // [person]
  std::vector<PersonObservations> observed;   // noisy 2D per rig camera (all roles)
  std::vector<PersonObservations> clean;      // exact projections per rig camera
};

// Bone lengths (indexed like kBones) of a walker.
std::array<double, kNumBones> WalkerBoneLengths(const WalkerSpec& w);
// The walker's exact joints at time t (seconds).
Pose3D WalkerPose(const WalkerSpec& w, double t);

SyntheticScene MakeSyntheticScene(const Rig& rig, const SyntheticSceneSpec& spec);

}  // namespace panopose
