#include "engine/track/synthetic_bed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <opencv2/imgproc.hpp>

#include "engine/camera/equirect_camera.h"
#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/segment/segment_stats.h"

namespace panopose {
namespace {

cv::Vec3b Hsv(int h_deg, int s, int v) {
  cv::Mat3b px(1, 1, cv::Vec3b(static_cast<uchar>(h_deg / 2), static_cast<uchar>(s), static_cast<uchar>(v)));
  cv::Mat3b bgr;
  cv::cvtColor(px, bgr, cv::COLOR_HSV2BGR);
  return bgr(0, 0);
}

BedPerson Person(int id, cv::Vec3b top, cv::Vec3b bottom, std::vector<Eigen::Vector2d> path,
                 double speed, double start = 0, bool closed = true) {
  BedPerson p;
  p.id = id;
  const cv::Vec3b skin = Hsv(25, 110, 200), shoes = Hsv(20, 60, 40);
  p.bands = {skin, top, bottom, shoes};
  p.waypoints = std::move(path);
  p.speed_mps = speed;
  p.start_m = start;
  p.closed = closed;
  p.height_m = 1.65 + 0.05 * (id % 4);
  return p;
}

std::vector<Eigen::Vector2d> RandomPath(std::mt19937_64* rng, const Eigen::Vector4d& bounds,
                                        const std::vector<Eigen::Vector2d>& avoid, int n) {
  std::uniform_real_distribution<double> ux(bounds[0], bounds[1]), uy(bounds[2], bounds[3]);
  std::vector<Eigen::Vector2d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const Eigen::Vector2d p(ux(*rng), uy(*rng));
    bool ok = true;
    for (const auto& a : avoid) ok = ok && (p - a).norm() > 1.2;
    if (ok) pts.push_back(p);
  }
  return pts;
}

struct Drawn {
  int id;
  int rows0 = 0, rows1 = -1;   // image rows covered
  int col0 = 0, cols = 0;      // unwrapped column start, width
  int unoccluded = 0;
};

}  // namespace

std::vector<std::string> BedPresetNames() {
  return {"occluded-crate", "double-square-8", "random-walk", "seminar-room",
          "outdoor-2",      "outdoor-4",       "outdoor-6"};
}

BedScene MakeBedPreset(const std::string& name, uint64_t seed) {
  BedScene s;
  s.name = name;
  s.seed = seed;
  std::mt19937_64 rng(seed * 7919 + std::hash<std::string>{}(name));
  const std::vector<cv::Vec3b> tops = {Hsv(0, 200, 190),  Hsv(120, 180, 170), Hsv(220, 190, 180),
                                       Hsv(55, 200, 210), Hsv(290, 150, 160), Hsv(170, 160, 150),
                                       Hsv(25, 200, 220), Hsv(330, 120, 220)};
  const std::vector<cv::Vec3b> bottoms = {Hsv(220, 150, 90), Hsv(30, 40, 50),   Hsv(40, 90, 150),
                                          Hsv(0, 0, 70),     Hsv(210, 80, 130), Hsv(100, 60, 60)};
  const double b = 3.6;
  const std::vector<Eigen::Vector2d> cams = {{-b / 2, 0}, {b / 2, 0}};
  if (name == "occluded-crate") {
    s.rig.baseline_m = 3.6;
    s.people.push_back(Person(0, tops[0], bottoms[0], {{-3.2, 4.2}, {3.2, 4.2}}, 1.0, 0, false));
    BedBox crate;
    crate.centre = {0.0, 2.8};
    crate.half = {0.45, 0.35};
    crate.height_m = 1.5;
    s.boxes.push_back(crate);
  } else if (name == "double-square-8") {
    s.rig.baseline_m = 3.6;
    const std::vector<Eigen::Vector2d> eight = {{0, 3},  {1.6, 3},  {1.6, 4.6},  {0, 4.6},
                                                {0, 3},  {-1.6, 3}, {-1.6, 1.4}, {0, 1.4}};
    s.people.push_back(Person(0, tops[0], bottoms[0], eight, 1.0, 0.0));
    s.people.push_back(Person(1, tops[1], bottoms[1], eight, 1.0, 3.2));
    s.people.push_back(Person(2, tops[2], bottoms[2], {{0.6, 7.0}}, 0.0));
  } else if (name == "random-walk" || name == "seminar-room") {
    const bool seminar = name == "seminar-room";
    s.rig.baseline_m = seminar ? 2.4 : 3.6;
    const double bh = s.rig.baseline_m / 2;
    const std::vector<Eigen::Vector2d> avoid = {{-bh, 0}, {bh, 0}};
    const int n = seminar ? 5 : 4;
    const Eigen::Vector4d bounds = seminar ? Eigen::Vector4d(-3.2, 3.2, -2.8, 4.0)
                                           : Eigen::Vector4d(-3.5, 3.5, -3.5, 5.0);
    for (int i = 0; i < n; ++i)
      s.people.push_back(Person(i, tops[i], bottoms[i % bottoms.size()], RandomPath(&rng, bounds, avoid, 8),
                                seminar ? 0.9 : 1.1));
    if (seminar) {
      BedBox table;
      table.centre = {0.0, 2.2};
      table.half = {0.8, 0.4};
      table.height_m = 0.75;
      table.colour = Hsv(30, 120, 120);
      s.boxes.push_back(table);
      BedBox cabinet;
      cabinet.centre = {-2.2, 1.6};
      cabinet.half = {0.3, 0.3};
      cabinet.height_m = 1.9;
      cabinet.colour = Hsv(0, 10, 150);
      s.boxes.push_back(cabinet);
      s.noise.mask_jitter_px = 3;
      s.noise.miss_prob = 0.04;
    }
  } else if (name.rfind("outdoor-", 0) == 0) {
    const int n = std::atoi(name.c_str() + 8);
    if (n < 1 || n > 16) throw Error("synthetic bed: unknown preset '" + name + "'");
    s.rig.baseline_m = 3.5;
    // Similar dark coats, people further away, all in the front half.
    const std::vector<cv::Vec3b> coats = {Hsv(220, 120, 70), Hsv(0, 0, 40),    Hsv(210, 40, 90),
                                          Hsv(150, 80, 60),  Hsv(20, 90, 80),  Hsv(230, 150, 60)};
    for (int i = 0; i < n; ++i) {
      const double y = 5.0 + 1.1 * i + 0.4 * (i % 2);
      const double x0 = -5.5 - 0.7 * i, x1 = 5.5 + 0.5 * i;
      BedPerson p = Person(i, coats[i % coats.size()], bottoms[(i + 1) % bottoms.size()],
                           {{x0, y}, {x1, y}}, 1.0 + 0.1 * (i % 3), 1.7 * i, false);
      s.people.push_back(p);
    }
    s.noise.colour_sigma = 8;
    s.noise.mask_jitter_px = 2;
    s.noise.miss_prob = 0.04;
  } else if (name.rfind("crowd-", 0) == 0) {
    const int n = std::atoi(name.c_str() + 6);
    if (n < 1 || n > 64) throw Error("synthetic bed: unknown preset '" + name + "'");
    s.rig.baseline_m = 3.6;
    const std::vector<Eigen::Vector2d> avoid = {{-1.8, 0}, {1.8, 0}};
    for (int i = 0; i < n; ++i)
      s.people.push_back(Person(i, Hsv((i * 47) % 360, 180, 180), bottoms[i % bottoms.size()],
                                RandomPath(&rng, Eigen::Vector4d(-6, 6, -5, 7), avoid, 6), 1.0));
  } else {
    throw Error("synthetic bed: unknown preset '" + name + "' (known: occluded-crate, double-square-8, "
                "random-walk, seminar-room, outdoor-2, outdoor-4, outdoor-6, crowd-N)");
  }
  (void)cams;
  return s;
}

Eigen::Vector2d BedPersonPosition(const BedPerson& p, double t) {
  if (p.waypoints.empty()) return Eigen::Vector2d::Zero();
  if (p.waypoints.size() == 1 || p.speed_mps <= 0) return p.waypoints[0];
  std::vector<Eigen::Vector2d> pts = p.waypoints;
  if (p.closed) pts.push_back(pts.front());
  else
    for (int k = static_cast<int>(p.waypoints.size()) - 2; k >= 0; --k) pts.push_back(p.waypoints[k]);
  double total = 0;
  for (size_t k = 1; k < pts.size(); ++k) total += (pts[k] - pts[k - 1]).norm();
  double d = std::fmod(p.start_m + p.speed_mps * t, total);
  for (size_t k = 1; k < pts.size(); ++k) {
    const double len = (pts[k] - pts[k - 1]).norm();
    if (d <= len && len > 0) return pts[k - 1] + (pts[k] - pts[k - 1]) * (d / len);
    d -= len;
  }
  return pts.back();
}

BedSequence RenderBed(const BedScene& scene, const BedRenderOptions& options) {
  BedSequence seq;
  seq.rig = MakeStereo360Rig(scene.rig);
  const int W = scene.rig.width, H = scene.rig.height;
  std::mt19937_64 rng(scene.seed * 104729 + 17);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  seq.features.image_width = W;
  const std::vector<int> inputs = seq.rig.InputCameras();
  // Background: low-saturation floor/wall texture, fixed per camera.
  cv::Mat3b background(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int v = y < H / 2 ? 175 + ((x / 40 + y / 40) % 2) * 10 : 120 + ((x / 24) % 3) * 8;
      background(y, x) = cv::Vec3b(v, v + 3, v + 6);
    }
  const int np = static_cast<int>(scene.people.size());
  seq.floor_truth.resize(scene.frames);
  for (int c = 0; c < 2; ++c) {
    seq.detections[c].camera = seq.rig.cameras[inputs[c]].name;
    seq.detections[c].frames.resize(scene.frames);
    seq.features.cam[c].resize(scene.frames);
    seq.truth[c].resize(scene.frames);
  }
  cv::Mat3b image;
  cv::Mat1f zbuf(H, W);
  cv::Mat1i idbuf(H, W);
  for (int f = 0; f < scene.frames; ++f) {
    const double t = f / scene.fps;
    std::vector<Eigen::Vector2d> pos(np);
    for (int i = 0; i < np; ++i) pos[i] = BedPersonPosition(scene.people[i], t);
    seq.floor_truth[f] = pos;
    for (int c = 0; c < 2; ++c) {
      const RigCamera& cam = seq.rig.cameras[inputs[c]];
      const double ch = cam.position.z();
      background.copyTo(image);
      zbuf.setTo(std::numeric_limits<float>::max());
      idbuf.setTo(-1);
      auto column_of = [&](const Eigen::Vector2d& p) {
        const auto px = cam.ProjectWorld(Eigen::Vector3d(p.x(), p.y(), ch));
        return px ? px->x() : 0.0;
      };
      auto row_of = [&](double d, double z) {
        const double phi = std::atan2(z - ch, d);
        return (0.5 - phi / kPi) * H - 0.5;  // eq. 2 inverse
      };
      // Boxes (occluders) first into the z-buffer, id -2.
      for (const BedBox& box : scene.boxes) {
        const Eigen::Vector2d rel = box.centre - cam.position.head<2>();
        const double d = rel.norm();
        const double xc = column_of(box.centre);
        double lo = 0, hi = 0, dmin = 1e9;
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d corner = box.centre + Eigen::Vector2d((k & 1 ? 1 : -1) * box.half.x(),
                                                                      (k & 2 ? 1 : -1) * box.half.y());
          const double dx = WrapSymmetric(column_of(corner) - xc, W);
          lo = std::min(lo, dx);
          hi = std::max(hi, dx);
          dmin = std::min(dmin, (corner - cam.position.head<2>()).norm());
        }
        const int y0 = std::max(0, static_cast<int>(row_of(dmin, box.height_m)));
        const int y1 = std::min(H - 1, static_cast<int>(row_of(dmin, 0.0)));
        for (int y = y0; y <= y1; ++y)
          for (int u = static_cast<int>(std::floor(xc + lo)); u <= static_cast<int>(std::ceil(xc + hi)); ++u) {
            const int x = ((u % W) + W) % W;
            if (dmin < zbuf(y, x)) {
              zbuf(y, x) = static_cast<float>(dmin);
              idbuf(y, x) = -2;
              image(y, x) = box.colour;
            }
          }
        (void)d;
      }
      std::vector<Drawn> drawn;
      for (int i = 0; i < np; ++i) {
        const BedPerson& p = scene.people[i];
        const double d = (pos[i] - cam.position.head<2>()).norm();
        if (d < p.radius_m + 0.2) continue;
        const double xc = column_of(pos[i]);
        const double half_px = std::asin(std::min(1.0, p.radius_m / d)) * W / kTwoPi;
        Drawn dr;
        dr.id = p.id;
        const int y0 = std::max(0, static_cast<int>(std::lround(row_of(d, p.height_m))));
        const int y1 = std::min(H - 1, static_cast<int>(std::lround(row_of(d, 0.0))));
        dr.rows0 = y0;
        dr.rows1 = y1;
        dr.col0 = static_cast<int>(std::floor(xc - half_px)) - 1;
        dr.cols = static_cast<int>(std::ceil(2 * half_px)) + 3;
        for (int y = y0; y <= y1; ++y) {
          const double z = ch + d * std::tan((0.5 - (y + 0.5) / H) * kPi);
          const double v = std::clamp((p.height_m - z) / p.height_m, 0.0, 1.0);  // 0 = top
          int band;
          double prof;
          if (v < 0.13) band = 0, prof = 0.45 * std::sqrt(std::max(0.0, 1.0 - std::pow((v - 0.065) / 0.07, 2)));
          else if (v < 0.5) band = 1, prof = 1.0;
          else if (v < 0.94) band = 2, prof = 0.8;
          else band = 3, prof = 0.75;
          const double hw = half_px * prof;
          for (int u = static_cast<int>(std::floor(xc - hw)); u <= static_cast<int>(std::ceil(xc + hw)); ++u) {
            const double off = (u - xc) / std::max(hw, 0.5);
            if (std::fabs(off) > 1.0) continue;
            const int x = ((u % W) + W) % W;
            ++dr.unoccluded;
            if (d >= zbuf(y, x)) continue;
            zbuf(y, x) = static_cast<float>(d);
            idbuf(y, x) = p.id;
            const double shade = 0.75 + 0.25 * std::sqrt(1.0 - off * off);
            cv::Vec3b col;
            for (int k = 0; k < 3; ++k)
              col[k] = cv::saturate_cast<uchar>(p.bands[band][k] * shade + scene.noise.colour_sigma * gauss(rng));
            image(y, x) = col;
          }
        }
        drawn.push_back(dr);
      }
      // Segments from the id buffer, with detector noise.
      FrameDetections& det = seq.detections[c].frames[f];
      BedGroundTruth& gt = seq.truth[c][f];
      std::vector<std::pair<Segment, int>> segs;
      for (const Drawn& dr : drawn) {
        if (dr.rows1 < dr.rows0) continue;
        WrappedMask m;
        m.image_width = W;
        m.image_height = H;
        cv::Mat1b crop(dr.rows1 - dr.rows0 + 1, dr.cols, uchar(0));
        int count = 0;
        for (int v = 0; v < crop.rows; ++v)
          for (int u = 0; u < crop.cols; ++u) {
            const int x = (((dr.col0 + u) % W) + W) % W;
            if (idbuf(dr.rows0 + v, x) == dr.id) crop(v, u) = 255, ++count;
          }
        if (count < scene.noise.min_pixels || count < scene.noise.min_visible_fraction * dr.unoccluded) continue;
        gt.visible.push_back(dr.id);
        if (uni(rng) < scene.noise.miss_prob) continue;
        const int jitter = scene.noise.mask_jitter_px > 0
                               ? static_cast<int>(std::lround(scene.noise.mask_jitter_px * (2 * uni(rng) - 1)))
                               : 0;
        if (jitter != 0) {
          cv::Mat1b padded;
          const int pad = std::abs(jitter) + 1;
          cv::copyMakeBorder(crop, padded, pad, pad, pad, pad, cv::BORDER_CONSTANT, 0);
          const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * std::abs(jitter) + 1, 2 * std::abs(jitter) + 1));
          if (jitter > 0) cv::dilate(padded, padded, k);
          else cv::erode(padded, padded, k);
          const cv::Rect box = cv::boundingRect(padded);
          if (box.area() == 0) continue;
          crop = padded(box).clone();
          m.y0 = dr.rows0 - pad + box.y;
          m.x0 = static_cast<int>(WrapPositive(dr.col0 - pad + box.x, W));
          // Keep rows inside the image.
          if (m.y0 < 0) crop = crop.rowRange(-m.y0, crop.rows).clone(), m.y0 = 0;
          if (m.y0 + crop.rows > H) crop = crop.rowRange(0, H - m.y0).clone();
        } else {
          const cv::Rect box = cv::boundingRect(crop);
          m.y0 = dr.rows0 + box.y;
          m.x0 = static_cast<int>(WrapPositive(dr.col0 + box.x, W));
          crop = crop(box).clone();
        }
        m.crop = crop;
        Segment seg;
        seg.mask = m;
        seg.score = 0.9;
        segs.push_back({seg, dr.id});
      }
      if (uni(rng) < scene.noise.false_positive_prob) {
        Segment seg;
        seg.mask.image_width = W;
        seg.mask.image_height = H;
        seg.mask.x0 = static_cast<int>(uni(rng) * W);
        seg.mask.y0 = H / 2 - 40 + static_cast<int>(uni(rng) * 40);
        seg.mask.crop = cv::Mat1b(40 + static_cast<int>(uni(rng) * 60), 15 + static_cast<int>(uni(rng) * 20), uchar(255));
        if (seg.mask.y0 + seg.mask.crop.rows > H) seg.mask.crop = seg.mask.crop.rowRange(0, H - seg.mask.y0).clone();
        seg.score = 0.5;
        segs.push_back({seg, -1});
      }
      std::shuffle(segs.begin(), segs.end(), rng);
      for (auto& [seg, id] : segs) {
        det.segments.push_back(seg);
        gt.segment_person.push_back(id);
      }
      std::sort(gt.visible.begin(), gt.visible.end());
      if (options.compute_features)
        seq.features.cam[c][f] = ComputeFrameFeatures(image, det, options.appearance);
      if (options.keep_images) seq.images[c].push_back(image.clone());
    }
  }
  return seq;
}

}  // namespace panopose
