#include "engine/synth/motion.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <Eigen/Geometry>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/io/bvh.h"
#include "engine/synth/bvh_motion.h"
#include "engine/synth/rng.h"

namespace panopose::synth {
namespace {

// Resamples a polyline so consecutive points are at most `step` metres apart.
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& pts, bool closed,
                                     double step) {
  std::vector<Eigen::Vector2d> out;
  const size_t n = pts.size();
  const size_t segs = closed ? n : n - 1;
  for (size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d a = pts[i], b = pts[(i + 1) % n];
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int j = 0; j < k; ++j) out.push_back(a + (b - a) * (double(j) / k));
  }
  if (!closed) out.push_back(pts.back());
  return out;
}

// Closed uniform Catmull-Rom spline through the waypoints.
std::vector<Eigen::Vector2d> CatmullRomLoop(const std::vector<Eigen::Vector2d>& w, int per_seg) {
  std::vector<Eigen::Vector2d> out;
  const size_t n = w.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p0 = w[(i + n - 1) % n], p1 = w[i], p2 = w[(i + 1) % n],
                          p3 = w[(i + 2) % n];
    for (int k = 0; k < per_seg; ++k) {
      const double t = double(k) / per_seg, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                           (-p0 + 3 * p1 - 3 * p2 + p3) * t3));
    }
  }
  return out;
}

struct LoadedClip {
  BvhClip clip;
  bool ok = false;
  std::string error;
};

}  // namespace

FloorPath::FloorPath(std::vector<Eigen::Vector2d> points, bool closed)
    : points_(Densify(points, closed, 0.02)), closed_(closed) {
  if (closed_) points_.push_back(points_.front());
  cumulative_.assign(points_.size(), 0.0);
  for (size_t i = 1; i < points_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + (points_[i] - points_[i - 1]).norm();
  if (cumulative_.back() <= 0) cumulative_.back() = 1e-9;
}

Eigen::Vector2d FloorPath::PositionAt(double s) const {
  const double len = length();
  s = closed_ ? WrapPositive(s, len) : std::clamp(s, 0.0, len);
  size_t i = std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin();
  i = std::clamp<size_t>(i, 1, points_.size() - 1);
  const double seg = cumulative_[i] - cumulative_[i - 1];
  const double w = seg > 0 ? (s - cumulative_[i - 1]) / seg : 0.0;
  return points_[i - 1] + (points_[i] - points_[i - 1]) * w;
}

void FloorPath::Sample(double s, Eigen::Vector2d* xy, double* heading) const {
  *xy = PositionAt(s);
  // Heading from a chord over +-12 cm: smooth through the 2 cm polyline corners.
  const Eigen::Vector2d d = PositionAt(s + 0.12) - PositionAt(s - 0.12);
  *heading = d.squaredNorm() > 1e-12 ? std::atan2(d.y(), d.x()) : 0.0;
}

FloorPath MakeMotionPath(const MotionSpec& m, uint64_t scene_seed, int person_index) {
  if (m.kind == "line") {
    const Eigen::Vector2d d = (m.to - m.from).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    const double r = 0.35;  // U-turn radius, metres
    std::vector<Eigen::Vector2d> pts{m.from, m.to};
    for (int k = 1; k < 24; ++k) {  // U-turn at `to`, turning left
      const double a = kPi * k / 24;
      pts.push_back(m.to + n * r + (-n * std::cos(a) + d * std::sin(a)) * r);
    }
    pts.push_back(m.to + 2 * r * n);
    pts.push_back(m.from + 2 * r * n);
    for (int k = 1; k < 24; ++k) {
      const double a = kPi * k / 24;
      pts.push_back(m.from + n * r + (n * std::cos(a) - d * std::sin(a)) * r);
    }
    return FloorPath(pts, true);
  }
  if (m.kind == "figure8") {
    std::vector<Eigen::Vector2d> pts;
    const double c = std::cos(DegToRad(m.rotation_deg)), s = std::sin(DegToRad(m.rotation_deg));
    for (int k = 0; k < 720; ++k) {
      const double t = kTwoPi * k / 720;
      const double x = m.half_size.x() * std::sin(t), y = m.half_size.y() * std::sin(2 * t);
      pts.push_back(m.centre + Eigen::Vector2d(c * x - s * y, s * x + c * y));
    }
    return FloorPath(pts, true);
  }
  if (m.kind == "random_walk") {
    Rng rng(HashKeys({scene_seed, 0x7a11ULL, static_cast<uint64_t>(person_index), m.seed}));
    std::vector<Eigen::Vector2d> way;
    const Eigen::Vector4d& b = m.bounds;
    const double min_gap = 0.35 * std::min(b[1] - b[0], b[3] - b[2]);
    for (int tries = 0; way.size() < 10 && tries < 2000; ++tries) {
      const Eigen::Vector2d p(rng.Uniform(b[0], b[1]), rng.Uniform(b[2], b[3]));
      if (!way.empty() && (p - way.back()).norm() < min_gap) continue;
      way.push_back(p);
    }
    while (way.size() < 3) way.push_back(Eigen::Vector2d(b[0] + 0.5 * (b[1] - b[0]), b[2] + way.size()));
    return FloorPath(CatmullRomLoop(way, 40), true);
  }
  return FloorPath({m.position, m.position + Eigen::Vector2d(0.01, 0)}, false);
}

std::vector<std::vector<BodyPose>> ComputeSceneMotion(const SceneSpec& spec) {
  std::vector<std::vector<BodyPose>> poses(spec.frames, std::vector<BodyPose>(spec.people.size()));
  std::map<std::string, LoadedClip> clips;
  for (size_t pi = 0; pi < spec.people.size(); ++pi) {
    const PersonSpec& person = spec.people[pi];
    const MotionSpec& m = person.motion;
    const BodyShape shape = MakeBodyShape(person);
    const std::string where =
        spec.source.string() + ": /people/" + std::to_string(pi) + "/motion";

    bool stand = m.kind == "stand";
    if (m.kind == "bvh") {
      LoadedClip& lc = clips[m.bvh_file.string()];
      if (!lc.ok && lc.error.empty()) {
        try {
          lc.clip = LoadBvh(m.bvh_file);
          lc.ok = true;
        } catch (const Error& e) {
          lc.error = e.what();
        }
      }
      if (!lc.ok) {
        if (m.bvh_required) throw Error(where + "/file: " + lc.error);
        stand = true;
      } else {
        std::vector<BodyPose> local;
        try {
          local = CmuClipToPoses(lc.clip, m.bvh_scale, shape);
        } catch (const Error& e) {
          throw Error(where + "/file: " + m.bvh_file.string() + ": " + e.what());
        }
        const double heading = DegToRad(m.heading_deg);
        const Eigen::Matrix3d r =
            Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        Eigen::Vector3d start = r * local.front().pelvis;
        const Eigen::Vector3d t(m.position.x() - start.x(), m.position.y() - start.y(), 0.0);
        const int n = static_cast<int>(local.size());
        for (int f = 0; f < spec.frames; ++f) {
          const double tau = (f / spec.fps + m.start_s) / lc.clip.frame_time_s;
          double idx = m.loop ? WrapPositive(tau, n) : std::clamp(tau, 0.0, n - 1.0);
          const int i0 = std::min(static_cast<int>(std::floor(idx)), n - 1);
          const int i1 = m.loop ? (i0 + 1) % n : std::min(i0 + 1, n - 1);
          const BodyPose p = InterpolatePose(local[i0], local[i1], idx - i0);
          poses[f][pi] = TransformPose(p, r, t);
        }
        continue;
      }
    }
    if (stand) {
      const double heading = DegToRad(m.heading_deg);
      for (int f = 0; f < spec.frames; ++f) {
        const double t = f / spec.fps + m.start_s;
        const double sway = 0.025 * std::sin(kTwoPi * t / 4.5 + 1.7 * pi);
        poses[f][pi] = ProceduralPose(shape, m.position, heading, 0.0, 0.0, sway);
      }
      continue;
    }
    const FloorPath path = MakeMotionPath(m, spec.seed, static_cast<int>(pi));
    const double amplitude = std::clamp(m.speed_mps / 1.25, 0.45, 1.25);
    const double stride = StrideLength(shape, amplitude);
    for (int f = 0; f < spec.frames; ++f) {
      const double t = f / spec.fps + m.start_s;
      const double s = m.speed_mps * t;
      Eigen::Vector2d xy;
      double heading;
      path.Sample(s, &xy, &heading);
      poses[f][pi] = ProceduralPose(shape, xy, heading, kTwoPi * s / stride, amplitude);
    }
  }
  return poses;
}

}  // namespace panopose::synth
