// A person's body: proportions, a posed skeleton (the 18 COCO joints plus the few
// extra points the renderer needs) and the procedural walk cycle.
// Units: metres and radians; world +Z up.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/skeleton/skeleton_def.h"
#include "engine/synth/scene_spec.h"

namespace panopose::synth {

// Segment lengths in metres, from height and the spec's ratios (after Drillis &
// Contini's fractions of stature).
struct BodyShape {
  double height_m = 1.75;
  double upper_arm = 0, forearm = 0, thigh = 0, shin = 0;
  double shoulder_half = 0;  // neck -> shoulder joint
  double hip_half = 0;       // pelvis centre -> hip joint
  double trunk = 0;          // pelvis centre -> neck
  double ankle_height = 0;   // ankle joint above the sole
  double foot = 0;           // heel -> toe
  double girth = 1.0;        // multiplier on body part radii
};
BodyShape MakeBodyShape(const PersonSpec& p);

struct BodyPose {
  std::array<Eigen::Vector3d, kNumJoints> joints;  // world, metres, COCO-18 order
  Eigen::Vector3d pelvis = Eigen::Vector3d::Zero();
  Eigen::Vector3d head_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d head_forward = Eigen::Vector3d::UnitX();  // unit
  Eigen::Vector3d head_up = Eigen::Vector3d::UnitZ();       // unit, orthogonal to forward
  Eigen::Vector3d body_forward = Eigen::Vector3d::UnitX();  // unit, horizontal
  std::array<Eigen::Vector3d, 2> toe;  // [0] right, [1] left: front of the shoe, world
};

// Head ellipsoid semi-axes (forward, left, up) for a body shape, metres.
Eigen::Vector3d HeadSemiAxes(const BodyShape& shape);
// Sets nose, eyes and ears on the head ellipsoid's surface from head_centre,
// head_forward and head_up.
void PlaceFaceJoints(const BodyShape& shape, BodyPose* pose);

// The procedural gait: a person at floor position `xy` facing `heading` (radians,
// 0 = +X, counter-clockwise) at gait phase `phase` (radians, one stride = 2 pi).
// `amplitude` scales the swing (0 = standing still, 1 = a normal walk); `sway`
// (radians) adds a small idle motion for standing people.
BodyPose ProceduralPose(const BodyShape& shape, const Eigen::Vector2d& xy, double heading,
                        double phase, double amplitude, double sway = 0.0);

// Hip flexion/extension amplitude of a normal walk (amplitude 1), degrees.
constexpr double kHipSwingDeg = 21.0;
// Distance walked per gait cycle (two steps) at a swing amplitude, metres, so
// the stance foot does not slide.
double StrideLength(const BodyShape& shape, double amplitude);

}  // namespace panopose::synth
