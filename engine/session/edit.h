// User corrections as data (ARCHITECTURE.md, "Corrections"). Tracking and fitting
// take the edit list as hard constraints; undo/redo replays the list.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/json_file.h"

namespace panopose {

enum class EditKind {
  kSeed,      // segment `segment` of `camera` at `frame` is person `person`
  kReassign,  // from `frame` on, the track through that segment is `person`
  kSwap,      // `person` and `other_person` exchange identities from `frame` on
  kSplit,     // `person`'s track splits at `frame`; the later part becomes `other_person`
  kMerge,     // `other_person` is `person` (from `frame` on)
  kOccluded,  // `person` is absent over [frame, frame_end] (in `camera`, or all if empty)
  kJointFix,  // joint `joint` of `person` in `camera` at `frame` is at `position` (pixels),
              // or, with `missing`, is wrong / not visible: no observation at all
  kPoseAttach,  // the unassigned 2D skeleton of `camera` at `frame` whose reference
                // point (engine/session/joint_fixes.h) is at `position` is `person`'s
};
const char* ToString(EditKind kind);

struct Edit {
  EditKind kind = EditKind::kSeed;
  int frame = 0;
  int frame_end = -1;
  std::string camera;  // empty: every camera
  int segment = -1;
  int person = -1;
  int other_person = -1;
  int joint = -1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  // kJointFix only: the joint is deleted (the detector's joint is wrong or the joint is
  // not visible) instead of moved; `position` is unused. JSON "missing": true, written
  // only when set, so files without it load as before.
  bool missing = false;

  bool operator==(const Edit& o) const;
};

Json EditToJson(const Edit& e);
// Validates the members each kind needs; errors name the JSON path.
Edit EditFromJson(const JsonCursor& node);

// The earliest frame any edit in the list affects (INT_MAX when empty): tracking
// re-propagates from here.
int EarliestAffectedFrame(const std::vector<Edit>& edits);

}  // namespace panopose
