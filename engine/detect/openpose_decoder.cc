#include "engine/detect/openpose_decoder.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace panopose {

const std::array<OpenPoseLimb, kOpenPoseLimbs> kOpenPoseCocoLimbs = {{
    {1, 2, 12, 13},  {1, 5, 20, 21},   {2, 3, 14, 15},   {3, 4, 16, 17},   {5, 6, 22, 23},
    {6, 7, 24, 25},  {1, 8, 0, 1},     {8, 9, 2, 3},     {9, 10, 4, 5},    {1, 11, 6, 7},
    {11, 12, 8, 9},  {12, 13, 10, 11}, {1, 0, 28, 29},   {0, 14, 30, 31},  {14, 16, 34, 35},
    {0, 15, 32, 33}, {15, 17, 36, 37}, {2, 16, 18, 19},  {5, 17, 26, 27},
}};

std::vector<OpenPosePeak> FindHeatmapPeaks(const cv::Mat1f& h, double threshold) {
  std::vector<OpenPosePeak> peaks;
  const int rows = h.rows, cols = h.cols;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const float v = h(y, x);
      if (!(v > threshold)) continue;
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= rows || xx < 0 || xx >= cols) continue;
          const float n = h(yy, xx);
          // Plateaus: the first pixel in raster order wins.
          const bool before = dy < 0 || (dy == 0 && dx < 0);
          if (n > v || (before && n == v)) {
            is_max = false;
            break;
          }
        }
      }
      if (!is_max) continue;
      // Sub-pixel: a parabola through the logarithms of the 3 values along each axis
      // (exact for a Gaussian peak), on the raw values where one is not positive.
      auto offset = [](double l, double c, double r) {
        double a = l, b = c, d = r;
        if (l > 0 && c > 0 && r > 0) a = std::log(l), b = std::log(c), d = std::log(r);
        const double den = a - 2 * b + d;
        if (!(den < 0)) return 0.0;
        return std::clamp(0.5 * (a - d) / den, -0.5, 0.5);
      };
      const double ox = (x > 0 && x + 1 < cols) ? offset(h(y, x - 1), v, h(y, x + 1)) : 0.0;
      const double oy = (y > 0 && y + 1 < rows) ? offset(h(y - 1, x), v, h(y + 1, x)) : 0.0;
      peaks.push_back({Eigen::Vector2d(x + ox, y + oy), v});
    }
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const OpenPosePeak& a, const OpenPosePeak& b) { return a.score > b.score; });
  return peaks;
}

namespace {

struct Connection {
  int ia, ib;  // candidate indices within joints a and b
  double score;
};

struct Person {
  std::array<int, kNumJoints> idx;
  double score = 0;
  int count = 0;
  Person() { idx.fill(-1); }
};

}  // namespace

std::vector<Pose2D> DecodeOpenPose(const std::vector<cv::Mat1f>& heatmaps, const std::vector<cv::Mat1f>& pafs,
                                   const OpenPoseDecodeOptions& o) {
  if (heatmaps.size() != 18 && heatmaps.size() != 19)
    throw Error("OpenPose decoding: expected 18 or 19 heatmaps, got " + std::to_string(heatmaps.size()));
  if (pafs.size() != kOpenPosePafs)
    throw Error("OpenPose decoding: expected 38 PAF channels, got " + std::to_string(pafs.size()));
  const cv::Size size = heatmaps[0].size();
  for (const auto& m : heatmaps)
    if (m.size() != size) throw Error("OpenPose decoding: heatmaps differ in size");
  for (const auto& m : pafs)
    if (m.size() != size) throw Error("OpenPose decoding: PAF and heatmap sizes differ");
  if (o.paf_samples < 2) throw Error("OpenPose decoding: paf_samples must be at least 2");

  std::array<std::vector<OpenPosePeak>, kNumJoints> cand;
  for (int j = 0; j < kNumJoints; ++j) cand[j] = FindHeatmapPeaks(heatmaps[j], o.peak_threshold);
  const double height = o.prior_height > 0 ? o.prior_height : size.height;

  std::vector<Person> people;
  for (int k = 0; k < kOpenPoseLimbs; ++k) {
    const OpenPoseLimb& limb = kOpenPoseCocoLimbs[k];
    const auto& ca = cand[limb.a];
    const auto& cb = cand[limb.b];
    if (ca.empty() || cb.empty()) continue;
    const cv::Mat1f& px = pafs[limb.paf_x];
    const cv::Mat1f& py = pafs[limb.paf_y];
    std::vector<Connection> all;
    for (int i = 0; i < static_cast<int>(ca.size()); ++i) {
      for (int j = 0; j < static_cast<int>(cb.size()); ++j) {
        const Eigen::Vector2d d = cb[j].px - ca[i].px;
        const double norm = d.norm();
        if (norm < 1e-9) continue;
        const Eigen::Vector2d u = d / norm;
        double sum = 0;
        int above = 0;
        for (int s = 0; s < o.paf_samples; ++s) {
          const Eigen::Vector2d p = ca[i].px + d * (static_cast<double>(s) / (o.paf_samples - 1));
          const int x = std::clamp(static_cast<int>(std::lround(p.x())), 0, size.width - 1);
          const int y = std::clamp(static_cast<int>(std::lround(p.y())), 0, size.height - 1);
          const double dot = px(y, x) * u.x() + py(y, x) * u.y();
          sum += dot;
          above += dot > o.paf_threshold;
        }
        const double score = sum / o.paf_samples + std::min(0.5 * height / norm - 1.0, 0.0);
        if (above >= o.min_sample_fraction * o.paf_samples && score > 0) all.push_back({i, j, score});
      }
    }
    std::stable_sort(all.begin(), all.end(), [](const Connection& a, const Connection& b) { return a.score > b.score; });
    std::vector<bool> used_a(ca.size(), false), used_b(cb.size(), false);
    const size_t max_conn = std::min(ca.size(), cb.size());
    size_t taken = 0;
    for (const Connection& c : all) {
      if (taken >= max_conn) break;
      if (used_a[c.ia] || used_b[c.ib]) continue;
      used_a[c.ia] = used_b[c.ib] = true;
      ++taken;
      // Assemble.
      int found[2] = {-1, -1};
      int nfound = 0;
      for (int p = 0; p < static_cast<int>(people.size()) && nfound < 2; ++p)
        if (people[p].idx[limb.a] == c.ia || people[p].idx[limb.b] == c.ib) found[nfound++] = p;
      if (nfound == 1) {
        Person& p = people[found[0]];
        if (p.idx[limb.b] != c.ib) {
          if (p.idx[limb.b] < 0) ++p.count;
          else p.score -= cb[p.idx[limb.b]].score;
          p.idx[limb.b] = c.ib;
          p.score += cb[c.ib].score + c.score;
        }
      } else if (nfound == 2) {
        Person& p1 = people[found[0]];
        Person& p2 = people[found[1]];
        bool overlap = false;
        for (int j = 0; j < kNumJoints; ++j) overlap = overlap || (p1.idx[j] >= 0 && p2.idx[j] >= 0);
        if (!overlap) {
          for (int j = 0; j < kNumJoints; ++j)
            if (p2.idx[j] >= 0) p1.idx[j] = p2.idx[j];
          p1.count += p2.count;
          p1.score += p2.score + c.score;
          people.erase(people.begin() + found[1]);
        } else if (p1.idx[limb.b] < 0) {
          p1.idx[limb.b] = c.ib;
          ++p1.count;
          p1.score += cb[c.ib].score + c.score;
        }
      } else if (k < 17) {  // the two shoulder-ear limbs only complete people
        Person p;
        p.idx[limb.a] = c.ia;
        p.idx[limb.b] = c.ib;
        p.count = 2;
        p.score = ca[c.ia].score + cb[c.ib].score + c.score;
        people.push_back(p);
      }
    }
  }

  std::vector<Pose2D> out;
  for (const Person& p : people) {
    if (p.count < o.min_joints || p.score / p.count < o.min_mean_score) continue;
    Pose2D pose;
    for (int j = 0; j < kNumJoints; ++j) {
      if (p.idx[j] < 0) continue;
      pose.joints[j].px = cand[j][p.idx[j]].px;
      pose.joints[j].confidence = std::clamp(cand[j][p.idx[j]].score, 1e-3, 1.0);
    }
    pose.score = p.score / p.count;
    out.push_back(pose);
  }
  return out;
}

void RenderOpenPoseMaps(const std::vector<Pose2D>& people, cv::Size size, double sigma, double limb_half_width,
                        std::vector<cv::Mat1f>* heatmaps, std::vector<cv::Mat1f>* pafs) {
  heatmaps->assign(kOpenPoseHeatmaps, cv::Mat1f());
  for (auto& m : *heatmaps) m = cv::Mat1f(size, 0.0f);
  pafs->assign(kOpenPosePafs, cv::Mat1f());
  for (auto& m : *pafs) m = cv::Mat1f(size, 0.0f);
  for (const Pose2D& person : people)
    for (int j = 0; j < kNumJoints; ++j) {
      if (!person.joints[j].present()) continue;
      const Eigen::Vector2d c = person.joints[j].px;
      cv::Mat1f& h = (*heatmaps)[j];
      for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x) {
          const double d2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
          h(y, x) = std::max(h(y, x), static_cast<float>(std::exp(-d2 / (2 * sigma * sigma))));
        }
    }
  cv::Mat1f& bg = (*heatmaps)[18];
  bg.setTo(1.0f);
  for (int j = 0; j < kNumJoints; ++j) bg = cv::min(bg, 1.0f - (*heatmaps)[j]);
  cv::Mat1i count(size);
  for (const OpenPoseLimb& limb : kOpenPoseCocoLimbs) {
    count.setTo(0);
    cv::Mat1f& mx = (*pafs)[limb.paf_x];
    cv::Mat1f& my = (*pafs)[limb.paf_y];
    for (const Pose2D& person : people) {
      if (!person.joints[limb.a].present() || !person.joints[limb.b].present()) continue;
      const Eigen::Vector2d a = person.joints[limb.a].px, b = person.joints[limb.b].px;
      const double len = (b - a).norm();
      if (len < 1e-9) continue;
      const Eigen::Vector2d u = (b - a) / len;
      for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x) {
          const Eigen::Vector2d v = Eigen::Vector2d(x, y) - a;
          const double along = v.dot(u);
          const double across = std::abs(v.x() * u.y() - v.y() * u.x());
          if (along < 0 || along > len || across > limb_half_width) continue;
          mx(y, x) += static_cast<float>(u.x());
          my(y, x) += static_cast<float>(u.y());
          ++count(y, x);
        }
    }
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        if (count(y, x) > 1) mx(y, x) /= count(y, x), my(y, x) /= count(y, x);
  }
}

}  // namespace panopose
