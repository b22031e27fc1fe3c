#include "engine/io/import_keypoints.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "engine/core/error.h"

namespace panopose {

Keypoint2D KeypointFilter::Make(double x, double y, double confidence) const {
  Keypoint2D k;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(confidence)) return k;
  if (confidence <= 0.0 || confidence <= min_confidence) return k;
  // Negative coordinates are outside any image, even when its size is unknown.
  if (x < -0.5 || (image_width > 0 && x >= image_width - 0.5)) return k;
  if (y < -0.5 || (image_height > 0 && y >= image_height - 0.5)) return k;
  k.px = {x, y};
  k.confidence = confidence;
  return k;
}

void SetNeckFromShoulders(Pose2D* pose) {
  const Keypoint2D& r = pose->joints[kRShoulder];
  const Keypoint2D& l = pose->joints[kLShoulder];
  Keypoint2D neck;
  if (r.present() && l.present()) {
    neck.px = 0.5 * (r.px + l.px);
    neck.confidence = std::min(r.confidence, l.confidence);
  }
  pose->joints[kNeck] = neck;
}

int FrameNumberInName(const std::filesystem::path& file) {
  std::string stem = file.stem().string();
  const std::string suffix = "_keypoints";
  if (stem.size() >= suffix.size() &&
      stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem.resize(stem.size() - suffix.size());
  int end = static_cast<int>(stem.size());
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  int begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == end || end - begin > 12) return -1;
  const long long n = std::stoll(stem.substr(begin, end - begin));
  return n > 2000000000LL ? -1 : static_cast<int>(n);
}

FrameFiles ListFrameFiles(const std::filesystem::path& path, const std::vector<std::string>& extensions,
                          const std::string& what) {
  namespace fs = std::filesystem;
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  FrameFiles out;
  std::error_code ec;
  std::vector<fs::path> files;
  if (fs::is_regular_file(path, ec)) {
    out.files.push_back(path);
    out.frame_numbers.push_back(0);
    return out;
  }
  if (!fs::is_directory(path, ec)) throw Error(path.string() + ": no such file or directory (" + what + ")");
  for (const auto& e : fs::directory_iterator(path)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = lower(e.path().extension().string());
    for (const auto& x : extensions)
      if (ext == x) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(path.string() + ": no " + what + " files in this directory");
  std::map<int, fs::path> by_number;
  bool numbered = true;
  for (const auto& f : files) {
    const int n = FrameNumberInName(f);
    if (n < 0 || !by_number.emplace(n, f).second) numbered = false;
  }
  if (numbered) {
    for (const auto& [n, f] : by_number) {
      out.files.push_back(f);
      out.frame_numbers.push_back(n);
    }
  } else {
    out.files = files;
    for (size_t i = 0; i < files.size(); ++i) out.frame_numbers.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace panopose
