#include "engine/synth/render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/camera/equirect_camera.h"
#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/synth/rng.h"

namespace panopose::synth {
namespace {

constexpr double kSkyDepth = 1e9;   // metres, "infinitely far"
constexpr double kNear = 0.05;      // metres, nearest hit accepted
const Eigen::Vector3d kLight = Eigen::Vector3d(0.35, -0.45, 1.0).normalized();

// ---------------------------------------------------------------- hashing/noise
double Hash2(int64_t x, int64_t y, uint64_t salt) {
  return (SplitMix64(HashKeys({static_cast<uint64_t>(x), static_cast<uint64_t>(y), salt})) >> 11) *
         (1.0 / 9007199254740992.0);
}
// Value noise in [0, 1] with smooth interpolation.
double ValueNoise(double x, double y, uint64_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = Hash2(ix, iy, salt), b = Hash2(ix + 1, iy, salt), c = Hash2(ix, iy + 1, salt),
               d = Hash2(ix + 1, iy + 1, salt);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}
double Fbm(double x, double y, uint64_t salt) {
  return 0.5 * ValueNoise(x, y, salt) + 0.3 * ValueNoise(2.1 * x, 2.1 * y, salt + 1) +
         0.2 * ValueNoise(4.3 * x, 4.3 * y, salt + 2);
}

Eigen::Vector3d C(const Colour& c) { return {c.r, c.g, c.b}; }
Eigen::Vector3d Mix(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w) {
  return a * (1 - w) + b * w;
}
// Smooth "is within `half_width` of a grid line" for line spacing `period`.
double GridLine(double v, double period, double half_width) {
  const double d = std::fabs(v / period - std::round(v / period)) * period;
  return d < half_width ? 1.0 : 0.0;
}

// ---------------------------------------------------------------- textures
Eigen::Vector3d FloorTexture(const SurroundingsSpec& s, double x, double y, uint64_t seed) {
  const Eigen::Vector3d base = C(s.floor_colour);
  if (s.floor == "tiles") {
    const double tile = 0.5;
    const double v = 0.92 + 0.12 * Hash2(std::floor(x / tile), std::floor(y / tile), seed + 11);
    const double grout = std::max(GridLine(x, tile, 0.006), GridLine(y, tile, 0.006));
    const double speck = 0.96 + 0.08 * ValueNoise(x * 14, y * 14, seed + 12);
    return Mix(base * v * speck, base * 0.55, grout);
  }
  if (s.floor == "wood") {
    const double plank_w = 0.16, plank_l = 1.3;
    const int64_t row = static_cast<int64_t>(std::floor(y / plank_w));
    const double shift = Hash2(row, 0, seed + 21) * plank_l;
    const int64_t col = static_cast<int64_t>(std::floor((x + shift) / plank_l));
    const double tone = 0.82 + 0.3 * Hash2(row, col, seed + 22);
    const double grain = 0.93 + 0.07 * std::sin(60.0 * y + 6.0 * ValueNoise(x * 3, y * 20, seed + 23));
    const double gap = std::max(GridLine(y, plank_w, 0.003), GridLine(x + shift, plank_l, 0.003));
    return Mix(base * tone * grain, base * 0.45, gap);
  }
  if (s.floor == "carpet") return base * (0.88 + 0.2 * Fbm(x * 8, y * 8, seed + 31));
  if (s.floor == "paving") {
    const double bw = 0.4, bh = 0.2;
    const int64_t row = static_cast<int64_t>(std::floor(y / bh));
    const double xs = x + (row & 1) * 0.5 * bw;
    const double tone = 0.85 + 0.25 * Hash2(std::floor(xs / bw), row, seed + 41);
    const double joint = std::max(GridLine(y, bh, 0.006), GridLine(xs, bw, 0.006));
    return Mix(base * tone * (0.94 + 0.1 * ValueNoise(x * 10, y * 10, seed + 42)), base * 0.6, joint);
  }
  if (s.floor == "grass") {
    const double n = Fbm(x * 1.5, y * 1.5, seed + 51);
    return base * (0.75 + 0.45 * n) * (0.92 + 0.1 * ValueNoise(x * 25, y * 25, seed + 52));
  }
  // asphalt
  return base * (0.85 + 0.2 * ValueNoise(x * 30, y * 30, seed + 61)) *
         (0.93 + 0.1 * Fbm(x * 0.5, y * 0.5, seed + 62));
}

// u runs along the wall, z up.
Eigen::Vector3d WallTexture(const SurroundingsSpec& s, double u, double z, int wall, uint64_t seed) {
  Eigen::Vector3d c = C(s.wall_colour) * (0.95 + 0.07 * ValueNoise(u * 3, z * 3, seed + 70 + wall));
  if (z < 0.1) return c * 0.55;                       // skirting board
  if (std::fabs(z - 1.0) < 0.02) return c * 0.85;     // dado rail
  if (GridLine(u, 1.2, 0.004) > 0 && z < 1.0) c *= 0.9;  // panel joints
  // One door per wall at a hashed position, and a framed picture.
  const double door_u = -2.0 + 4.0 * Hash2(wall, 1, seed + 80);
  if (std::fabs(u - door_u) < 0.45 && z < 2.05) {
    const bool frame = std::fabs(u - door_u) > 0.4 || z > 2.0;
    return frame ? Eigen::Vector3d(0.35, 0.3, 0.27) : Eigen::Vector3d(0.5, 0.36, 0.24);
  }
  const double pic_u = door_u + (Hash2(wall, 2, seed + 81) > 0.5 ? 2.2 : -2.2);
  if (std::fabs(u - pic_u) < 0.5 && std::fabs(z - 1.6) < 0.35) {
    if (std::fabs(u - pic_u) > 0.46 || std::fabs(z - 1.6) > 0.31) return {0.15, 0.13, 0.12};
    return Eigen::Vector3d(0.3 + 0.5 * Hash2(wall, 3, seed), 0.4, 0.3 + 0.4 * Hash2(wall, 4, seed)) *
           (0.7 + 0.5 * ValueNoise(u * 6, z * 6, seed + 82));
  }
  return c;
}

Eigen::Vector3d BoxTexture(const StaticBox& b, const Eigen::Vector3d& local, int face,
                           uint64_t seed) {
  const Eigen::Vector3d base = C(b.colour);
  // Coordinates on the face: (u, v) with v vertical where possible.
  double u = 0, v = 0;
  if (face == 0) u = local.y(), v = local.z();
  else if (face == 1) u = local.x(), v = local.z();
  else u = local.x(), v = local.y();
  if (b.texture == 1) {  // crate: horizontal planks within a frame
    const Eigen::Vector3d& h = b.half;
    const double hu = face == 0 ? h.y() : h.x();
    const double hv = face == 2 ? h.y() : h.z();
    const double frame = 0.05;
    if (std::fabs(u) > hu - frame || std::fabs(v) > hv - frame) return base * 0.78;
    const double plank = 0.11;
    const int64_t row = static_cast<int64_t>(std::floor((v + hv) / plank));
    const double tone = 0.88 + 0.2 * Hash2(row, face, seed + 91);
    const double gap = GridLine(v + hv, plank, 0.004);
    const double grain = 0.94 + 0.06 * std::sin(40 * u + 5 * ValueNoise(u * 2, v * 30, seed + 92));
    return Mix(base * tone * grain, base * 0.4, gap);
  }
  if (b.texture == 2) return base * (0.85 + 0.25 * Fbm(u * 12, v * 12, seed + 93));
  if (b.texture == 3) {  // building: window grid
    if (face == 2) return base * 0.7;
    const double wu = std::fabs(u / 3.0 - std::round(u / 3.0)) * 3.0;
    const double wv = std::fabs((v + 0.3) / 3.2 - std::round((v + 0.3) / 3.2)) * 3.2;
    if (wu < 0.8 && wv < 0.7 && local.z() > -b.half.z() + 1.5)
      return Eigen::Vector3d(0.25, 0.3, 0.36) * (0.8 + 0.5 * Hash2(std::round(u / 3), std::round(v / 3.2), seed + 94));
    return base * (0.9 + 0.1 * ValueNoise(u, v, seed + 95));
  }
  return base * (0.95 + 0.05 * ValueNoise(u * 4, v * 4, seed + 96));
}

Eigen::Vector3d SkyColour(const Eigen::Vector3d& d, uint64_t seed) {
  const double el = std::asin(std::clamp(d.z(), -1.0, 1.0));
  const Eigen::Vector3d horizon(0.82, 0.85, 0.88), zenith(0.38, 0.55, 0.82);
  Eigen::Vector3d c = Mix(horizon, zenith, std::clamp(el / 1.2, 0.0, 1.0));
  if (d.z() > 0.02) {  // clouds on a plane
    const double k = 1.0 / d.z();
    const double cl = Fbm(d.x() * k * 0.6, d.y() * k * 0.6, seed + 101);
    c = Mix(c, Eigen::Vector3d(0.95, 0.95, 0.96), std::clamp((cl - 0.5) * 2.5, 0.0, 0.8));
  }
  return c;
}

Eigen::Vector3d SamplePanorama(const cv::Mat& pano, const Eigen::Vector3d& d, double yaw) {
  const double alpha = std::atan2(d.y(), d.x());
  const double theta = WrapRad(-(alpha - (kPi / 2 + yaw)));
  const double phi = std::asin(std::clamp(d.z(), -1.0, 1.0));
  const double x = (theta + kPi) / kTwoPi * pano.cols - 0.5;
  const double y = std::clamp((kPi / 2 - phi) / kPi * pano.rows - 0.5, 0.0, pano.rows - 1.0);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const int xx = ((x0 + (k & 1)) % pano.cols + pano.cols) % pano.cols;
    const int yy = std::min(y0 + (k >> 1), pano.rows - 1);
    const double w = ((k & 1) ? fx : 1 - fx) * ((k >> 1) ? fy : 1 - fy);
    const cv::Vec3b& p = pano.at<cv::Vec3b>(yy, xx);
    out += w * Eigen::Vector3d(p[2], p[1], p[0]) / 255.0;
  }
  return out;
}

// Ray against an upright box turned by yaw; returns t and the face (0: x, 1: y, 2: z).
bool IntersectBox(const StaticBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double* t_hit, int* face, Eigen::Vector3d* local_hit, Eigen::Vector3d* normal) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const Eigen::Vector3d po = o - b.centre;
  const Eigen::Vector3d lo(c * po.x() + s * po.y(), -s * po.x() + c * po.y(), po.z());
  const Eigen::Vector3d ld(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int f0 = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(ld[k]) < 1e-12) {
      if (std::fabs(lo[k]) > b.half[k]) return false;
      continue;
    }
    double a = (-b.half[k] - lo[k]) / ld[k], bb = (b.half[k] - lo[k]) / ld[k];
    if (a > bb) std::swap(a, bb);
    if (a > t0) {
      t0 = a;
      f0 = k;
    }
    t1 = std::min(t1, bb);
  }
  if (t0 > t1 || t0 < kNear) return false;
  *t_hit = t0;
  *face = f0;
  *local_hit = lo + ld * t0;
  Eigen::Vector3d ln = Eigen::Vector3d::Zero();
  ln[f0] = ld[f0] > 0 ? -1.0 : 1.0;
  *normal = Eigen::Vector3d(c * ln.x() - s * ln.y(), s * ln.x() + c * ln.y(), ln.z());
  return true;
}

bool Shadowed(const StaticScene& scene, const Eigen::Vector3d& p) {
  double t;
  int f;
  Eigen::Vector3d lh, n;
  for (const StaticBox& b : scene.boxes)
    if (b.texture != 3 && IntersectBox(b, p + kLight * 0.002, kLight, &t, &f, &lh, &n)) return true;
  return false;
}

// Colour and depth of the static scene along one ray.
void TraceStatic(const StaticScene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 Eigen::Vector3d* colour, double* depth, bool* floor) {
  const SurroundingsSpec& s = scene.surroundings;
  const bool indoor = s.kind == "room";
  const bool pano = !scene.panorama.empty();
  const Eigen::Vector4d& r = s.room_rect;
  double best = kSkyDepth;
  Eigen::Vector3d col = pano ? SamplePanorama(scene.panorama, d, DegToRad(s.panorama_yaw_deg))
                             : (indoor ? Eigen::Vector3d(0.5, 0.5, 0.5) : SkyColour(d, scene.seed));
  bool on_floor = false;
  // Floor (z = 0).
  if (d.z() < -1e-9) {
    const double t = -o.z() / d.z();
    const Eigen::Vector3d p = o + d * t;
    const bool inside = p.x() >= r[0] && p.x() <= r[1] && p.y() >= r[2] && p.y() <= r[3];
    if (t > kNear && (inside || (!indoor && !pano && t < 400.0))) {
      best = t;
      on_floor = true;
      Eigen::Vector3d c = FloorTexture(s, p.x(), p.y(), scene.seed);
      const double light = Shadowed(scene, p) ? 0.55 : 0.55 + 0.45 * kLight.z();
      col = c * light;
      if (!indoor) col = Mix(col, Eigen::Vector3d(0.8, 0.83, 0.86), 1.0 - std::exp(-t / 120.0));
    }
  }
  // Room walls and ceiling (inside of the box), unless a panorama replaces them.
  if (indoor && !pano) {
    const double tx = d.x() > 0 ? (r[1] - o.x()) / d.x() : (d.x() < 0 ? (r[0] - o.x()) / d.x() : 1e18);
    const double ty = d.y() > 0 ? (r[3] - o.y()) / d.y() : (d.y() < 0 ? (r[2] - o.y()) / d.y() : 1e18);
    const double tz = d.z() > 0 ? (s.room_height_m - o.z()) / d.z() : 1e18;
    const double t = std::min({tx, ty, tz});
    if (t < best && t > kNear) {
      best = t;
      on_floor = false;
      const Eigen::Vector3d p = o + d * t;
      if (t == tz) {
        const bool panel = std::fabs(std::fmod(std::fabs(p.x()), 2.4) - 1.2) < 0.3 &&
                           std::fabs(std::fmod(std::fabs(p.y()), 2.4) - 1.2) < 0.3;
        col = panel ? Eigen::Vector3d(0.97, 0.97, 0.95) : Eigen::Vector3d(0.78, 0.78, 0.76);
      } else {
        const int wall = t == tx ? (d.x() > 0 ? 0 : 1) : (d.y() > 0 ? 2 : 3);
        const double u = t == tx ? p.y() : p.x();
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        if (t == tx) n.x() = d.x() > 0 ? -1 : 1;
        else n.y() = d.y() > 0 ? -1 : 1;
        col = WallTexture(s, u, p.z(), wall, scene.seed) *
              (0.7 + 0.3 * std::max(0.0, n.dot(kLight)) + 0.05 * (p.z() / s.room_height_m));
      }
    }
  }
  // Boxes.
  for (const StaticBox& b : scene.boxes) {
    double t;
    int face;
    Eigen::Vector3d lh, n;
    if (IntersectBox(b, o, d, &t, &face, &lh, &n) && t < best) {
      best = t;
      on_floor = false;
      const Eigen::Vector3d p = o + d * t;
      double light = 0.5 + 0.5 * std::max(0.0, n.dot(kLight));
      if (n.dot(kLight) > 0 && Shadowed(scene, p)) light = 0.5;
      col = BoxTexture(b, lh, face, scene.seed) * light;
      if (!indoor) col = Mix(col, Eigen::Vector3d(0.8, 0.83, 0.86), 1.0 - std::exp(-t / 120.0));
    }
  }
  *colour = col;
  *depth = best;
  *floor = on_floor;
}

cv::Vec3b ToBgr(const Eigen::Vector3d& c) {
  const auto q = [](double v) {
    return static_cast<uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
  };
  return cv::Vec3b(q(c.z()), q(c.y()), q(c.x()));
}

// ---------------------------------------------------------------- primitives
bool IntersectSphere(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d, double* t) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double h = b * b - cc;
  if (h < 0) return false;
  *t = -b - std::sqrt(h);
  return true;
}

bool IntersectPrimitive(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        double* t_out, Eigen::Vector3d* n_out) {
  if (p.kind == Primitive::Kind::kEllipsoid) {
    const Eigen::Vector3d lo = (p.axes.transpose() * (o - p.a)).cwiseQuotient(p.semi);
    const Eigen::Vector3d ld = (p.axes.transpose() * d).cwiseQuotient(p.semi);
    const double a = ld.squaredNorm(), b = lo.dot(ld), c = lo.squaredNorm() - 1.0;
    const double h = b * b - a * c;
    if (h < 0) return false;
    const double t = (-b - std::sqrt(h)) / a;
    if (t < kNear) return false;
    const Eigen::Vector3d lp = lo + ld * t;
    *t_out = t;
    *n_out = (p.axes * lp.cwiseQuotient(p.semi)).normalized();
    return true;
  }
  // Capsule (after Inigo Quilez's capsule intersector).
  const Eigen::Vector3d ba = p.b - p.a, oa = o - p.a;
  const double baba = ba.squaredNorm(), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa),
               oaoa = oa.squaredNorm();
  const double r2 = p.radius * p.radius;
  const double A = baba - bard * bard;
  double best = std::numeric_limits<double>::infinity();
  if (A > 1e-12) {
    const double B = baba * rdoa - baoa * bard;
    const double Cc = baba * oaoa - baoa * baoa - r2 * baba;
    const double h = B * B - A * Cc;
    if (h < 0) return false;  // misses the infinite cylinder, so the caps too
    const double t = (-B - std::sqrt(h)) / A;
    const double y = baoa + t * bard;
    if (y > 0 && y < baba && t > kNear) best = t;
  }
  if (!std::isfinite(best)) {
    double t;
    if (IntersectSphere(p.a, p.radius, o, d, &t) && t > kNear) best = std::min(best, t);
    if (IntersectSphere(p.b, p.radius, o, d, &t) && t > kNear) best = std::min(best, t);
  }
  if (!std::isfinite(best)) return false;
  const Eigen::Vector3d hit = o + d * best;
  const double hh = std::clamp((hit - p.a).dot(ba) / std::max(baba, 1e-18), 0.0, 1.0);
  *t_out = best;
  *n_out = (hit - p.a - ba * hh) / p.radius;
  return true;
}

Primitive Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, const Colour& c) {
  Primitive p;
  p.kind = Primitive::Kind::kCapsule;
  p.a = a;
  p.b = b;
  p.radius = r;
  p.colour = c;
  p.bound_centre = 0.5 * (a + b);
  p.bound_radius = 0.5 * (b - a).norm() + r;
  return p;
}

Primitive Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& fwd,
                    const Eigen::Vector3d& up, const Eigen::Vector3d& semi, const Colour& c) {
  Primitive p;
  p.kind = Primitive::Kind::kEllipsoid;
  const Eigen::Vector3d u = up.normalized();
  const Eigen::Vector3d f = (fwd - u * u.dot(fwd)).normalized();
  p.axes.col(0) = f;
  p.axes.col(1) = u.cross(f);
  p.axes.col(2) = u;
  p.a = centre;
  p.semi = semi;
  p.colour = c;
  p.bound_centre = centre;
  p.bound_radius = semi.maxCoeff();
  return p;
}

Eigen::Vector3d ShadePerson(const Primitive& p, const Eigen::Vector3d& hit, const Eigen::Vector3d& n) {
  Eigen::Vector3d base = C(p.colour);
  if (p.split && p.split_normal.dot(hit) > p.split_offset) base = C(p.colour2);
  if (p.head) {
    const Eigen::Vector3d ln = p.axes.transpose() * n;  // forward, left, up
    const double crown = ln.z() + 0.55 * std::max(0.0, -ln.x());
    if (crown > 0.32 && !(ln.x() > 0.55 && ln.z() < 0.62)) base = C(p.hair);
    for (const auto& e : p.eyes)
      if ((hit - e).squaredNorm() < 0.011 * 0.011) base = Eigen::Vector3d(0.12, 0.08, 0.07);
  }
  const double diffuse = std::max(0.0, n.dot(kLight));
  const double sky = 0.5 + 0.5 * n.z();
  return base * (0.3 + 0.55 * diffuse + 0.25 * sky);
}

}  // namespace

// ---------------------------------------------------------------- public
PersonGeometry BuildPersonGeometry(const BodyPose& pose, const BodyShape& s, const PersonSpec& look) {
  PersonGeometry g;
  const double H = s.height_m, k = s.girth;
  const auto& J = pose.joints;
  const Eigen::Vector3d tu = (J[kNeck] - pose.pelvis).normalized();
  Eigen::Vector3d across = (J[kLShoulder] - J[kRShoulder]);
  across = (across - tu * tu.dot(across)).normalized();
  const Eigen::Vector3d tf = across.cross(tu);
  const double trunk = (J[kNeck] - pose.pelvis).norm();

  // Head.
  Primitive head = Ellipsoid(pose.head_centre, pose.head_forward, pose.head_up, HeadSemiAxes(s),
                             look.skin);
  head.head = true;
  head.hair = look.hair;
  head.eyes[0] = J[kREye];
  head.eyes[1] = J[kLEye];
  g.parts.push_back(head);
  g.parts.push_back(Capsule(J[kNeck] - tu * (0.01 * H), pose.head_centre - pose.head_up * (0.035 * H),
                            0.03 * H, look.skin));
  // Torso: chest, shoulder line, pelvis (bottom colour below the waist).
  g.parts.push_back(Ellipsoid(pose.pelvis + tu * (0.64 * trunk), tf, tu,
                              Eigen::Vector3d(0.066 * H * k, 0.092 * H * k, 0.4 * trunk), look.top));
  g.parts.push_back(Capsule(J[kRShoulder], J[kLShoulder], 0.034 * H * k, look.top));
  Primitive pelvis = Ellipsoid(pose.pelvis + tu * (0.2 * trunk), tf, tu,
                               Eigen::Vector3d(0.062 * H * k, 0.088 * H * k, 0.33 * trunk), look.bottom);
  pelvis.split = true;
  pelvis.split_normal = tu;
  pelvis.split_offset = tu.dot(pose.pelvis + tu * (0.3 * trunk));
  pelvis.colour2 = look.top;
  g.parts.push_back(pelvis);
  // Arms and hands.
  const int arm[2][3] = {{kRShoulder, kRElbow, kRWrist}, {kLShoulder, kLElbow, kLWrist}};
  for (const auto& a : arm) {
    g.parts.push_back(Capsule(J[a[0]], J[a[1]], 0.029 * H * k, look.top));
    g.parts.push_back(Capsule(J[a[1]], J[a[2]], 0.023 * H * k, look.long_sleeves ? look.top : look.skin));
    const Eigen::Vector3d dir = (J[a[2]] - J[a[1]]).normalized();
    g.parts.push_back(Capsule(J[a[2]] + dir * (0.012 * H), J[a[2]] + dir * (0.05 * H), 0.021 * H, look.skin));
  }
  // Legs and feet.
  const int leg[2][3] = {{kRHip, kRKnee, kRAnkle}, {kLHip, kLKnee, kLAnkle}};
  for (int side = 0; side < 2; ++side) {
    const auto& l = leg[side];
    g.parts.push_back(Capsule(J[l[0]], J[l[1]], 0.043 * H * k, look.bottom));
    g.parts.push_back(Capsule(J[l[1]], J[l[2]], 0.032 * H * k, look.bottom));
    Eigen::Vector3d fd = pose.toe[side] - J[l[2]];
    fd.z() = 0;
    fd = fd.squaredNorm() > 1e-12 ? fd.normalized() : pose.body_forward;
    const Eigen::Vector3d heel = J[l[2]] - fd * (0.025 * H) - Eigen::Vector3d::UnitZ() * (0.015 * H);
    g.parts.push_back(Capsule(heel, pose.toe[side], 0.022 * H, look.shoes));
  }
  g.floor_centre = Eigen::Vector3d(pose.pelvis.x(), pose.pelvis.y(), 0.0);
  return g;
}

bool IntersectPerson(const PersonGeometry& person, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d, double* t, Eigen::Vector3d* normal, int* part) {
  double best = std::numeric_limits<double>::infinity();
  int best_part = -1;
  Eigen::Vector3d best_n;
  for (size_t i = 0; i < person.parts.size(); ++i) {
    const Primitive& p = person.parts[i];
    // Bounding-sphere reject.
    const Eigen::Vector3d oc = o - p.bound_centre;
    const double b = oc.dot(d);
    const double h = b * b - (oc.squaredNorm() - p.bound_radius * p.bound_radius);
    if (h < 0 || -b + std::sqrt(h) < kNear || -b - std::sqrt(h) > best) continue;
    double ti;
    Eigen::Vector3d ni;
    if (IntersectPrimitive(p, o, d, &ti, &ni) && ti < best) {
      best = ti;
      best_n = ni;
      best_part = static_cast<int>(i);
    }
  }
  if (best_part < 0) return false;
  *t = best;
  *normal = best_n;
  *part = best_part;
  return true;
}

StaticScene BuildStaticScene(const SceneSpec& spec) {
  StaticScene sc;
  sc.surroundings = spec.surroundings;
  sc.seed = spec.seed;
  const auto add = [&](const BoxSpec& b) {
    StaticBox sb;
    sb.centre = Eigen::Vector3d(b.centre.x(), b.centre.y(), b.base_z + 0.5 * b.size.z());
    sb.half = 0.5 * b.size;
    sb.yaw = DegToRad(b.yaw_deg);
    sb.colour = b.colour;
    sb.texture = b.texture == "crate" ? 1 : (b.texture == "fabric" ? 2 : 0);
    sc.boxes.push_back(sb);
  };
  for (const BoxSpec& b : spec.surroundings.furniture) add(b);
  for (const BoxSpec& b : spec.occluders) add(b);
  if (!spec.surroundings.panorama.empty()) {
    sc.panorama = cv::imread(spec.surroundings.panorama.string(), cv::IMREAD_COLOR);
    if (sc.panorama.empty() && spec.surroundings.panorama_required)
      throw Error(spec.source.string() + ": /surroundings/panorama/file: cannot read image " +
                  spec.surroundings.panorama.string());
  }
  if (spec.surroundings.kind == "outdoor" && sc.panorama.empty()) {
    // A ring of distant buildings, placed from the seed.
    Rng rng(HashKeys({spec.seed, 0xb17dULL}));
    const int n = 16;
    for (int i = 0; i < n; ++i) {
      const double a = kTwoPi * (i + rng.Uniform(0.1, 0.9)) / n;
      const double dist = rng.Uniform(35.0, 60.0);
      StaticBox b;
      b.half = Eigen::Vector3d(rng.Uniform(4, 8), rng.Uniform(5, 11), rng.Uniform(4, 12));
      b.centre = Eigen::Vector3d(dist * std::cos(a), dist * std::sin(a), b.half.z());
      b.yaw = a;
      const double tone = rng.Uniform(0.45, 0.8);
      b.colour = {tone, tone * rng.Uniform(0.85, 1.0), tone * rng.Uniform(0.75, 0.95)};
      b.texture = 3;
      sc.boxes.push_back(b);
    }
  }
  return sc;
}

CameraRays MakeCameraRays(const RigCamera& camera) {
  const auto* eq = dynamic_cast<const EquirectCamera*>(camera.model.get());
  if (!eq) throw Error("synth: camera \"" + camera.name + "\" is not an equirect camera");
  CameraRays r;
  r.width = eq->width();
  r.height = eq->height();
  r.world_from_model = camera.world_from_model;
  r.origin = camera.position;
  for (int x = 0; x < r.width; ++x) {
    const double th = eq->XToAzimuth(x);  // eq. 1
    r.cos_az.push_back(std::cos(th));
    r.sin_az.push_back(std::sin(th));
  }
  for (int y = 0; y < r.height; ++y) {
    const double ph = eq->YToElevation(y);  // eq. 2
    r.cos_el.push_back(std::cos(ph));
    r.sin_el.push_back(std::sin(ph));
  }
  return r;
}

BackgroundImage RenderBackground(const StaticScene& scene, const RigCamera& camera, int samples) {
  const CameraRays rays = MakeCameraRays(camera);
  const auto* eq = dynamic_cast<const EquirectCamera*>(camera.model.get());
  samples = std::clamp(samples, 1, 4);
  BackgroundImage bg;
  bg.colour.create(rays.height, rays.width, CV_8UC3);
  bg.depth.create(rays.height, rays.width, CV_32FC1);
  bg.floor.create(rays.height, rays.width, CV_8UC1);
  cv::parallel_for_(cv::Range(0, rays.height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      for (int x = 0; x < rays.width; ++x) {
        Eigen::Vector3d acc = Eigen::Vector3d::Zero();
        double depth = 0;
        bool floor = false;
        for (int sy = 0; sy < samples; ++sy) {
          for (int sx = 0; sx < samples; ++sx) {
            const double px = x + (sx + 0.5) / samples - 0.5, py = y + (sy + 0.5) / samples - 0.5;
            const Eigen::Vector3d b = AzimuthElevationToBearing(eq->XToAzimuth(px), eq->YToElevation(py));
            Eigen::Vector3d c;
            double dd;
            bool fl;
            TraceStatic(scene, rays.origin, rays.world_from_model * b, &c, &dd, &fl);
            acc += c;
            // Depth and the floor flag from the sample nearest the pixel centre.
            if (sy == samples / 2 && sx == samples / 2) {
              depth = dd;
              floor = fl;
            }
          }
        }
        bg.colour.at<cv::Vec3b>(y, x) = ToBgr(acc / (samples * samples));
        bg.depth.at<float>(y, x) = static_cast<float>(depth);
        bg.floor.at<uint8_t>(y, x) = floor ? 1 : 0;
      }
    }
  });
  return bg;
}

PixelWindow PersonWindow(const PersonGeometry& person, const CameraRays& rays, bool with_shadow) {
  PixelWindow win;
  const int w = rays.width, h = rays.height;
  const Eigen::Matrix3d model_from_world = rays.world_from_model.transpose();
  double th_ref = 0;
  bool have_ref = false;
  double th_lo = 1e9, th_hi = -1e9, ph_lo = 1e9, ph_hi = -1e9;
  bool full_width = false;
  const auto add_sphere = [&](const Eigen::Vector3d& c_world, double r) {
    const Eigen::Vector3d c = model_from_world * (c_world - rays.origin);
    const double dist = c.norm();
    if (dist <= r + 1e-3) {
      full_width = true;
      ph_lo = -kPi / 2;
      ph_hi = kPi / 2;
      return;
    }
    const double th = std::atan2(-c.y(), c.x());
    const double ph = std::atan2(c.z(), std::hypot(c.x(), c.y()));
    const double ang = std::asin(std::min(1.0, r / dist));
    if (!have_ref) {
      th_ref = th;
      have_ref = true;
    }
    ph_lo = std::min(ph_lo, ph - ang);
    ph_hi = std::max(ph_hi, ph + ang);
    if (std::fabs(ph) + ang >= DegToRad(89.0)) {
      full_width = true;
      return;
    }
    const double dth = std::asin(std::min(1.0, std::sin(ang) / std::cos(std::fabs(ph) + ang)));
    const double rel = WrapRad(th - th_ref);
    th_lo = std::min(th_lo, rel - dth);
    th_hi = std::max(th_hi, rel + dth);
  };
  for (const Primitive& p : person.parts) add_sphere(p.bound_centre, p.bound_radius);
  if (with_shadow) add_sphere(person.floor_centre, 0.6);
  // Rows: pixel centre y has elevation (90 - (y + 0.5) * 180 / h) degrees (eq. 2).
  win.row0 = std::max(0, static_cast<int>(std::floor((kPi / 2 - ph_hi) / kPi * h - 0.5)) - 1);
  win.row1 = std::min(h - 1, static_cast<int>(std::ceil((kPi / 2 - ph_lo) / kPi * h - 0.5)) + 1);
  if (full_width || th_hi - th_lo >= kTwoPi) {
    win.col0 = 0;
    win.col1 = w - 1;
    return win;
  }
  const double x_lo = (th_ref + th_lo + kPi) / kTwoPi * w - 0.5;
  const double x_hi = (th_ref + th_hi + kPi) / kTwoPi * w - 0.5;
  win.col0 = static_cast<int>(std::floor(x_lo)) - 1;
  win.col1 = static_cast<int>(std::ceil(x_hi)) + 1;
  if (win.col1 - win.col0 + 1 > w) {
    win.col0 = 0;
    win.col1 = w - 1;
  }
  return win;
}

void RenderFrame(const BackgroundImage& background, const CameraRays& rays,
                 const std::vector<PersonGeometry>& people, bool parallel, FrameBuffers* out) {
  background.colour.copyTo(out->colour);
  background.depth.copyTo(out->depth);
  out->ids.create(rays.height, rays.width, CV_8UC1);
  out->ids.setTo(0);
  const int w = rays.width;
  for (size_t pi = 0; pi < people.size(); ++pi) {
    const PersonGeometry& person = people[pi];
    const PixelWindow win = PersonWindow(person, rays, true);
    if (win.empty()) continue;
    const uint8_t id = static_cast<uint8_t>(pi + 1);
    const auto body = [&](const cv::Range& range) {
      for (int y = range.start; y < range.end; ++y) {
        cv::Vec3b* crow = out->colour.ptr<cv::Vec3b>(y);
        float* drow = out->depth.ptr<float>(y);
        uint8_t* irow = out->ids.ptr<uint8_t>(y);
        const uint8_t* frow = background.floor.ptr<uint8_t>(y);
        for (int cu = win.col0; cu <= win.col1; ++cu) {
          const int x = ((cu % w) + w) % w;
          const Eigen::Vector3d d = rays.Direction(x, y);
          double t;
          Eigen::Vector3d n;
          int part;
          if (IntersectPerson(person, rays.origin, d, &t, &n, &part)) {
            if (t < drow[x]) {
              const Eigen::Vector3d hit = rays.origin + d * t;
              crow[x] = ToBgr(ShadePerson(person.parts[part], hit, n));
              drow[x] = static_cast<float>(t);
              irow[x] = id;
            }
          } else if (frow[x] && irow[x] == 0 && d.z() < 0) {
            // Contact shadow on the floor around the person's feet.
            const Eigen::Vector3d p = rays.origin + d * static_cast<double>(drow[x]);
            const double r2 = (p - person.floor_centre).head<2>().squaredNorm();
            const double k = 1.0 - 0.45 * std::exp(-r2 / (2 * 0.18 * 0.18));
            if (k < 0.995) {
              cv::Vec3b& c = crow[x];
              for (int ch = 0; ch < 3; ++ch) c[ch] = static_cast<uint8_t>(std::lround(c[ch] * k));
            }
          }
        }
      }
    };
    const cv::Range rows(win.row0, win.row1 + 1);
    if (parallel) cv::parallel_for_(rows, body);
    else body(rows);
  }
}

}  // namespace panopose::synth
