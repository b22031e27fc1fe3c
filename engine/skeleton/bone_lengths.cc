#include "engine/skeleton/bone_lengths.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>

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

// The variance of a standard normal with `trim` cut off each end (1 for no trim).
double TrimmedNormalVariance(double trim) {
  if (!(trim > 0)) return 1.0;
  // The upper cut point by bisection on the normal's tail, then the truncated
  // normal's variance 1 - 2 z phi(z) / (1 - 2 trim).
  double lo = 0, hi = 10;
  for (int i = 0; i < 100; ++i) {
    const double z = 0.5 * (lo + hi);
    (0.5 * std::erfc(z / std::sqrt(2.0)) > trim ? lo : hi) = z;
  }
  const double z = 0.5 * (lo + hi);
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
  return std::max(1e-6, 1 - 2 * z * pdf / (1 - 2 * trim));
}

// Two estimates of one quantity combined by inverse variance: the mean and its
// standard error.
std::pair<double, double> InverseVarianceMean(double m1, double se1, double m2, double se2) {
  const double w1 = 1 / (se1 * se1 + 1e-12), w2 = 1 / (se2 * se2 + 1e-12);
  return {(w1 * m1 + w2 * m2) / (w1 + w2), std::sqrt(1 / (w1 + w2))};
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

BoneLengths EstimateBoneLengthsDebiased(const std::vector<NaiveTriangulationResult>& frames,
                                        const BoneLengthOptions& options,
                                        const BonePopulationPrior* population,
                                        const BoneDataOverride* data) {
  std::vector<Pose3D> poses;
  poses.reserve(frames.size());
  for (const auto& f : frames) poses.push_back(f.pose);
  // The paper's estimate: spread statistics, counts and the trimmed mean.
  BoneLengths out = EstimateBoneLengths(poses, options);
  const int nf = static_cast<int>(frames.size());

  // Per joint and frame: sigma^2 pooled over the window (robustly clipped).
  std::vector<std::array<double, kNumJoints>> sigma2(frames.size());
  for (int j = 0; j < kNumJoints; ++j) {
    std::vector<double> s(frames.size(), -1.0);
    for (int f = 0; f < nf; ++f)
      if (frames[f].pose.valid[j] && frames[f].dof[j] > 0) s[f] = frames[f].rss[j] / frames[f].dof[j];
    for (int f = 0; f < nf; ++f) {
      sigma2[f][j] = -1;
      if (!frames[f].pose.valid[j]) continue;
      std::vector<double> win;
      for (int g = std::max(0, f - options.noise_window); g <= std::min(nf - 1, f + options.noise_window); ++g)
        if (s[g] >= 0) win.push_back(s[g]);
      if (win.empty()) continue;
      std::vector<double> sorted = win;
      std::sort(sorted.begin(), sorted.end());
      const double cap = 20.0 * std::max(sorted[sorted.size() / 2], 1e-12);
      double sum = 0;
      for (double v : win) sum += std::min(v, cap);
      sigma2[f][j] = sum / win.size();
    }
  }

  const auto generic = DefaultBoneLengths(options.default_height_m);
  const double trim_var = TrimmedNormalVariance(options.trim_fraction);
  // The de-biased distance between joints a and c over the frames (l0 its rough
  // size): false with fewer than min_samples frames.
  auto distance = [&](int a, int c, double l0, int salt, double* len, double* se) {
    struct Sample {
      double c, w, v;
    };
    std::vector<Sample> samples;
    for (int f = 0; f < nf; ++f) {
      const Pose3D& p = frames[f].pose;
      if (!p.valid[a] || !p.valid[c] || sigma2[f][a] < 0 || sigma2[f][c] < 0) continue;
      const double l2 = (p.joints[a] - p.joints[c]).squaredNorm();
      const double v = sigma2[f][a] * frames[f].noise_factor[a] + sigma2[f][c] * frames[f].noise_factor[c];
      if (!std::isfinite(l2) || !std::isfinite(v)) continue;
      const double var = 4 * l0 * l0 * v + 2 * v * v + 1e-12;
      samples.push_back({l2 - v, 1.0 / var, v});
    }
    if (static_cast<int>(samples.size()) < options.min_samples) return false;
    std::sort(samples.begin(), samples.end(), [](const Sample& x, const Sample& y) { return x.c < y.c; });
    const size_t n = samples.size();
    size_t cut = static_cast<size_t>(std::floor(n * options.trim_fraction));
    if (2 * cut >= n) cut = (n - 1) / 2;
    double sw = 0, swc = 0;
    for (size_t i = cut; i < n - cut; ++i) sw += samples[i].w, swc += samples[i].w * samples[i].c;
    double mean_l2 = swc / sw;
    // The count trim's own bias (trim_correction): c_i is right-skewed when v_i is
    // comparable to L^2 (|D + e|^2 with e ~ N(0, v_i / 3 I) is a scaled noncentral
    // chi-square), so cutting the same share off both ends biases L short (-1 % at a
    // noise sd of a third of L, -4 % at two thirds, more where e lies along the
    // depth). Simulate the same trimmed, weighted mean at the current estimate with
    // every sample's v_i (fixed seed, 16 draws each) and subtract the difference;
    // three fixed-point steps. Gross outliers are still cut by the trim.
    if (options.trim_correction) {
      const double observed = mean_l2;
      const double floor2 = 0.0625 * l0 * l0;
      std::mt19937 rng(1234567u + static_cast<unsigned>(salt));
      std::normal_distribution<double> n01(0.0, 1.0);
      constexpr int kDraws = 16;
      std::vector<Sample> sim(n * kDraws);
      std::vector<double> z(n * kDraws * 3);
      for (double& x : z) x = n01(rng);
      for (int iter = 0; iter < 3; ++iter) {
        const double L = std::sqrt(std::max(mean_l2, floor2));
        for (size_t i = 0; i < n; ++i)
          for (int k = 0; k < kDraws; ++k) {
            const size_t q = i * kDraws + k;
            const double s = std::sqrt(samples[i].v / 3.0);
            const double x = L + s * z[3 * q], y = s * z[3 * q + 1], w = s * z[3 * q + 2];
            sim[q] = {x * x + y * y + w * w - samples[i].v, samples[i].w, samples[i].v};
          }
        std::sort(sim.begin(), sim.end(), [](const Sample& x, const Sample& y) { return x.c < y.c; });
        const size_t ns = sim.size();
        const size_t scut = std::min(static_cast<size_t>(std::floor(ns * options.trim_fraction)), (ns - 1) / 2);
        double tw = 0, twc = 0;
        for (size_t i = scut; i < ns - scut; ++i) tw += sim[i].w, twc += sim[i].w * sim[i].c;
        const double simulated = twc / tw;
        mean_l2 = observed - (simulated - L * L);
      }
    }
    // Standard error of the weighted mean of c (1 / sum w), and of L by the delta method.
    double se_l2 = std::sqrt(1.0 / sw);
    // Overdispersion (dispersion_se, ours): when the kept samples scatter more about
    // their mean than their model variances allow (the pooled per-joint noise misses
    // self-occluded keypoints' larger noise, left/right swaps, ...), the standard
    // error grows by sqrt(phi), phi = sum w (c - mean)^2 / (kept - 1) over the
    // variance share a normal keeps after the trim (0.4377 for 10 % off each end).
    // Never below the model's standard error.
    if (options.dispersion_se && n - 2 * cut > 2) {
      const double m0 = swc / sw;
      double chi = 0;
      for (size_t i = cut; i < n - cut; ++i) chi += samples[i].w * (samples[i].c - m0) * (samples[i].c - m0);
      const double phi = chi / (n - 2 * cut - 1) / trim_var;
      if (phi > 1) se_l2 *= std::sqrt(phi);
    }
    const double floor_l = 0.25 * l0;
    const double l = std::sqrt(std::max(mean_l2, floor_l * floor_l));
    *len = l;
    *se = mean_l2 > floor_l * floor_l ? se_l2 / (2 * l) : l;  // no usable signal: huge se
    return true;
  };
  std::array<bool, kNumBones> have{};
  for (int b = 0; b < kNumBones; ++b) {
    BoneLengthStats& st = out.bones[b];
    const double l0 = st.estimated ? st.trimmed_mean_m : generic[b];
    have[b] = distance(kBones[b].parent, kBones[b].child, l0, b, &st.data_m, &st.data_se_m);
  }
  // Symmetric data (symmetric_data, ours): a left bone and its mirror are one length,
  // so each pair's data estimates are combined by inverse variance and both sides take
  // the result. People's left and right limbs typically differ by 1-2 %, under the
  // 3 % this estimate aims at. (Before the span, which ties the shoulders anyway: the
  // span is then counted once.)
  if (options.symmetric_data) {
    std::array<double, kNumBones> m{}, se{};
    for (int b = 0; b < kNumBones; ++b) {
      m[b] = out.bones[b].data_m, se[b] = out.bones[b].data_se_m;
      const int k = BoneOfJoint(kJointMirror[kBones[b].child]);
      if (k == b || !have[b] || !have[k]) continue;
      std::tie(m[b], se[b]) =
          InverseVarianceMean(out.bones[b].data_m, out.bones[b].data_se_m, out.bones[k].data_m, out.bones[k].data_se_m);
    }
    for (int b = 0; b < kNumBones; ++b) out.bones[b].data_m = m[b], out.bones[b].data_se_m = se[b];
  }
  // The shoulder span (shoulder_span, ours): the OpenPose / COCO neck keypoint is
  // the midpoint of the shoulders (its training labels are made so), or a little
  // above it, so each shoulder bone is sqrt(h^2 + d^2) with h half the
  // shoulder-to-shoulder distance and d the neck's distance from the shoulders'
  // midpoint. h is measured over the two shoulder keypoints alone: half of it has
  // about half the bone's noise and a quarter of its bias. d^2 is small, so its
  // noise barely reaches the bone (dL = d(d^2) / 2L): the trimmed mean over the
  // frames of |neck - midpoint|^2 less its noise, v_neck + (v_r + v_l) / 4, shrunk
  // towards 0 (below). Noise-free it is exact. The result is combined with each shoulder
  // bone's own estimate by inverse variance (the two share the shoulder keypoint's
  // noise, so the combined standard error is somewhat optimistic).
  if (options.shoulder_span) {
    const int br = BoneOfJoint(kRShoulder), bl = BoneOfJoint(kLShoulder);
    const double l0 = (have[br] ? out.bones[br].data_m : generic[br]) + (have[bl] ? out.bones[bl].data_m : generic[bl]);
    double span = 0, span_se = 0;
    std::vector<double> offset2;
    for (int f = 0; f < nf; ++f) {
      const Pose3D& p = frames[f].pose;
      bool ok = true;
      for (int j : {kNeck, kRShoulder, kLShoulder}) ok = ok && p.valid[j] && sigma2[f][j] >= 0;
      if (!ok) continue;
      const auto v = [&](int j) { return sigma2[f][j] * frames[f].noise_factor[j]; };
      const double q = (p.joints[kNeck] - 0.5 * (p.joints[kRShoulder] + p.joints[kLShoulder])).squaredNorm() -
                       v(kNeck) - 0.25 * (v(kRShoulder) + v(kLShoulder));
      if (std::isfinite(q)) offset2.push_back(q);
    }
    if (static_cast<int>(offset2.size()) >= options.min_samples &&
        distance(kRShoulder, kLShoulder, l0, kNumBones, &span, &span_se)) {
      // d^2 shrunk towards 0 (the labels' convention) unless it stands clear of its
      // own standard error: d^2 max(0, 1 - (2 se / d^2)^2), se from the kept samples'
      // scatter.
      std::vector<double>& q = offset2;
      std::sort(q.begin(), q.end());
      double d2 = TrimmedMean(q, options.trim_fraction);
      const size_t cut = std::min(static_cast<size_t>(std::floor(q.size() * options.trim_fraction)), (q.size() - 1) / 2);
      double ss = 0;
      for (size_t i = cut; i < q.size() - cut; ++i) ss += (q[i] - d2) * (q[i] - d2);
      const size_t kept = q.size() - 2 * cut;
      const double se2 = kept > 1 ? ss / (kept - 1) / trim_var / kept : 0;
      d2 = d2 > 0 ? d2 * std::max(0.0, 1 - 4 * se2 / (d2 * d2)) : 0;
      const double h = std::sqrt(0.25 * span * span + d2), h_se = 0.25 * span * span_se / h;
      for (int b : {br, bl}) {
        BoneLengthStats& st = out.bones[b];
        if (have[b]) {
          std::tie(st.data_m, st.data_se_m) = InverseVarianceMean(h, h_se, st.data_m, st.data_se_m);
        } else {
          st.data_m = h;
          st.data_se_m = h_se;
        }
        st.shoulder_span = true;
        have[b] = true;
      }
    }
  }
  if (data)
    for (int b = 0; b < kNumBones; ++b)
      if (data->use[b] && data->length_m[b] > 0 && data->se_m[b] > 0) {
        out.bones[b].data_m = data->length_m[b];
        out.bones[b].data_se_m = data->se_m[b];
        out.bones[b].data_override = true;
        have[b] = true;
      }

  // Person scale from the reliable bones.
  // Bones `data` sets do not count: the scale multiplies the generic proportions, and
  // the face's are what the generic lengths only guess (the bundle's face bones are
  // 15-40 % longer than generic on the presets, and as the reliable majority far away
  // they lengthened every body bone's prior).
  std::vector<double> ratios;
  const auto counts = [&](int b) { return have[b] && !out.bones[b].data_override; };
  for (int b = 0; b < kNumBones; ++b)
    if (counts(b) && out.bones[b].data_se_m < options.reliable_relative_se * out.bones[b].data_m)
      ratios.push_back(out.bones[b].data_m / generic[b]);
  if (ratios.empty())
    for (int b = 0; b < kNumBones; ++b)
      if (counts(b)) ratios.push_back(out.bones[b].data_m / generic[b]);
  double scale = 1.0;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    scale = ratios[ratios.size() / 2];
  }
  out.scale = scale;
  for (int b = 0; b < kNumBones; ++b) {
    BoneLengthStats& st = out.bones[b];
    const bool pool_body = options.population_body_relative_sd > 0;
    const double tau = std::min(IsFaceBone(b) ? options.population_relative_sd : options.population_body_relative_sd,
                                options.prior_relative_sd);
    const bool pooled = population && population->people > 0 && (IsFaceBone(b) || pool_body);
    const double prior = generic[b] * scale * (pooled ? population->ratio[b] : 1.0);
    const double prior_sd = pooled ? generic[b] * scale * std::hypot(tau, population->ratio_se[b])
                                   : options.prior_relative_sd * prior;
    if (!have[b]) {
      const int m = BoneOfJoint(kJointMirror[kBones[b].child]);
      st.length_m = have[m] ? out.bones[m].data_m : prior;
      st.prior_weight = have[m] ? 0.0 : 1.0;
      continue;
    }
    const double wd = 1.0 / (st.data_se_m * st.data_se_m + 1e-12), wp = 1.0 / (prior_sd * prior_sd);
    st.prior_weight = options.prior_relative_sd > 0 ? wp / (wd + wp) : 0.0;
    st.length_m = options.prior_relative_sd > 0 ? (wd * st.data_m + wp * prior) / (wd + wp) : st.data_m;
  }
  // With symmetric data a bone without data of its own is its mirror, prior and all
  // (above it took the mirror's raw data).
  if (options.symmetric_data)
    for (int b = 0; b < kNumBones; ++b) {
      const int m = BoneOfJoint(kJointMirror[kBones[b].child]);
      if (!have[b] && have[m]) {
        out.bones[b].length_m = out.bones[m].length_m;
        out.bones[b].prior_weight = out.bones[m].prior_weight;
      }
    }
  return out;
}

bool IsFaceBone(int bone) {
  const int c = kBones[bone].child;
  return c == kNose || c == kREye || c == kLEye || c == kREar || c == kLEar;
}

BonePopulationPrior EstimateBonePopulationPrior(const std::vector<const BoneLengths*>& others,
                                                const BoneLengthOptions& options) {
  const auto generic = DefaultBoneLengths(options.default_height_m);
  const double total = options.prior_relative_sd;
  BonePopulationPrior out;
  for (const BoneLengths* q : others)
    if (q) ++out.people;
  for (int b = 0; b < kNumBones; ++b) {
    const double tau = std::min(IsFaceBone(b) ? options.population_relative_sd : options.population_body_relative_sd,
                                total);
    const double generic_var = std::max(total * total - tau * tau, 1e-12);
    const int m = BoneOfJoint(kJointMirror[kBones[b].child]);
    double sw = 1.0 / generic_var, swr = sw;  // the generic proportions: r = 1
    for (const BoneLengths* q : others) {
      if (!q) continue;
      for (int k : {b, m}) {
        const BoneLengthStats& st = q->bones[k];
        if (!(st.data_m > 0) || !(st.data_se_m > 0) || !(q->scale > 0)) continue;
        const double g = q->scale * generic[k];
        const double r = st.data_m / g, se = st.data_se_m / g;
        const double w = 1.0 / (se * se + tau * tau);
        sw += w;
        swr += w * r;
        // An unpaired bone counts once, and so does a pair symmetric_data made one.
        // (The rigid-head bundle's symmetric template still counts as two: counting
        // it once measured worse, docs/fitting.md "Symmetric data".)
        if (m == b || (options.symmetric_data && !st.data_override)) break;
      }
    }
    out.ratio[b] = swr / sw;
    out.ratio_se[b] = std::sqrt(1.0 / sw);
  }
  return out;
}

}  // namespace panopose
