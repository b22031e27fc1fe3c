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

double StrideLength(const BodyShape& s, double amplitude) {
  // The stance foot stays put while the hip swings from +A to -A: one step is
  // 2 L sin A, a stride two steps.
  const double a = std::clamp(amplitude, 0.0, 1.5);
  return std::max(0.2, 4.0 * (s.thigh + s.shin) * std::sin(DegToRad(kHipSwingDeg) * a));
}

BodyPose ProceduralPose(const BodyShape& s, const Eigen::Vector2d& xy, double heading,
                        double phase, double amplitude, double sway) {
  BodyPose pose;
  const Eigen::Vector3d f(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d l(-std::sin(heading), std::cos(heading), 0.0);
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  const double a = std::clamp(amplitude, 0.0, 1.5);

  // Legs, per side (0 = right): the ankle's forward offset from the hip is
  // prescribed and the hip angle solved from it. Stance (ph in (pi/2, 3pi/2)): the
  // offset falls linearly from +D to -D while the pelvis advances 2D at constant
  // speed, so the planted foot does not slide. Swing: it returns as D sin(ph),
  // the knee flexing up to ~49 deg. D = L sin(A amplitude).
  const double leg = s.thigh + s.shin;
  const double reach = leg * std::sin(DegToRad(kHipSwingDeg) * a);
  double hip_ang[2], knee_ang[2], drop[2];
  for (int side = 0; side < 2; ++side) {
    const double phw = WrapRad(phase + (side == 0 ? 0.0 : kPi));
    double offset, swing = 0.0;
    if (std::fabs(phw) < kPi / 2) {
      offset = reach * std::sin(phw);
      const double u = (phw + kPi / 2) / kPi;  // 0..1 through swing
      swing = std::pow(std::sin(kPi * std::pow(u, 1.6)), 2.0);
    } else {
      const double t = WrapPositive(phw - kPi / 2, kTwoPi) / kPi;  // 0..1 through stance
      offset = reach * (1.0 - 2.0 * t);
    }
    const double k = DegToRad(4.0) + a * DegToRad(45.0) * swing;
    // Solve thigh sin(h) + shin sin(h - k) = offset (fixed point, converges fast).
    double h = std::asin(std::clamp(offset / leg, -0.95, 0.95));
    for (int it = 0; it < 4; ++it)
      h = std::asin(std::clamp((offset + s.shin * (std::sin(h) - std::sin(h - k))) / leg, -0.95, 0.95));
    hip_ang[side] = h;
    knee_ang[side] = k;
    drop[side] = s.thigh * std::cos(h) + s.shin * std::cos(h - k);
  }
  // The stance leg (the longer vertical reach) carries the pelvis.
  const double pelvis_z = s.ankle_height + std::max(drop[0], drop[1]);
  const double lateral = a * 0.015 * s.height_m * std::sin(phase);  // weight shift
  const Eigen::Vector3d pelvis(xy.x(), xy.y(), pelvis_z);
  pose.pelvis = pelvis;
  pose.body_forward = f;

  // Trunk: slight forward lean, a little counter-rotation of the shoulders.
  const double lean = DegToRad(3.0) * a + 0.3 * sway;
  const Eigen::Vector3d trunk_dir = (u * std::cos(lean) + f * std::sin(lean)).normalized();
  const Eigen::Vector3d neck = pelvis + trunk_dir * s.trunk + l * lateral;  // weight shift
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
    const double phw = WrapRad(ph);
    const double toe_lift =
        std::fabs(phw) < kPi / 2 ? a * 0.35 * std::sin(kPi * (phw + kPi / 2) / kPi) : 0.0;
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
