// BVH motion capture import: the HIERARCHY (joints, offsets, channel lists) and the
// MOTION block, plus forward kinematics. Values stay in the file's own units and
// axes (CMU clips: Y up, actor facing +Z, 1 unit = 1/0.45 inch); callers convert
// (see engine/synth/bvh_motion.h for the CMU -> COCO-18 mapping in metres, Z up).
//
// Rotation channels compose in the order they are listed: "Zrotation Yrotation
// Xrotation" gives R = Rz * Ry * Rx (intrinsic), angles in degrees in the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace panopose {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;          // "End Site" joints are named "<parent>_End"
  int parent = -1;           // index into BvhClip::joints; -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // from the parent, file units
  std::vector<BvhChannel> channels;
  int first_channel = 0;     // index of channels[0] within one motion frame
  bool end_site = false;
};

struct BvhClip {
  std::vector<BvhJoint> joints;  // parents before children (file order)
  int channel_count = 0;         // values per motion frame
  int frame_count = 0;
  double frame_time_s = 0.0;     // seconds per frame
  std::vector<double> motion;    // frame_count * channel_count values, row-major

  // Index of the joint with this name; -1 when absent.
  int Find(const std::string& name) const;
  double DurationSeconds() const { return frame_count * frame_time_s; }
  // Global positions (file units, file axes) and orientations of every joint at
  // `frame` (0-based; throws Error when out of range). `rotations` may be null.
  void ForwardKinematics(int frame, std::vector<Eigen::Vector3d>* positions,
                         std::vector<Eigen::Matrix3d>* rotations = nullptr) const;
};

// Parses BVH text; `source` names it in error messages ("<source>: line N: ...").
BvhClip ParseBvh(const std::string& text, const std::string& source);
// Reads and parses a file; throws Error naming the file on failure.
BvhClip LoadBvh(const std::filesystem::path& file);

}  // namespace panopose
