#include "engine/synth/detections.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/synth/rng.h"

namespace panopose::synth {
namespace {

// A standing person seen from the front, COCO-18, in units of body height from
// the top of the head (x right, y down).
constexpr double kTemplate[kNumJoints][2] = {
    {0, 0.06},      {0, 0.18},      {-0.11, 0.19}, {-0.14, 0.33}, {-0.15, 0.46}, {0.11, 0.19},
    {0.14, 0.33},   {0.15, 0.46},   {-0.06, 0.5},  {-0.07, 0.72}, {-0.07, 0.94}, {0.06, 0.5},
    {0.07, 0.72},   {0.07, 0.94},   {-0.025, 0.04}, {0.025, 0.04}, {-0.05, 0.05}, {0.05, 0.05}};

int Poisson(Rng& rng, double mean) {
  if (mean <= 0) return 0;
  const double limit = std::exp(-mean);
  double p = rng.Uniform();
  int k = 0;
  while (p > limit && k < 50) {
    p *= rng.Uniform();
    ++k;
  }
  return k;
}

// Circular column interval of a wrapped box: start and length.
void ColumnSpan(const GtPersonView& v, int w, int* start, int* len) {
  *start = v.x0;
  *len = v.x1 >= v.x0 ? v.x1 - v.x0 + 1 : (w - v.x0) + v.x1 + 1;
}

bool BoxesOverlap(const GtPersonView& a, const GtPersonView& b, int w) {
  if (a.y1 < b.y0 || b.y1 < a.y0) return false;
  int sa, la, sb, lb;
  ColumnSpan(a, w, &sa, &la);
  ColumnSpan(b, w, &sb, &lb);
  const int d = ((sb - sa) % w + w) % w;  // b's start relative to a's
  return d < la || d + lb > w;
}

double WrapColumn(double x, int w) {
  double r = std::fmod(x + 0.5, w);
  if (r < 0) r += w;
  return r - 0.5;
}

}  // namespace

NoiseModel NoisePreset(const std::string& name) {
  NoiseModel m;
  if (name == "clean") return m;
  if (name == "openpose-like") {
    m.pixel_sigma = 0.012;
    m.drop_visible = 0.03;
    m.keep_self = 0.6;
    m.keep_occluded = 0.12;
    m.swap = 0.03;
    m.miss = 0.03;
    m.miss_occluded = 0.5;
    m.false_positives = 0.05;
    m.boundary_px = 1.5;
    m.merge = 0.5;
    return m;
  }
  if (name == "hard") {
    m.pixel_sigma = 0.025;
    m.drop_visible = 0.1;
    m.keep_self = 0.5;
    m.keep_occluded = 0.3;
    m.swap = 0.08;
    m.miss = 0.1;
    m.miss_occluded = 0.75;
    m.false_positives = 0.25;
    m.boundary_px = 3.0;
    m.merge = 0.9;
    return m;
  }
  throw Error("unknown detector noise preset \"" + name + "\" (expected clean, openpose-like or hard)");
}

SimulatedDetections SimulateDetections(const NoiseModel& noise,
                                       const std::vector<GtPersonView>& views, const cv::Mat& ids,
                                       uint64_t seed, cv::Mat* scratch) {
  SimulatedDetections out;
  const int w = ids.cols, h = ids.rows;
  if (scratch->size() != ids.size() || scratch->type() != CV_8UC1)
    *scratch = cv::Mat::zeros(ids.size(), CV_8UC1);

  // ---- keypoints
  for (const GtPersonView& v : views) {
    if (v.pixels < noise.min_pixels) continue;
    Rng rng(HashKeys({seed, 1, static_cast<uint64_t>(v.id)}));
    int in_image = 0, visible = 0;
    for (const GtJoint2D& j : v.joints) {
      in_image += j.in_image;
      visible += j.v == 2;
    }
    if (visible == 0) continue;
    const bool occluded = visible * 3 < in_image;
    if (rng.Chance(noise.miss) || (occluded && rng.Chance(noise.miss_occluded))) continue;
    const double size = std::max(4.0, static_cast<double>(v.y1 - v.y0 + 1));
    const double sigma = noise.pixel_sigma * size;
    OpenPosePerson p;
    for (int k = 0; k < kNumJoints; ++k) {
      const GtJoint2D& j = v.joints[k];
      const double u = rng.Uniform(), n1 = rng.Normal(), n2 = rng.Normal(), c = rng.Uniform();
      double keep = 0, scale = 1, conf = 0;
      if (j.v == 2) keep = 1.0 - noise.drop_visible, scale = 1, conf = 0.6 + 0.35 * c;
      else if (j.v == 1) keep = noise.keep_self, scale = 2, conf = 0.2 + 0.35 * c;
      else if (j.in_image) keep = noise.keep_occluded, scale = 4, conf = 0.05 + 0.25 * c;
      if (!j.in_image || u >= keep) continue;
      const double px = WrapColumn(j.x + sigma * scale * n1, w);
      const double py = std::clamp(j.y + sigma * scale * n2, 0.0, h - 1.0);
      p.body[k] = {px, py, noise.pixel_sigma == 0 ? (j.v == 2 ? 0.9 : 0.5) : conf};
    }
    const double swap_p = v.joints[kNose].v == 2 ? noise.swap : 2 * noise.swap;
    if (rng.Chance(swap_p)) {
      const OpenPosePerson orig = p;
      for (int k = 0; k < kNumJoints; ++k) p.body[k] = orig.body[kJointMirror[k]];
    }
    out.people.push_back(p);
    out.people_gt.push_back(v.id);
  }
  Rng fp_rng(HashKeys({seed, 2}));
  const int n_fp = Poisson(fp_rng, noise.false_positives);
  for (int i = 0; i < n_fp; ++i) {
    OpenPosePerson p;
    const double height = fp_rng.Uniform(0.03, 0.12) * h;
    const double cx = fp_rng.Uniform(0, w), top = fp_rng.Uniform(0.35, 0.55) * h;
    for (int k = 0; k < kNumJoints; ++k) {
      if (!fp_rng.Chance(0.6)) continue;
      p.body[k] = {WrapColumn(cx + kTemplate[k][0] * height + fp_rng.Normal() * 0.03 * height, w),
                   std::clamp(top + kTemplate[k][1] * height + fp_rng.Normal() * 0.03 * height, 0.0,
                              h - 1.0),
                   fp_rng.Uniform(0.05, 0.35)};
    }
    out.people.push_back(p);
    out.people_gt.push_back(-1);
  }

  // ---- segments
  std::vector<int> segmented;
  for (const GtPersonView& v : views) {
    if (v.pixels < noise.min_pixels) continue;
    Rng rng(HashKeys({seed, 3, static_cast<uint64_t>(v.id)}));
    if (rng.Chance(noise.miss)) continue;
    segmented.push_back(v.id);
  }
  // Merge overlapping people (union-find over the segmented ones).
  std::vector<int> group(views.size());
  std::iota(group.begin(), group.end(), 0);
  const auto find = [&](int a) {
    while (group[a] != a) a = group[a] = group[group[a]];
    return a;
  };
  for (size_t a = 0; a < segmented.size(); ++a)
    for (size_t b = a + 1; b < segmented.size(); ++b) {
      const GtPersonView &va = views[segmented[a]], &vb = views[segmented[b]];
      if (!BoxesOverlap(va, vb, w)) continue;
      Rng rng(HashKeys({seed, 4, static_cast<uint64_t>(va.id), static_cast<uint64_t>(vb.id)}));
      if (rng.Chance(noise.merge)) group[find(segmented[b])] = find(segmented[a]);
    }
  for (int root : segmented) {
    if (find(root) != root) continue;
    SimulatedSegment seg;
    for (int id : segmented)
      if (find(id) == root) seg.gt_ids.push_back(id);
    // The union of the members' boxes as one unwrapped strip.
    int c0 = 0, c1 = -1, r0 = h, r1 = -1;
    {
      const GtPersonView& first = views[seg.gt_ids[0]];
      int s, l;
      ColumnSpan(first, w, &s, &l);
      c0 = s;
      c1 = s + l - 1;
      for (int id : seg.gt_ids) {
        const GtPersonView& v = views[id];
        ColumnSpan(v, w, &s, &l);
        // Place this span near c0 (shortest way round).
        int rel = ((s - c0) % w + w) % w;
        if (rel > w / 2) rel -= w;
        const int start = c0 + rel;
        c1 = std::max(c1, start + l - 1);
        c0 = std::min(c0, start);
        r0 = std::min(r0, v.y0);
        r1 = std::max(r1, v.y1);
      }
    }
    const int margin = static_cast<int>(std::ceil(3 * noise.boundary_px)) + 1;
    c0 -= margin;
    c1 += margin;
    if (c1 - c0 + 1 > w) {
      c0 = 0;
      c1 = w - 1;
    }
    r0 = std::max(0, r0 - margin);
    r1 = std::min(h - 1, r1 + margin);
    const int sw = c1 - c0 + 1, sh = r1 - r0 + 1;
    cv::Mat strip(sh, sw, CV_32FC1);
    for (int y = 0; y < sh; ++y) {
      const uint8_t* row = ids.ptr<uint8_t>(r0 + y);
      float* srow = strip.ptr<float>(y);
      for (int x = 0; x < sw; ++x) {
        const int id = row[((c0 + x) % w + w) % w];
        srow[x] = id > 0 && find(id - 1) == root ? 1.f : 0.f;
      }
    }
    if (noise.boundary_px > 0) {
      Rng rng(HashKeys({seed, 5, static_cast<uint64_t>(root)}));
      cv::GaussianBlur(strip, strip, cv::Size(0, 0), noise.boundary_px);
      const double cell = 4.0 * noise.boundary_px;
      cv::Mat grid(static_cast<int>(sh / cell) + 2, static_cast<int>(sw / cell) + 2, CV_32FC1);
      for (int y = 0; y < grid.rows; ++y)
        for (int x = 0; x < grid.cols; ++x) grid.at<float>(y, x) = static_cast<float>(rng.Uniform() - 0.5);
      cv::Mat field;
      cv::resize(grid, field, strip.size(), 0, 0, cv::INTER_CUBIC);
      strip += 0.5f * field;
    }
    // Threshold into the scratch image, noting occupied columns and rows.
    std::vector<uint8_t> columns(w, 0);
    int pixels = 0, y_first = -1, y_last = -1;
    for (int y = 0; y < sh; ++y) {
      const float* srow = strip.ptr<float>(y);
      uint8_t* drow = scratch->ptr<uint8_t>(r0 + y);
      bool any = false;
      for (int x = 0; x < sw; ++x) {
        if (srow[x] > 0.5f) {
          const int col = ((c0 + x) % w + w) % w;
          drow[col] = 1;
          columns[col] = 1;
          any = true;
          ++pixels;
        }
      }
      if (any) {
        if (y_first < 0) y_first = r0 + y;
        y_last = r0 + y;
      }
    }
    if (pixels > 0 && WrappedColumnsBox(columns, &seg.x0, &seg.x1)) {
      seg.y0 = y_first;
      seg.y1 = y_last;
      seg.rle = EncodeRle(*scratch, 1, y_first, y_last + 1, &columns);
      Rng rng(HashKeys({seed, 6, static_cast<uint64_t>(root)}));
      seg.score = noise.boundary_px == 0 ? 1.0 : rng.Uniform(0.6, 0.99);
      out.segments.push_back(std::move(seg));
    }
    for (int y = r0; y <= r1; ++y) {
      uint8_t* drow = scratch->ptr<uint8_t>(y);
      for (int x = 0; x < sw; ++x) drow[((c0 + x) % w + w) % w] = 0;
    }
  }
  return out;
}

}  // namespace panopose::synth
