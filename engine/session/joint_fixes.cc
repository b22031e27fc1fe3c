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

std::optional<Eigen::Vector2d> PoseReferencePoint(const Pose2D& pose, int image_width) {
  const double w = image_width;
  auto wrap = [&](double x) {
    if (w <= 0) return x;
    x = std::fmod(x, w);
    return x < 0 ? x + w : x;
  };
  if (pose.joints[kNeck].present()) return Eigen::Vector2d(wrap(pose.joints[kNeck].px.x()), pose.joints[kNeck].px.y());
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double ref = 0;
  int n = 0;
  for (const Keypoint2D& k : pose.joints) {
    if (!k.present()) continue;
    double x = k.px.x();
    if (n == 0) ref = x;
    if (w > 0) x = ref + std::remainder(x - ref, w);
    sum += Eigen::Vector2d(x, k.px.y());
    ++n;
  }
  if (n == 0) return std::nullopt;
  sum /= n;
  return Eigen::Vector2d(wrap(sum.x()), sum.y());
}

std::optional<Edit> MakePoseAttach(int person, const std::string& camera, int frame, const Pose2D& pose,
                                   int image_width) {
  const auto ref = PoseReferencePoint(pose, image_width);
  if (!ref) return std::nullopt;
  Edit e;
  e.kind = EditKind::kPoseAttach;
  e.person = person;
  e.camera = camera;
  e.frame = frame;
  e.position = *ref;
  return e;
}

std::vector<int> PoseAttachments(const std::vector<Edit>& edits, const std::string& camera, int frame,
                                 const std::vector<Pose2D>& poses, int image_width) {
  std::vector<int> person(poses.size(), -1);
  std::vector<std::optional<Eigen::Vector2d>> refs(poses.size());
  bool any = false;
  for (const Edit& e : edits) {
    if (e.kind != EditKind::kPoseAttach || e.camera != camera || e.frame != frame || e.person < 0) continue;
    if (!any) {
      for (size_t i = 0; i < poses.size(); ++i) refs[i] = PoseReferencePoint(poses[i], image_width);
      any = true;
    }
    int best = -1;
    double best_d = kPoseAttachTolerancePx;
    for (size_t i = 0; i < poses.size(); ++i) {
      if (!refs[i]) continue;
      Eigen::Vector2d d = *refs[i] - e.position;
      if (image_width > 0) d.x() = std::remainder(d.x(), double(image_width));
      if (d.norm() <= best_d) best_d = d.norm(), best = static_cast<int>(i);
    }
    if (best < 0) continue;  // that skeleton is gone (detections changed)
    for (int& p : person)
      if (p == e.person) p = -1;
    person[best] = e.person;
  }
  return person;
}

}  // namespace panopose
