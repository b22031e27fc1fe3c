#include "engine/skeleton/skeleton_def.h"

namespace panopose {
namespace {

constexpr const char* kNames[kNumJoints] = {
    "Nose", "Neck",  "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist", "RHip",
    "RKnee", "RAnkle", "LHip",    "LKnee",  "LAnkle", "REye",      "LEye",   "REar",   "LEar"};

std::array<Bone, kNumBones> MakeBones() {
  std::array<Bone, kNumBones> bones{};
  int b = 0;
  for (int j : kJointTopologicalOrder)
    if (kJointParent[j] >= 0) bones[b++] = Bone{kJointParent[j], j};
  return bones;
}

}  // namespace

const std::array<int, kNumJoints> kJointTopologicalOrder = {
    kNeck, kNose, kREye, kLEye, kREar, kLEar, kRShoulder, kRElbow, kRWrist,
    kLShoulder, kLElbow, kLWrist, kRHip, kRKnee, kRAnkle, kLHip, kLKnee, kLAnkle};

const std::array<Bone, kNumBones> kBones = MakeBones();

const char* JointName(int joint) {
  return joint >= 0 && joint < kNumJoints ? kNames[joint] : "?";
}

int JointFromName(const std::string& name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (name == kNames[j]) return j;
  return -1;
}

int BoneOfJoint(int joint) {
  for (int b = 0; b < kNumBones; ++b)
    if (kBones[b].child == joint) return b;
  return -1;
}

}  // namespace panopose
