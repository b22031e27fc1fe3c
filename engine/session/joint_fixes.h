// The `joint_fix` edits (EditKind::kJointFix) applied to 2D skeletons: the user moved
// joint `joint` of person `person` in camera `camera` at frame `frame` to `position`
// (source pixels). Such a joint is taken as observed with confidence 1 (the fit's
// input, engine/fit/fit_inputs.cc, and the Player's joints overlay both use this).
// A "delete joint" edit (a kJointFix with `missing`) removes that joint instead: the
// detector's joint is wrong or the joint is not visible, so the fit gets no
// observation of it. A later edit for the same joint overrides an earlier one.
#pragma once

#include <array>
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

}  // namespace panopose
