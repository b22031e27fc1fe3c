#include "engine/synth/body.h"

#include <algorithm>
#include <cmath>

#include "engine/core/angles.h"

namespace panopose::synth {

BodyShape MakeBodyShape(const PersonSpec& p) {
  const double h = p.height_m;
  BodyShape s;
  s.height_m = h;
  s.upper_arm = 0.172 * h * p.arm_ratio;
  s.forearm = 0.157 * h * p.arm_ratio;
  s.thigh = 0.245 * h * p.leg_ratio;
  s.shin = 0.246 * h * p.leg_ratio;
  s.ankle_height = 0.039 * h;
  s.shoulder_half = 0.105 * h * p.shoulder_ratio;
  s.hip_half = 0.053 * h * p.hip_ratio;
  // Shoulders at 0.818 h above the floor whatever the leg ratio, unless that
  // would make the trunk implausibly short.
  s.trunk = std::max(0.2 * h, 0.818 * h - (s.thigh + s.shin + s.ankle_height));
  s.foot = 0.152 * h;
  s.girth = p.girth;
  return s;
}

Eigen::Vector3d HeadSemiAxes(const BodyShape& s) {
  return Eigen::Vector3d(0.057, 0.046, 0.066) * s.height_m;
}

void PlaceFaceJoints(const BodyShape& shape, BodyPose* pose) {
  const Eigen::Vector3d semi = HeadSemiAxes(shape);
  const Eigen::Vector3d f = pose->head_forward;
  const Eigen::Vector3d u = pose->head_up;
  const Eigen::Vector3d l = u.cross(f);
  // Points on the ellipsoid surface at given local directions (unit sphere coords).
  const auto on_surface = [&](double df, double dl, double du) {
    Eigen::Vector3d d(df, dl, du);
    d.normalize();
    return Eigen::Vector3d(pose->head_centre + f * (semi.x() * d.x()) + l * (semi.y() * d.y()) +
                           u * (semi.z() * d.z()));
  };
  pose->joints[kNose] = on_surface(1.0, 0.0, -0.15);
  pose->joints[kREye] = on_surface(0.85, -0.36, 0.12);
  pose->joints[kLEye] = on_surface(0.85, 0.36, 0.12);
  pose->joints[kREar] = on_surface(-0.05, -1.0, 0.0);
  pose->joints[kLEar] = on_surface(-0.05, 1.0, 0.0);
}

double StrideLength(const BodyShape& s) { return 1.55 * (s.thigh + s.shin); }

BodyPose ProceduralPose(const BodyShape& s, const Eigen::Vector2d& xy, double heading,
                        double phase, double amplitude, double sway) {
  BodyPose pose;
  const Eigen::Vector3d f(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d l(-std::sin(heading), std::cos(heading), 0.0);
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  const double a = std::clamp(amplitude, 0.0, 1.5);

  // Legs: hip flexion (forward positive) and knee flexion, per side (0 = right).
  double hip_ang[2], knee_ang[2], drop[2];
  for (int side = 0; side < 2; ++side) {
    const double ph = phase + (side == 0 ? 0.0 : kPi);
    hip_ang[side] = a * DegToRad(24.0) * std::sin(ph) + DegToRad(2.0);
    // Knee flexes most in early swing (hip moving forward), a little at heel strike.
    // Peak flexion (~50 deg) while the hip swings forward, so the shin trails at
    // about 40 deg from vertical rather than kicking out backwards.
    const double swing = std::max(0.0, std::cos(ph - 0.4));
    knee_ang[side] = DegToRad(4.0) + a * (DegToRad(48.0) * swing * swing +
                                          DegToRad(8.0) * 0.5 * (1 + std::sin(ph)));
    const double shin_ang = hip_ang[side] - knee_ang[side];
    drop[side] = s.thigh * std::cos(hip_ang[side]) + s.shin * std::cos(shin_ang);
  }
  // The stance leg (the longer vertical reach) carries the pelvis.
  const double pelvis_z = s.ankle_height + std::max(drop[0], drop[1]);
  const double lateral = a * 0.015 * s.height_m * std::sin(phase);  // weight shift
  const Eigen::Vector3d pelvis = Eigen::Vector3d(xy.x(), xy.y(), pelvis_z) + l * lateral;
  pose.pelvis = pelvis;
  pose.body_forward = f;

  // Trunk: slight forward lean, a little counter-rotation of the shoulders.
  const double lean = DegToRad(3.0) * a + 0.3 * sway;
  const Eigen::Vector3d trunk_dir = (u * std::cos(lean) + f * std::sin(lean)).normalized();
  const Eigen::Vector3d neck = pelvis + trunk_dir * s.trunk;
  const double twist = -a * DegToRad(6.0) * std::sin(phase) + sway;
  const Eigen::Vector3d fs = f * std::cos(twist) + l * std::sin(twist);  // shoulder frame
  const Eigen::Vector3d ls = u.cross(fs);
  const double hip_twist = a * DegToRad(5.0) * std::sin(phase);
  const Eigen::Vector3d lh = u.cross(f * std::cos(hip_twist) + l * std::sin(hip_twist));

  pose.joints[kNeck] = neck;
  pose.joints[kRShoulder] = neck - ls * s.shoulder_half - u * (0.012 * s.height_m);
  pose.joints[kLShoulder] = neck + ls * s.shoulder_half - u * (0.012 * s.height_m);
  pose.joints[kRHip] = pelvis - lh * s.hip_half;
  pose.joints[kLHip] = pelvis + lh * s.hip_half;

  for (int side = 0; side < 2; ++side) {
    const int hip = side == 0 ? kRHip : kLHip;
    const int knee = side == 0 ? kRKnee : kLKnee;
    const int ankle = side == 0 ? kRAnkle : kLAnkle;
    const double sign = side == 0 ? -1.0 : 1.0;
    const Eigen::Vector3d out = l * (sign * 0.02);  // legs slightly apart at the feet
    const Eigen::Vector3d thigh_dir =
        (-u * std::cos(hip_ang[side]) + f * std::sin(hip_ang[side]) + out).normalized();
    const double shin_ang = hip_ang[side] - knee_ang[side];
    const Eigen::Vector3d shin_dir = (-u * std::cos(shin_ang) + f * std::sin(shin_ang)).normalized();
    pose.joints[knee] = pose.joints[hip] + thigh_dir * s.thigh;
    pose.joints[ankle] = pose.joints[knee] + shin_dir * s.shin;
    // Foot: flat in stance, toe lifted a little in swing.
    const double ph = phase + (side == 0 ? 0.0 : kPi);
    const double toe_lift = a * 0.35 * std::max(0.0, std::cos(ph - 0.4));
    const Eigen::Vector3d foot_dir = (f * std::cos(toe_lift) + u * std::sin(toe_lift)).normalized();
    pose.toe[side] = pose.joints[ankle] + foot_dir * (0.72 * s.foot) - u * (0.6 * s.ankle_height);
  }

  // Arms swing opposite to the legs.
  for (int side = 0; side < 2; ++side) {
    const int sh = side == 0 ? kRShoulder : kLShoulder;
    const int el = side == 0 ? kRElbow : kLElbow;
    const int wr = side == 0 ? kRWrist : kLWrist;
    const double sign = side == 0 ? -1.0 : 1.0;
    const double ph = phase + (side == 0 ? kPi : 0.0);
    const double swing = a * DegToRad(22.0) * std::sin(ph) + DegToRad(1.0) + 0.5 * sway * sign;
    const double elbow = DegToRad(12.0) + a * DegToRad(14.0) * (0.5 + 0.5 * std::sin(ph));
    const Eigen::Vector3d abduct = ls * (sign * 0.12);
    const Eigen::Vector3d upper_dir =
        (-u * std::cos(swing) + fs * std::sin(swing) + abduct).normalized();
    const Eigen::Vector3d fore_dir =
        (-u * std::cos(swing + elbow) + fs * std::sin(swing + elbow) + abduct * 0.5).normalized();
    pose.joints[el] = pose.joints[sh] + upper_dir * s.upper_arm;
    pose.joints[wr] = pose.joints[el] + fore_dir * s.forearm;
  }

  // Head: above the neck, nodding slightly with the gait.
  const double nod = a * DegToRad(2.0) * std::sin(2 * phase);
  pose.head_forward = (f * std::cos(nod) - u * std::sin(nod)).normalized();
  pose.head_up = (u * std::cos(nod) + f * std::sin(nod)).normalized();
  pose.head_centre = neck + trunk_dir * (0.105 * s.height_m) + f * (0.012 * s.height_m);
  PlaceFaceJoints(s, &pose);
  return pose;
}

}  // namespace panopose::synth
