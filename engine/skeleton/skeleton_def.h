// The 18-joint skeleton in OpenPose COCO-18 order, and its kinematic tree rooted
// at the neck (the paper's section 3.3).
#pragma once

#include <array>
#include <string>

namespace panopose {

constexpr int kNumJoints = 18;

enum Joint : int {
  kNose = 0,
  kNeck = 1,
  kRShoulder = 2,
  kRElbow = 3,
  kRWrist = 4,
  kLShoulder = 5,
  kLElbow = 6,
  kLWrist = 7,
  kRHip = 8,
  kRKnee = 9,
  kRAnkle = 10,
  kLHip = 11,
  kLKnee = 12,
  kLAnkle = 13,
  kREye = 14,
  kLEye = 15,
  kREar = 16,
  kLEar = 17,
};

// Joint names as OpenPose writes them ("Nose", "Neck", "RShoulder", ...).
const char* JointName(int joint);
// -1 when unknown.
int JointFromName(const std::string& name);

// Parent of each joint in the kinematic tree; the neck (root) has -1.
constexpr std::array<int, kNumJoints> kJointParent = {
    kNeck,  -1,     kNeck,     kRShoulder, kRElbow, kNeck,  kLShoulder, kLElbow, kNeck,
    kRHip,  kRKnee, kNeck,     kLHip,      kLKnee,  kNose,  kNose,      kREye,   kLEye};

constexpr int kNumBones = kNumJoints - 1;
// Bone b connects kBones[b].first (parent) to kBones[b].second (child).
struct Bone {
  int parent, child;
};
extern const std::array<Bone, kNumBones> kBones;
// The bone ending at `joint` (-1 for the root).
int BoneOfJoint(int joint);

// Left/right mirror of each joint (itself for nose and neck).
constexpr std::array<int, kNumJoints> kJointMirror = {
    kNose, kNeck,   kLShoulder, kLElbow, kLWrist, kRShoulder, kRElbow, kRWrist, kLHip,
    kLKnee, kLAnkle, kRHip,      kRKnee,  kRAnkle, kLEye,      kREye,   kLEar,   kREar};

// A parent-before-child ordering of all joints (root first).
extern const std::array<int, kNumJoints> kJointTopologicalOrder;

}  // namespace panopose
