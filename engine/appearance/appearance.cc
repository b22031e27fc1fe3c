#include "engine/appearance/appearance.h"

#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/angles.h"
#include "engine/segment/segment_stats.h"

namespace panopose {
namespace {

double HistogramMedian(const int* hist, int bins, int total) {
  int acc = 0;
  const int half = (total + 1) / 2;
  for (int k = 0; k < bins; ++k) {
    acc += hist[k];
    if (acc >= half) return k;
  }
  return bins - 1;
}

struct Accum {
  std::array<int, 180> hue{};
  std::array<int, 256> sat{};
  int n = 0;
  void Add(int h, int s) {
    ++hue[h];
    ++sat[s];
    ++n;
  }
  void Merge(const Accum& o) {
    for (int k = 0; k < 180; ++k) hue[k] += o.hue[k];
    for (int k = 0; k < 256; ++k) sat[k] += o.sat[k];
    n += o.n;
  }
  void Write(float* hue_out, float* sat_out, unsigned char* valid) const {
    *valid = n > 0;
    *hue_out = n > 0 ? static_cast<float>(CircularHistogramMedianDeg(hue.data(), n)) : 0.f;
    *sat_out = n > 0 ? static_cast<float>(HistogramMedian(sat.data(), 256, n)) : 0.f;
  }
};

}  // namespace

double CircularHistogramMedianDeg(const int* hist180, int total) {
  if (total <= 0) return 0.0;
  double s = 0, c = 0;
  for (int k = 0; k < 180; ++k) {
    if (!hist180[k]) continue;
    const double a = DegToRad(2.0 * k);
    s += hist180[k] * std::sin(a);
    c += hist180[k] * std::cos(a);
  }
  const double mean_deg = std::hypot(s, c) > 1e-9 ? RadToDeg(std::atan2(s, c)) : 0.0;
  // Cut opposite the mean; walk the bins from the cut.
  const int cut = static_cast<int>(std::floor(WrapPositive(mean_deg + 180.0, 360.0) / 2.0));
  int acc = 0;
  const int half = (total + 1) / 2;
  for (int t = 1; t <= 180; ++t) {
    const int k = (cut + t) % 180;
    acc += hist180[k];
    if (acc >= half) return 2.0 * k;
  }
  return mean_deg;
}

Appearance ComputeAppearance(const cv::Mat3b& bgr, const cv::Mat1b& mask,
                             const AppearanceSettings& settings) {
  Appearance a;
  const int bins = settings.hist_bins, bands = settings.bands;
  a.eta.assign(bins, 0.f);
  a.delta.assign(bins, 0.f);
  a.band_hue.assign(bands, 0.f);
  a.band_sat.assign(bands, 0.f);
  a.band_valid.assign(bands, 0);
  const int rows = bgr.rows;
  a.row_hue.assign(rows, 0.f);
  a.row_sat.assign(rows, 0.f);
  a.row_valid.assign(rows, 0);
  if (bgr.empty()) return a;
  cv::Mat3b hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);  // H in [0, 180), S in [0, 255]
  std::vector<Accum> band_acc(bands);
  std::vector<double> eta(bins, 0.0), delta(bins, 0.0);
  const double bin_width = 180.0 / bins;
  for (int v = 0; v < rows; ++v) {
    Accum row_acc;
    const cv::Vec3b* p = hsv.ptr<cv::Vec3b>(v);
    const uchar* m = mask.ptr<uchar>(v);
    for (int u = 0; u < hsv.cols; ++u) {
      if (!m[u]) continue;
      const int h = std::min<int>(p[u][0], 179), s = p[u][1];
      row_acc.Add(h, s);
      // Linear split between the two nearest bin centres, circularly.
      const double pos = (h + 0.5) / bin_width - 0.5;
      const int k0 = static_cast<int>(std::floor(pos));
      const double f = pos - k0;
      const int b0 = (k0 % bins + bins) % bins, b1 = (b0 + 1) % bins;
      eta[b0] += 1 - f;
      eta[b1] += f;
      delta[b0] += (1 - f) * s / 255.0;
      delta[b1] += f * s / 255.0;
    }
    row_acc.Write(&a.row_hue[v], &a.row_sat[v], &a.row_valid[v]);
    band_acc[std::min(bands - 1, v * bands / rows)].Merge(row_acc);
    a.pixels += row_acc.n;
  }
  for (int e = 0; e < bands; ++e) band_acc[e].Write(&a.band_hue[e], &a.band_sat[e], &a.band_valid[e]);
  if (a.pixels > 0)
    for (int k = 0; k < bins; ++k) {
      a.eta[k] = static_cast<float>(eta[k] / a.pixels);
      a.delta[k] = static_cast<float>(delta[k] / a.pixels);
    }
  return a;
}

Appearance ComputeSegmentAppearance(const cv::Mat3b& image, const WrappedMask& mask,
                                    const AppearanceSettings& settings) {
  const NormalisedSegment n = NormaliseSegment(image, mask, settings.normalised_height);
  if (n.empty()) return ComputeAppearance(cv::Mat3b(), cv::Mat1b(), settings);
  return ComputeAppearance(n.bgr, n.mask, settings);
}

double ColGlo(const Appearance& i, const Appearance& j, const AppearanceSettings& s) {
  if (i.empty() || j.empty()) return 0.0;  // no colour (no video): no evidence
  double sum = 0;
  const size_t n = std::min(i.eta.size(), j.eta.size());
  for (size_t k = 0; k < n; ++k)
    sum += std::fabs(i.eta[k] - j.eta[k]) + std::fabs(i.delta[k] - j.delta[k]);
  return s.phi_glo * sum;
}

double ColRegCost(const std::vector<float>& hue_i, const std::vector<float>& sat_i,
                  const std::vector<unsigned char>& valid_i, const std::vector<float>& hue_j,
                  const std::vector<float>& sat_j, const std::vector<unsigned char>& valid_j) {
  const size_t n = std::min(hue_i.size(), hue_j.size());
  if (n == 0) return 1.0;
  double sum = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!valid_i[k] || !valid_j[k]) {
      sum += 1.0;
      continue;
    }
    sum += CircularDist(hue_i[k], hue_j[k], 360.0) / 180.0 +  // eq. 4
           std::fabs(sat_i[k] - sat_j[k]) / 255.0;
  }
  return sum / n;
}

double ColReg(const Appearance& i, const Appearance& j, const AppearanceSettings& s) {
  if (i.empty() || j.empty()) return 0.0;
  return s.phi_reg *
         ColRegCost(i.band_hue, i.band_sat, i.band_valid, j.band_hue, j.band_sat, j.band_valid);
}

double SimilarRowShare(const Appearance& i, const Appearance& j, const AppearanceSettings& s) {
  const size_t n = std::min(i.row_hue.size(), j.row_hue.size());
  if (n == 0) return 0.0;
  int similar = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!i.row_valid[k] || !j.row_valid[k]) continue;
    similar += CircularDist(i.row_hue[k], j.row_hue[k], 360.0) < s.lambda_hue_deg &&  // eq. 4
               std::fabs(i.row_sat[k] - j.row_sat[k]) < s.zeta_sat;
  }
  return static_cast<double>(similar) / n;
}

double ColLoc(const Appearance& i, const Appearance& j, const AppearanceSettings& s) {
  if (i.empty() || j.empty()) return 0.0;
  return s.phi_loc * (1.0 - SimilarRowShare(i, j, s));
}

ColourCost Col(const Appearance& i, const Appearance& j, const AppearanceSettings& s) {
  return {ColGlo(i, j, s), ColReg(i, j, s), ColLoc(i, j, s)};
}

}  // namespace panopose
