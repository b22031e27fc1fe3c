#include "engine/session/joint_fixes.h"

#include <cmath>

namespace panopose {

namespace {
bool Matches(const Edit& e, int person, const std::string& camera, int frame) {
  return e.kind == EditKind::kJointFix && e.person == person && e.camera == camera &&
         e.frame == frame && e.joint >= 0 && e.joint < kNumJoints;
}
}  // namespace

int ApplyJointFixes(const std::vector<Edit>& edits, int person, const std::string& camera,
                    int frame, Pose2D* pose) {
  int n = 0;
  for (const Edit& e : edits) {
    if (!Matches(e, person, camera, frame)) continue;
    pose->joints[e.joint] = e.missing ? Keypoint2D{} : Keypoint2D{e.position, 1.0};
    ++n;
  }
  return n;
}

bool HasJointFix(const std::vector<Edit>& edits, int person, const std::string& camera, int frame) {
  for (const Edit& e : edits)
    if (Matches(e, person, camera, frame)) return true;
  return false;
}

std::vector<Edit> JointFixEdits(const std::vector<Edit>& edits) {
  std::vector<Edit> out;
  for (const Edit& e : edits)
    if (e.kind == EditKind::kJointFix) out.push_back(e);
  return out;
}

Edit MakeJointFix(int person, const std::string& camera, int frame, int joint, double x, double y,
                  int image_width) {
  Edit e;
  e.kind = EditKind::kJointFix;
  e.person = person;
  e.camera = camera;
  e.frame = frame;
  e.joint = joint;
  if (image_width > 0) {
    x = std::fmod(x, double(image_width));
    if (x < 0) x += image_width;
  }
  e.position = Eigen::Vector2d(x, y);
  return e;
}

Edit MakeJointDelete(int person, const std::string& camera, int frame, int joint) {
  Edit e = MakeJointFix(person, camera, frame, joint, 0, 0, 0);
  e.missing = true;
  return e;
}

void JointFixState(const std::vector<Edit>& edits, int person, const std::string& camera, int frame,
                   std::array<bool, kNumJoints>* moved, std::array<bool, kNumJoints>* deleted) {
  moved->fill(false);
  deleted->fill(false);
  for (const Edit& e : edits) {
    if (!Matches(e, person, camera, frame)) continue;
    (*moved)[e.joint] = !e.missing;
    (*deleted)[e.joint] = e.missing;
  }
}

}  // namespace panopose
