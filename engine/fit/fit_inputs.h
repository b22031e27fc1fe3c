// The fitter's input from a project: per person, per frame, per rig camera an
// optional 2D skeleton. Until the tracker supplies the association, people are
// associated with ground truth when the project has it (each detected skeleton goes
// to the ground-truth person whose 2D joints in that camera are nearest, see
// `GroundTruthAssociation`), else by OpenPose's "person_id" when it is >= 0, else by
// their index in each frame's file.
#pragma once

#include <vector>

#include "engine/fit/skeleton_fitter.h"
#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/tracker.h"

namespace panopose {

// OpenPose "pose_keypoints_2d" (x, y, c triples) of COCO-18 (54 values) or
// BODY_25 (75 values, mapped to COCO-18; MidHip and the feet are dropped).
// Throws Error for other sizes.
Pose2D PoseFromOpenPoseKeypoints(const std::vector<double>& keypoints);

// Ground truth as `panopose synth` writes it (<ground_truth>/joints3d.json and
// <ground_truth>/<camera>/joints2d.json).
struct GroundTruth {
  std::vector<std::vector<Pose3D>> joints3d;  // [person][frame]
  // [camera][frame][person]: GT 2D joints (confidence 1 visible, 0.5 self-occluded,
  // absent otherwise); empty for cameras without a file.
  std::vector<std::vector<std::vector<Pose2D>>> joints2d;
  std::array<double, kNumBones> BoneLengths(int person) const;  // mean over frames
};
// Loads what exists; `people`/frames sized from the files. Errors name the file.
GroundTruth LoadGroundTruth(const Project& project);

struct GroundTruthAssociationOptions {
  // A detection is given to the nearest GT person when the median distance over
  // joints present in both is below max(min_px, fraction * GT skeleton height).
  double min_px = 15.0;
  double fraction = 0.35;
};

struct LoadedObservations {
  std::vector<PersonObservations> people;  // sorted by person id
  int frame_count = 0;
  int files = 0;  // OpenPose files read
};

// Reads every `openpose_json` detection source of the project (a directory of
// <name>_<frame>_keypoints.json files). A source frame maps to project frame
// source - time_offset_frames of that camera's video. Errors name the file.
// With `gt` (2D per camera), detections are associated with it; camera entries of
// every rig camera (evaluation ones too) are filled.
LoadedObservations LoadProjectObservations(const Project& project, const GroundTruth* gt = nullptr,
                                           const GroundTruthAssociationOptions& assoc = {});

// Gives every unassigned 2D skeleton of `detections` to the segment whose mask holds
// most of its joints (present with confidence >= min_confidence; at least 3 and more
// than half of them), one skeleton per segment, best first. The skeletons and
// segments still unpaired then get a second round that counts joints within 2 px of
// masks under 64 px tall (docs/fitting.md "Inputs and association").
// Returns the number of skeletons attached. Segments built from skeletons already
// carry theirs.
int AttachPosesToSegments(CameraDetections* detections, double min_confidence = 0.1);

// The fitter's input from the tracker's association (the pipeline of `panopose run`):
// person = track id; in each frame and tracked camera, the 2D skeleton of the
// segment the track holds (none when the segment has no skeleton). Camera entries
// are indexed like `rig.cameras` (only the two tracked cameras are filled).
// People are sorted by id; `frame_count` frames each.
// With `edits`, every joint_fix edit (engine/session/joint_fixes.h) replaces that
// joint of (track id, camera, frame) with the fixed position at confidence 1 (adding
// the camera entry, or the person, when the tracker gave none).
LoadedObservations ObservationsFromTracks(const Rig& rig, const ProjectSegments& segments, const TrackResult& tracks,
                                          const std::vector<Edit>* edits = nullptr);

}  // namespace panopose
