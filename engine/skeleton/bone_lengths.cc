#include "engine/skeleton/bone_lengths.h"

#include <algorithm>
#include <cmath>

namespace panopose {
namespace {

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double pos = q * (sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t k = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - i) * (sorted[k] - sorted[i]);
}

// Person-local directions by child joint (parent is kJointParent[child]).
Eigen::Vector3d DirectionByChild(int child, bool t_pose) {
  Eigen::Vector3d d;
  switch (child) {
    case kNose: d = {0.25, 0, 1}; break;
    case kREye: d = {0.4, -0.7, 0.6}; break;
    case kLEye: d = {0.4, 0.7, 0.6}; break;
    case kREar: d = {-0.6, -0.8, 0}; break;
    case kLEar: d = {-0.6, 0.8, 0}; break;
    case kRShoulder: d = {0, -1, -0.1}; break;
    case kLShoulder: d = {0, 1, -0.1}; break;
    case kRElbow: case kRWrist: d = t_pose ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, -0.1, -1); break;
    case kLElbow: case kLWrist: d = t_pose ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0.1, -1); break;
    case kRHip: d = {0, -0.2, -1}; break;
    case kLHip: d = {0, 0.2, -1}; break;
    default: d = {0, 0, -1}; break;  // knees, ankles
  }
  return d.normalized();
}

}  // namespace

double TrimmedMean(std::vector<double> values, double trim_fraction) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  size_t cut = static_cast<size_t>(std::floor(n * trim_fraction));
  if (2 * cut >= n) cut = (n - 1) / 2;
  double sum = 0;
  for (size_t i = cut; i < n - cut; ++i) sum += values[i];
  return sum / static_cast<double>(n - 2 * cut);
}

std::array<double, kNumBones> BoneLengths::Lengths() const {
  std::array<double, kNumBones> l{};
  for (int b = 0; b < kNumBones; ++b) l[b] = bones[b].length_m;
  return l;
}

std::array<double, kNumBones> DefaultBoneLengths(double height_m) {
  std::array<double, kNumBones> l{};
  const double k = height_m / 1.75;
  for (int b = 0; b < kNumBones; ++b) {
    double len = 0.4;
    switch (kBones[b].child) {
      case kNose: len = 0.20; break;
      case kREye: case kLEye: len = 0.04; break;
      case kREar: case kLEar: len = 0.08; break;
      case kRShoulder: case kLShoulder: len = 0.19; break;
      case kRElbow: case kLElbow: len = 0.29; break;
      case kRWrist: case kLWrist: len = 0.26; break;
      case kRHip: case kLHip: len = 0.52; break;
      case kRKnee: case kLKnee: len = 0.43; break;
      case kRAnkle: case kLAnkle: len = 0.42; break;
      default: break;
    }
    l[b] = len * k;
  }
  return l;
}

Eigen::Vector3d RestDirection(int bone) { return DirectionByChild(kBones[bone].child, true); }
Eigen::Vector3d NeutralDirection(int bone) { return DirectionByChild(kBones[bone].child, false); }

BoneLengths EstimateBoneLengths(const std::vector<Pose3D>& frames,
                                const BoneLengthOptions& options) {
  std::array<std::vector<double>, kNumBones> samples;
  for (const Pose3D& p : frames)
    for (int b = 0; b < kNumBones; ++b) {
      const int a = kBones[b].parent, c = kBones[b].child;
      if (!p.valid[a] || !p.valid[c]) continue;
      const double len = (p.joints[a] - p.joints[c]).norm();
      if (std::isfinite(len) && len > 0) samples[b].push_back(len);
    }

  BoneLengths out;
  for (int b = 0; b < kNumBones; ++b) {
    BoneLengthStats& s = out.bones[b];
    std::vector<double> v = samples[b];
    s.count = static_cast<int>(v.size());
    if (s.count < options.min_samples) continue;
    std::sort(v.begin(), v.end());
    s.length_m = TrimmedMean(v, options.trim_fraction);
    s.iqr_m = Quantile(v, 0.75) - Quantile(v, 0.25);
    const size_t cut = static_cast<size_t>(std::floor(v.size() * options.trim_fraction));
    double ss = 0;
    int n = 0;
    for (size_t i = cut; i + cut < v.size(); ++i, ++n) ss += (v[i] - s.length_m) * (v[i] - s.length_m);
    s.std_m = n > 1 ? std::sqrt(ss / (n - 1)) : 0;
    s.estimated = true;
  }

  auto mirror_bone = [](int b) { return BoneOfJoint(kJointMirror[kBones[b].child]); };
  if (options.symmetric) {
    std::array<double, kNumBones> sym{};
    for (int b = 0; b < kNumBones; ++b) {
      const int m = mirror_bone(b);
      const auto &x = out.bones[b], &y = out.bones[m];
      sym[b] = x.length_m;
      if (m != b && x.estimated && y.estimated)
        sym[b] = (x.length_m * x.count + y.length_m * y.count) / (x.count + y.count);
    }
    for (int b = 0; b < kNumBones; ++b) out.bones[b].length_m = sym[b];
  }

  // Fallbacks: the mirror bone, else the generic length scaled to the person
  // (ratio of estimated to generic lengths over the bones that were estimated).
  const auto generic = DefaultBoneLengths(options.default_height_m);
  double ratio_sum = 0;
  int ratio_n = 0;
  for (int b = 0; b < kNumBones; ++b)
    if (out.bones[b].estimated) ratio_sum += out.bones[b].length_m / generic[b], ++ratio_n;
  const double scale = ratio_n > 0 ? ratio_sum / ratio_n : 1.0;
  for (int b = 0; b < kNumBones; ++b) {
    if (out.bones[b].estimated) continue;
    const int m = mirror_bone(b);
    out.bones[b].length_m = out.bones[m].estimated ? out.bones[m].length_m : generic[b] * scale;
  }
  for (auto& s : out.bones) s.trimmed_mean_m = s.length_m;
  return out;
}

}  // namespace panopose
