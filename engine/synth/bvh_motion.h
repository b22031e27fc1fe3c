// Mapping CMU 31-joint BVH clips onto the 18 COCO joints, in metres with +Z up.
//
// Axes: CMU clips are Y up with the actor facing +Z and +X to the actor's left.
// We map BVH (x, y, z) -> world (x, -z, y) scaled by `scale` (metres per file unit;
// CMU: 0.0254 / 0.45), a proper rotation, so the actor faces -Y in world at rest.
// Joints: shoulders/elbows/wrists/hips/knees/ankles map to the namesake CMU joints;
// neck = the midpoint of the shoulders (OpenPose's neck); nose, eyes and ears lie on
// a head ellipsoid fitted between the CMU "Head" joint and its end site (crown).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/io/bvh.h"
#include "engine/synth/body.h"

namespace panopose::synth {

// One pose per clip frame, in the clip's own floor frame converted to Z-up metres:
// the floor is z = 0 at the lowest toe of the clip. Throws Error naming the
// missing CMU joint when the hierarchy is not CMU-like.
std::vector<BodyPose> CmuClipToPoses(const BvhClip& clip, double scale, const BodyShape& shape);

// The pose moved rigidly: p -> rotation * p + translation.
BodyPose TransformPose(const BodyPose& pose, const Eigen::Matrix3d& rotation,
                       const Eigen::Vector3d& translation);
// Linear blend of joint positions (w in [0, 1]); directions renormalised.
BodyPose InterpolatePose(const BodyPose& a, const BodyPose& b, double w);

}  // namespace panopose::synth
