#include "engine/io/import_coco.h"

#include <algorithm>
#include <cmath>
#include <map>


#include "engine/core/error.h"
#include "engine/io/coco_rle.h"
#include "engine/io/import_keypoints.h"

namespace panopose {
namespace {

struct Instance {
  int64_t id = 0;
  std::optional<Pose2D> pose;
  WrappedMask mask;  // empty when none
  std::array<double, 4> box{0, 0, 0, 0};
  double score = 1.0;
};

Pose2D ReadKeypoints(const JsonCursor& kp, bool is_results, const KeypointFilter& filter) {
  const std::vector<double> v = kp.AsDoubles();
  if (v.size() != 3 * 17)
    kp.Fail("expected 51 numbers (17 COCO keypoints as x, y, v), got " + std::to_string(v.size()));
  Pose2D p;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = kCoco18FromCoco17[j];
    if (k < 0) continue;
    const double third = v[3 * k + 2];
    const double conf = is_results ? third : (third > 0 ? 1.0 : 0.0);
    p.joints[j] = filter.Make(v[3 * k], v[3 * k + 1], conf);
  }
  SetNeckFromShoulders(&p);
  return p;
}

WrappedMask ReadSegmentation(const JsonCursor& seg, int height, int width, bool wrap) {
  if (seg.IsArray()) {
    if (seg.Size() == 0) return {};
    if (height <= 0 || width <= 0)
      seg.Fail("polygon segmentation needs the image size (no \"images\" entry and no image size given)");
    std::vector<std::vector<double>> polys;
    for (size_t i = 0; i < seg.Size(); ++i) {
      const JsonCursor poly = seg.At(i);
      std::vector<double> v = poly.AsDoubles();
      if (v.size() < 6 || v.size() % 2) poly.Fail("a polygon needs an even number (>= 6) of coordinates");
      polys.push_back(std::move(v));
    }
    return RasterizeCocoPolygonsToMask(polys, height, width, wrap);
  }
  if (seg.IsObject()) {
    const CocoRle rle = RleFromJson(seg);
    if (height > 0 && width > 0 && (rle.height != height || rle.width != width))
      seg["size"].Fail("RLE size " + std::to_string(rle.height) + "x" + std::to_string(rle.width) +
                       " differs from the image size " + std::to_string(height) + "x" +
                       std::to_string(width));
    uint64_t total = 0;
    for (uint32_t c : rle.counts) total += c;
    if (total != static_cast<uint64_t>(rle.height) * rle.width)
      seg["counts"].Fail("RLE counts sum to " + std::to_string(total) + ", expected " +
                         std::to_string(static_cast<uint64_t>(rle.height) * rle.width));
    return RleToWrappedMask(rle, wrap);
  }
  seg.Fail("segmentation must be a list of polygons or an RLE object, got " + JsonTypeName(seg.raw()));
}

Instance ReadInstance(const JsonCursor& a, bool is_results, int width, int height,
                      const CocoImportOptions& options) {
  Instance inst;
  inst.id = a.Has("id") ? static_cast<int64_t>(a["id"].AsDouble()) : 0;
  inst.score = is_results ? a.GetDouble("score", 1.0) : 1.0;
  const KeypointFilter filter{width, height, 0.0};
  if (a.Has("keypoints") && a["keypoints"].Size() > 0) {
    Pose2D p = ReadKeypoints(a["keypoints"], is_results, filter);
    p.score = inst.score;
    if (p.NumPresent() > 0) inst.pose = p;
  }
  if (a.Has("segmentation"))
    inst.mask = ReadSegmentation(a["segmentation"], height, width, options.wrap_horizontal);
  if (a.Has("bbox")) {
    const auto b = a["bbox"].AsFixed<4>();
    inst.box = {b[0], b[1], b[2], b[3]};
  }
  return inst;
}

void AddInstance(Instance inst, CocoImage* img) {
  CocoImage::Instance info;
  info.annotation_id = inst.id;
  info.bbox = inst.box;
  if (!inst.mask.empty()) {
    Segment s;
    s.mask = std::move(inst.mask);
    s.score = inst.score;
    s.pose = inst.pose;
    info.is_segment = true;
    info.index = static_cast<int>(img->detections.segments.size());
    img->detections.segments.push_back(std::move(s));
  } else if (inst.pose) {
    info.index = static_cast<int>(img->detections.poses.size());
    img->detections.poses.push_back(*inst.pose);
  } else {
    return;
  }
  img->instances.push_back(info);
}

bool WantCategory(const JsonCursor& a, const CocoImportOptions& options) {
  return !a.Has("category_id") || a["category_id"].AsInt() == options.category_id;
}

}  // namespace

const CocoImage* CocoDataset::Find(int64_t image_id) const {
  for (const auto& i : images)
    if (i.id == image_id) return &i;
  return nullptr;
}

namespace {

// The pixel runs [a, b] of row y inside the polygons: a pixel is inside when its
// centre - (x + 0.5, y + 0.5) in COCO's continuous coordinates - is inside a polygon
// (even-odd rule per polygon, union over them), so a square from 10 to 20 covers
// exactly pixels 10..19. Only the rows a polygon's y extent can reach are visited.
template <typename Span>
void PolygonSpans(const std::vector<std::vector<double>>& polygons, int height, int width, Span span) {
  std::vector<double> xs;
  for (const auto& v : polygons) {
    const size_t n = v.size() / 2;
    if (n == 0) continue;
    double lo = v[1], hi = v[1];
    for (size_t i = 1; i < n; ++i) lo = std::min(lo, v[2 * i + 1]), hi = std::max(hi, v[2 * i + 1]);
    // A row's centre must lie in [lo, hi) to cross an edge (clamped as doubles: the
    // file's coordinates may be far outside the image).
    const int y_begin = static_cast<int>(std::clamp(std::floor(lo - 0.5), 0.0, static_cast<double>(height)));
    const int y_end = static_cast<int>(std::clamp(std::ceil(hi - 0.5), -1.0, static_cast<double>(height - 1)));
    for (int y = y_begin; y <= y_end; ++y) {
      const double yc = y + 0.5;
      xs.clear();
      for (size_t i = 0; i < n; ++i) {
        const double x0 = v[2 * i], y0 = v[2 * i + 1];
        const double x1 = v[2 * ((i + 1) % n)], y1 = v[2 * ((i + 1) % n) + 1];
        if ((y0 <= yc) == (y1 <= yc)) continue;
        xs.push_back(x0 + (yc - y0) * (x1 - x0) / (y1 - y0));
      }
      std::sort(xs.begin(), xs.end());
      for (size_t k = 0; k + 1 < xs.size(); k += 2) {
        // Pixels whose centre x + 0.5 lies in [xs[k], xs[k + 1]).
        const int a = static_cast<int>(std::clamp(std::ceil(xs[k] - 0.5), 0.0, static_cast<double>(width)));
        const int b =
            static_cast<int>(std::clamp(std::ceil(xs[k + 1] - 0.5) - 1.0, -1.0, static_cast<double>(width - 1)));
        if (a <= b) span(y, a, b);
      }
    }
  }
}

}  // namespace

cv::Mat1b RasterizeCocoPolygons(const std::vector<std::vector<double>>& polygons, int height, int width) {
  cv::Mat1b mask(height, width, uchar(0));
  PolygonSpans(polygons, height, width, [&](int y, int a, int b) {
    for (int x = a; x <= b; ++x) mask(y, x) = 255;
  });
  return mask;
}

WrappedMask RasterizeCocoPolygonsToMask(const std::vector<std::vector<double>>& polygons, int height, int width,
                                        bool wrap_horizontal) {
  WrappedMask m;
  m.image_width = width;
  m.image_height = height;
  struct Run {
    int y, a, b;
  };
  std::vector<Run> runs;
  PolygonSpans(polygons, height, width, [&](int y, int a, int b) { runs.push_back({y, a, b}); });
  if (runs.empty()) return m;
  std::vector<char> used(static_cast<size_t>(width), 0);
  int ymin = height, ymax = -1;
  for (const Run& r : runs) {
    std::fill(used.begin() + r.a, used.begin() + r.b + 1, 1);
    ymin = std::min(ymin, r.y);
    ymax = std::max(ymax, r.y);
  }
  int count = 0;
  WrappedMaskColumns(used, wrap_horizontal, &m.x0, &count);
  m.y0 = ymin;
  m.crop = cv::Mat1b(ymax - ymin + 1, count, uchar(0));
  for (const Run& r : runs)
    for (int x = r.a; x <= r.b; ++x) {
      const int u = ((x - m.x0) % width + width) % width;
      if (u < count) m.crop(r.y - ymin, u) = 255;
    }
  return m;
}

CocoDataset CocoFromJson(const JsonCursor& root, const CocoImportOptions& options) {
  CocoDataset data;
  if (root.IsArray()) {
    data.is_results = true;
    std::map<int64_t, CocoImage> by_id;
    for (size_t i = 0; i < root.Size(); ++i) {
      const JsonCursor a = root.At(i);
      a.RequireObject();
      if (!WantCategory(a, options)) continue;
      if (a.GetDouble("score", 1.0) < options.min_score) continue;
      const int64_t image_id = static_cast<int64_t>(a["image_id"].AsDouble());
      CocoImage& img = by_id[image_id];
      img.id = image_id;
      int w = options.image_width, h = options.image_height;
      if (a.Has("segmentation") && a["segmentation"].IsObject() && a["segmentation"].Has("size")) {
        const auto size = a["segmentation"]["size"].AsFixed<2>();
        h = static_cast<int>(size[0]);
        w = static_cast<int>(size[1]);
      }
      img.width = std::max(img.width, w);
      img.height = std::max(img.height, h);
      AddInstance(ReadInstance(a, true, w, h, options), &img);
    }
    for (auto& [id, img] : by_id) data.images.push_back(std::move(img));
    return data;
  }
  root.RequireObject();
  const JsonCursor images = root["images"];
  images.RequireArray();
  std::map<int64_t, size_t> index;
  for (size_t i = 0; i < images.Size(); ++i) {
    const JsonCursor im = images.At(i);
    CocoImage img;
    img.id = static_cast<int64_t>(im["id"].AsDouble());
    img.file_name = im.GetString("file_name", "");
    img.width = im.GetInt("width", 0);
    img.height = im.GetInt("height", 0);
    if (!index.emplace(img.id, data.images.size()).second) im["id"].Fail("duplicate image id");
    data.images.push_back(std::move(img));
  }
  if (!root.Has("annotations")) return data;
  const JsonCursor anns = root["annotations"];
  anns.RequireArray();
  for (size_t i = 0; i < anns.Size(); ++i) {
    const JsonCursor a = anns.At(i);
    a.RequireObject();
    if (!WantCategory(a, options)) continue;
    if (options.skip_crowd && a.GetInt("iscrowd", 0) == 1) continue;
    const int64_t image_id = static_cast<int64_t>(a["image_id"].AsDouble());
    auto it = index.find(image_id);
    if (it == index.end()) a["image_id"].Fail("no image with id " + std::to_string(image_id));
    CocoImage& img = data.images[it->second];
    AddInstance(ReadInstance(a, false, img.width, img.height, options), &img);
  }
  return data;
}

CocoDataset ImportCocoFile(const std::filesystem::path& file, const CocoImportOptions& options) {
  const Json j = ReadJsonFile(file);
  return CocoFromJson(JsonCursor(j, file.string()), options);
}

CameraDetections CocoToCameraDetections(const CocoDataset& data, const std::string& camera) {
  CameraDetections out;
  out.camera = camera;
  for (const auto& img : data.images) out.frames.push_back(img.detections);
  return out;
}

}  // namespace panopose
