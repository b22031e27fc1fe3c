// The `joint_fix` edits (EditKind::kJointFix) applied to 2D skeletons: the user moved
// joint `joint` of person `person` in camera `camera` at frame `frame` to `position`
// (source pixels). Such a joint is taken as observed with confidence 1 (the fit's
// input, engine/fit/fit_inputs.cc, and the Player's joints overlay both use this).
// A "delete joint" edit (a kJointFix with `missing`) removes that joint instead: the
// detector's joint is wrong or the joint is not visible, so the fit gets no
// observation of it. A later edit for the same joint overrides an earlier one.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/data/pose2d.h"
#include "engine/session/edit.h"

namespace panopose {

// Sets every joint of `pose` that a kJointFix edit of (person, camera, frame) names
// to the edit's position, confidence 1, or (a deleted joint) to absent, confidence 0,
// in list order. Returns how many edits matched.
int ApplyJointFixes(const std::vector<Edit>& edits, int person, const std::string& camera,
                    int frame, Pose2D* pose);

// Whether any kJointFix edit names (person, camera, frame).
bool HasJointFix(const std::vector<Edit>& edits, int person, const std::string& camera, int frame);

// The kJointFix edits of the list, in order.
std::vector<Edit> JointFixEdits(const std::vector<Edit>& edits);

// A joint_fix edit for joint `joint` of (person, camera, frame) at `position`, with the
// x coordinate wrapped into [0, image_width) when image_width > 0 (equirect seam).
Edit MakeJointFix(int person, const std::string& camera, int frame, int joint, double x, double y,
                  int image_width = 0);

// A "delete joint" edit: joint `joint` of (person, camera, frame) is wrong or missing.
Edit MakeJointDelete(int person, const std::string& camera, int frame, int joint);

// Which joints of (person, camera, frame) the edits move (`moved`) and delete
// (`deleted`), after overrides: a joint moved after it was deleted is moved, and the
// other way round.
void JointFixState(const std::vector<Edit>& edits, int person, const std::string& camera, int frame,
                   std::array<bool, kNumJoints>* moved, std::array<bool, kNumJoints>* deleted);

// ---- kPoseAttach: "this unassigned 2D skeleton is person P's" (a skeleton the
// detector found but that no tracked segment took, e.g. its joints fall outside the
// person's mask). The edit stores the skeleton's reference point, and is applied to
// whichever unassigned skeleton of (camera, frame) lies nearest it, within
// kPoseAttachTolerancePx, so it survives re-loading the detections. The fit's input
// (ObservationsFromTracks) then takes that skeleton as P's in that camera and frame
// (instead of the one of P's segment, if any), before P's joint fixes; the Player
// draws it in P's colour and lets its joints be moved like P's.
constexpr double kPoseAttachTolerancePx = 25.0;

// The neck when present, else the mean of the present joints (x unwrapped around
// the first present joint and wrapped into [0, image_width) when image_width > 0);
// nullopt when no joint is present.
std::optional<Eigen::Vector2d> PoseReferencePoint(const Pose2D& pose, int image_width = 0);

// The edit attaching `pose` (an unassigned skeleton of camera at frame) to `person`;
// nullopt when the pose has no joint.
std::optional<Edit> MakePoseAttach(int person, const std::string& camera, int frame, const Pose2D& pose,
                                   int image_width = 0);

// For each of `poses` (the unassigned skeletons of camera at frame), the person the
// kPoseAttach edits give it, or -1. Edits apply in list order: a later edit for the
// same skeleton wins, and a person attached to a second skeleton of the same camera
// and frame leaves the first (one skeleton per person per view).
std::vector<int> PoseAttachments(const std::vector<Edit>& edits, const std::string& camera, int frame,
                                 const std::vector<Pose2D>& poses, int image_width = 0);

}  // namespace panopose
