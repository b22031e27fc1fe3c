// Exports of fitted skeletons, one file per person: BVH (hierarchy from the fitted
// bone lengths), per-frame JSON and CSV of the 3D joints, and TRC (OpenSim /
// Pose2Sim markers). Writes are atomic (WriteFileAtomic). Formats: docs/fitting.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/fit/skeleton_fitter.h"

namespace panopose {

struct ExportOptions {
  double fps = 30.0;
  // BVH and TRC are written Y-up (most viewers' and OpenSim's convention):
  // (x, y, z)_file = (x_world, z_world, -y_world). JSON and CSV keep world axes (Z up).
  bool y_up = true;
  double bvh_units_per_metre = 100.0;  // BVH in centimetres
};

// BVH: ROOT Neck (position + ZXY rotation), then one JOINT per skeleton joint; the
// neck and nose, which have several child bones, get one zero-offset "<P>_to_<C>"
// joint per child bone so every bone keeps its own rotation. Rest pose: a T-pose
// (RestDirection) with the fitted lengths. Rotations are recovered from the joint
// positions (minimal rotation from the parent's frame, so twist stays continuous);
// frames before the person is first fitted repeat the first fitted pose.
std::string BvhText(const PersonFit& fit, const ExportOptions& options = {});
std::string JointsCsvText(const PersonFit& fit, const ExportOptions& options = {});
std::string JointsJsonText(const PersonFit& fit, const ExportOptions& options = {});
std::string TrcText(const PersonFit& fit, const std::string& file_name, const ExportOptions& options = {});

// Writes person_<id>.{bvh,csv,json,trc} into `dir` (created); returns the files.
std::vector<std::filesystem::path> ExportPerson(const PersonFit& fit, const std::filesystem::path& dir,
                                                const ExportOptions& options = {});

// The BVH joint name that carries skeleton joint `j`'s position ("Neck", "RWrist").
inline const char* BvhJointName(int j) { return JointName(j); }

}  // namespace panopose
