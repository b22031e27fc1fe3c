#include "engine/synth/bvh_motion.h"

#include <algorithm>
#include <limits>

#include "engine/core/error.h"

namespace panopose::synth {
namespace {

int Require(const BvhClip& clip, const char* name) {
  const int i = clip.Find(name);
  if (i < 0) throw Error(std::string("BVH: no joint \"") + name + "\" (expected the CMU 31-joint hierarchy)");
  return i;
}

}  // namespace

std::vector<BodyPose> CmuClipToPoses(const BvhClip& clip, double scale, const BodyShape& shape) {
  struct Map {
    int coco;
    const char* cmu;
  };
  const Map direct[] = {{kRShoulder, "RightShoulder"}, {kRElbow, "RightElbow"},
                        {kRWrist, "RightWrist"},       {kLShoulder, "LeftShoulder"},
                        {kLElbow, "LeftElbow"},        {kLWrist, "LeftWrist"},
                        {kRHip, "RightHip"},           {kRKnee, "RightKnee"},
                        {kRAnkle, "RightAnkle"},       {kLHip, "LeftHip"},
                        {kLKnee, "LeftKnee"},          {kLAnkle, "LeftAnkle"}};
  int idx[12];
  for (int k = 0; k < 12; ++k) idx[k] = Require(clip, direct[k].cmu);
  const int head = Require(clip, "Head");
  const int head_end = Require(clip, "Head_End");
  const int rtoe = Require(clip, "RightToe");
  const int ltoe = Require(clip, "LeftToe");
  const int rtoe_end = Require(clip, "RightToe_End");
  const int ltoe_end = Require(clip, "LeftToe_End");
  const int hips = Require(clip, "Hips");

  Eigen::Matrix3d axes;  // world_from_bvh (before scaling)
  axes << 1, 0, 0,  //
      0, 0, -1,     //
      0, 1, 0;
  const Eigen::Vector3d semi = HeadSemiAxes(shape);

  std::vector<BodyPose> poses(clip.frame_count);
  std::vector<Eigen::Vector3d> pos;
  std::vector<Eigen::Matrix3d> rot;
  double min_z = std::numeric_limits<double>::infinity();
  for (int f = 0; f < clip.frame_count; ++f) {
    clip.ForwardKinematics(f, &pos, &rot);
    const auto W = [&](int j) { return Eigen::Vector3d(axes * pos[j] * scale); };
    BodyPose& p = poses[f];
    for (int k = 0; k < 12; ++k) p.joints[direct[k].coco] = W(idx[k]);
    p.joints[kNeck] = 0.5 * (p.joints[kRShoulder] + p.joints[kLShoulder]);
    p.pelvis = 0.5 * (p.joints[kRHip] + p.joints[kLHip]);
    // Head frame from the Head joint's orientation: BVH +Z forward, +Y up.
    const Eigen::Matrix3d hr = axes * rot[head];
    Eigen::Vector3d fwd = hr * Eigen::Vector3d::UnitZ();
    Eigen::Vector3d up = (W(head_end) - W(head)).normalized();
    fwd = (fwd - up * up.dot(fwd)).normalized();
    p.head_forward = fwd;
    p.head_up = up;
    p.head_centre = W(head_end) - up * semi.z() + fwd * (0.1 * semi.x());
    PlaceFaceJoints(shape, &p);
    // Body forward: perpendicular to the hip line, horizontal.
    Eigen::Vector3d across = p.joints[kLHip] - p.joints[kRHip];
    across.z() = 0;
    Eigen::Vector3d bf = across.normalized().cross(Eigen::Vector3d::UnitZ());
    p.body_forward = bf;  // left x up = forward in a right-handed frame
    // Toe tip: the toe end site, lowered to the sole.
    p.toe[0] = W(rtoe_end);
    p.toe[1] = W(ltoe_end);
    (void)rtoe;
    (void)ltoe;
    (void)hips;
    min_z = std::min({min_z, p.toe[0].z(), p.toe[1].z(), W(rtoe).z(), W(ltoe).z()});
  }
  // Put the floor under the lowest toe (the sole is ~2 cm below the toe joint).
  const Eigen::Vector3d lift(0, 0, -min_z + 0.02);
  for (BodyPose& p : poses) p = TransformPose(p, Eigen::Matrix3d::Identity(), lift);
  return poses;
}

BodyPose TransformPose(const BodyPose& pose, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  BodyPose o = pose;
  for (auto& j : o.joints) j = r * j + t;
  o.pelvis = r * pose.pelvis + t;
  o.head_centre = r * pose.head_centre + t;
  o.head_forward = r * pose.head_forward;
  o.head_up = r * pose.head_up;
  o.body_forward = r * pose.body_forward;
  for (int s = 0; s < 2; ++s) o.toe[s] = r * pose.toe[s] + t;
  return o;
}

BodyPose InterpolatePose(const BodyPose& a, const BodyPose& b, double w) {
  BodyPose o = a;
  const auto L = [w](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return Eigen::Vector3d((1 - w) * x + w * y);
  };
  for (int j = 0; j < kNumJoints; ++j) o.joints[j] = L(a.joints[j], b.joints[j]);
  o.pelvis = L(a.pelvis, b.pelvis);
  o.head_centre = L(a.head_centre, b.head_centre);
  o.head_forward = L(a.head_forward, b.head_forward).normalized();
  o.head_up = L(a.head_up, b.head_up);
  o.head_up = (o.head_up - o.head_forward * o.head_forward.dot(o.head_up)).normalized();
  o.body_forward = L(a.body_forward, b.body_forward).normalized();
  for (int s = 0; s < 2; ++s) o.toe[s] = L(a.toe[s], b.toe[s]);
  return o;
}

}  // namespace panopose::synth
