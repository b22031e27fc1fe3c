// Per-frame poses of every person in a scene, from the spec's motions
// (procedural paths with a walk cycle, or BVH clips).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/synth/body.h"
#include "engine/synth/scene_spec.h"

namespace panopose::synth {

// A floor path parameterised by arc length (metres), sampled every ~2 cm.
class FloorPath {
 public:
  // `closed`: the path loops (distance wraps); open paths clamp at the ends.
  FloorPath(std::vector<Eigen::Vector2d> points, bool closed);
  double length() const { return cumulative_.back(); }
  bool closed() const { return closed_; }
  // Position and tangent heading (radians, 0 = +X, counter-clockwise) at distance s.
  void Sample(double s, Eigen::Vector2d* xy, double* heading) const;

 private:
  Eigen::Vector2d PositionAt(double s) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;
  bool closed_;
};

// The path a procedural motion follows (line: there and back with U-turns;
// figure8: a lemniscate; random_walk: a smooth loop through seeded waypoints).
FloorPath MakeMotionPath(const MotionSpec& m, uint64_t scene_seed, int person_index);

// poses[frame][person] for all frames of the scene. Loads BVH clips as needed;
// a missing clip with "required": false makes that person stand still.
std::vector<std::vector<BodyPose>> ComputeSceneMotion(const SceneSpec& spec);

}  // namespace panopose::synth
