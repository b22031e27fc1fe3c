// The `joint_fix` edits (EditKind::kJointFix) applied to 2D skeletons: the user moved
// joint `joint` of person `person` in camera `camera` at frame `frame` to `position`
// (source pixels). Such a joint is taken as observed with confidence 1 (the fit's
// input, engine/fit/fit_inputs.cc, and the Player's joints overlay both use this).
// A later edit for the same joint overrides an earlier one.
#pragma once

#include <string>
#include <vector>

#include "engine/data/pose2d.h"
#include "engine/session/edit.h"

namespace panopose {

// Sets every joint of `pose` that a kJointFix edit of (person, camera, frame) names
// to the edit's position, confidence 1, in list order. Returns how many edits matched.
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

}  // namespace panopose
