#include "engine/detect/background_proposer.h"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"

namespace panopose {
namespace {

int Find(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

}  // namespace

std::vector<WrappedMask> WrappedComponents(const cv::Mat1b& mask) {
  cv::Mat1i labels;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const int w = mask.cols;
  for (int y = 0; y < mask.rows; ++y) {
    const int a = labels(y, w - 1);
    if (!a) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int yy = y + dy;
      if (yy < 0 || yy >= mask.rows) continue;
      const int b = labels(yy, 0);
      if (b) parent[Find(parent, a)] = Find(parent, b);
    }
  }
  std::vector<int> root_index(n, -1);
  std::vector<cv::Mat1b> fulls;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = labels(y, x);
      if (!l) continue;
      const int r = Find(parent, l);
      if (root_index[r] < 0) {
        root_index[r] = static_cast<int>(fulls.size());
        fulls.emplace_back(mask.rows, mask.cols, uchar(0));
      }
      fulls[root_index[r]](y, x) = 255;
    }
  std::vector<WrappedMask> out;
  for (const auto& f : fulls) out.push_back(WrappedMask::FromFullImage(f, true));
  return out;
}

BackgroundProposer::BackgroundProposer(const std::vector<cv::Mat>& samples,
                                       const BackgroundProposerOptions& options)
    : options_(options) {
  if (samples.size() < 3) throw Error("background model: needs at least 3 sample frames");
  std::vector<cv::Mat> small;
  for (const auto& f : samples) small.push_back(Prepare(f));
  const int n = static_cast<int>(small.size());
  background_.create(small[0].rows, small[0].cols, CV_8UC3);
  std::vector<uchar> v(n);
  for (int y = 0; y < background_.rows; ++y)
    for (int x = 0; x < background_.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < n; ++i) v[i] = small[i].at<cv::Vec3b>(y, x)[c];
        std::nth_element(v.begin(), v.begin() + n / 2, v.end());
        background_.at<cv::Vec3b>(y, x)[c] = v[n / 2];
      }
}

cv::Mat BackgroundProposer::Prepare(const cv::Mat& frame) const {
  cv::Mat small = frame;
  if (frame.cols > options_.work_width) {
    const int h = std::max(1, frame.rows * options_.work_width / frame.cols);
    cv::resize(frame, small, cv::Size(options_.work_width, h), 0, 0, cv::INTER_AREA);
  }
  cv::GaussianBlur(small, small, cv::Size(3, 3), 0);
  return small;
}

std::vector<AngularBox> BackgroundProposer::Process(const cv::Mat& frame) {
  const cv::Mat small = Prepare(frame);
  if (small.size() != background_.size()) throw Error("background model: frame size differs from the samples");
  cv::Mat diff;
  cv::absdiff(small, background_, diff);
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::Mat maxd = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  cv::Mat1b m = maxd > options_.threshold;
  if (options_.open_px > 0)
    cv::morphologyEx(m, m, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * options_.open_px + 1, 2 * options_.open_px + 1)));
  if (options_.close_px > 0)
    cv::morphologyEx(m, m, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * options_.close_px + 1, 2 * options_.close_px + 1)));
  foreground_ = m;
  std::vector<AngularBox> out;
  const EquirectCamera cam(small.cols, small.rows);
  const double min_area = options_.min_area_fraction * small.cols * small.rows;
  for (const WrappedMask& c : WrappedComponents(m)) {
    if (c.Area() < min_area) continue;
    PixelBox b{static_cast<double>(c.x0), static_cast<double>(c.y0), static_cast<double>(c.crop.cols),
               static_cast<double>(c.crop.rows), 1.0};
    AngularBox a = AngularBoxFromPixels(cam, b);
    if ((a.elevation_top - a.elevation_bottom) * 180.0 / 3.14159265358979 < options_.min_height_deg) continue;
    if (a.elevation_bottom * 180.0 / 3.14159265358979 > options_.max_bottom_elevation_deg) continue;
    const double pad_h = options_.pad_fraction * (a.elevation_top - a.elevation_bottom);
    a.half_width *= 1.0 + options_.pad_fraction;
    a.elevation_top = std::min(a.elevation_top + pad_h, 1.5707);
    a.elevation_bottom = std::max(a.elevation_bottom - pad_h, -1.5707);
    a.score = std::min(1.0, static_cast<double>(c.Area()) / (c.crop.cols * c.crop.rows) + 0.3);
    a.source = "background";
    out.push_back(a);
  }
  return out;
}

}  // namespace panopose
