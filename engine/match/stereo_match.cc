#include "engine/match/stereo_match.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace panopose {

double ScaleCost(double T, double rho, double phi_scale, bool literal) {
  // eq. 5
  if (!(rho > 0) || !(T > 0)) return literal ? 0.0 : phi_scale;
  const double similarity = T < rho ? T / rho : rho / T;
  return phi_scale * (literal ? similarity : 1.0 - similarity);
}

PairCost StereoPairCost(const SegmentFeatures& i, const SegmentFeatures& j, const RigCamera& a,
                        const RigCamera& b, const AppearanceSettings& appearance,
                        const MatchSettings& match, const MatchInterpretation& interp) {
  PairCost p;
  if (!i.stats.valid || !j.stats.valid) return p;
  p.tri = TriangulateAzimuths(a, i.stats.theta, b, j.stats.theta);
  if (p.tri.status == TriangulationStatus::kParallel ||
      p.tri.status == TriangulationStatus::kBehindCamera ||
      p.tri.status == TriangulationStatus::kTooFewRays)
    return p;
  p.col = Col(i.app, j.app, appearance);
  if (interp.literal_loc) p.col.loc = appearance.phi_loc * SimilarRowShare(i.app, j.app, appearance);
  p.T = std::max(p.tri.tau_a, p.tri.tau_b);
  const double rho = (a.position - b.position).head<2>().norm();
  p.scale = ScaleCost(p.T, rho, match.phi_scale, interp.literal_scale);
  p.total = p.col.total() + p.scale;  // eq. 3
  if (match.phi_height > 0) {
    p.height = HeightAgreementCost(i, a, j, b, p.tri.point, match.phi_height);
    p.total += p.height;
  }
  if (match.phi_extent > 0) {
    p.extent = ExtentPlausibilityCost(i, a, j, b, p.tri.point, match);
    p.total += p.extent;
  }
  return p;
}

namespace {

// The height at horizontal distance d along the ray through pixel (x, y); NaN when
// the pixel has no ray or the ray is vertical.
double HeightAlong(const RigCamera& cam, double x, double y, double d) {
  const auto ray = cam.PixelRay(Eigen::Vector2d(x, y));
  if (!ray) return std::numeric_limits<double>::quiet_NaN();
  const double horizontal = ray->direction.head<2>().norm();
  if (!(horizontal > 1e-6)) return std::numeric_limits<double>::quiet_NaN();
  return cam.position.z() + d * ray->direction.z() / horizontal;
}

// Implied height and its relative uncertainty from a kTopRowSdPx error in the top row.
constexpr double kTopRowSdPx = 2.0;
bool HeightWithError(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point,
                     double* h, double* relative_sd) {
  const double d = (floor_point - cam.position.head<2>()).norm();
  *h = HeightAlong(cam, s.stats.x, s.stats.top_y, d);
  const double below = HeightAlong(cam, s.stats.x, s.stats.top_y + kTopRowSdPx, d);
  if (!(*h > 0.2) || !std::isfinite(below)) return false;
  *relative_sd = std::fabs(*h - below) / *h;
  return true;
}

}  // namespace

double ImpliedHeight(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point) {
  const double d = (floor_point - cam.position.head<2>()).norm();
  const double h = HeightAlong(cam, s.stats.x, s.stats.top_y, d);
  return std::isfinite(h) ? h : 0.0;
}

double VisibleExtent(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point) {
  const double d = (floor_point - cam.position.head<2>()).norm();
  // Pixel edges: the top row's upper edge to the bottom row's lower edge (iota rows).
  return HeightAlong(cam, s.stats.x, s.stats.top_y - 0.5, d) - HeightAlong(cam, s.stats.x, s.stats.bottom_y + 0.5, d);
}

double ExtentPlausibilityCost(const SegmentFeatures& i, const RigCamera& a, const SegmentFeatures& j,
                              const RigCamera& b, const Eigen::Vector2d& floor_point, const MatchSettings& match) {
  const double ea = VisibleExtent(i, a, floor_point), eb = VisibleExtent(j, b, floor_point);
  if (!(ea > 0) || !(eb > 0)) return 0.0;  // unknown (no ray, or a degenerate segment)
  // Too short only when both cameras see less than a person's minimum (one may see the
  // person occluded); too tall only when both see more.
  const double hi = std::max(ea, eb), lo = std::min(ea, eb);
  const double excess = std::max(0.0, std::log(match.extent_min_m / hi)) + std::max(0.0, std::log(lo / match.extent_max_m));
  return match.phi_extent * std::min(1.0, excess / std::log(1.5));
}

double HeightAgreementCost(const SegmentFeatures& i, const RigCamera& a, const SegmentFeatures& j,
                           const RigCamera& b, const Eigen::Vector2d& floor_point, double phi) {
  double ha = 0, hb = 0, ra = 0, rb = 0;
  if (!HeightWithError(i, a, floor_point, &ha, &ra) || !HeightWithError(j, b, floor_point, &hb, &rb)) return phi;
  // Free up to the two heights' uncertainty from a two-pixel top row (small, far
  // people in a low-resolution image), then rising to phi over a further ratio 1.5.
  const double excess = std::max(0.0, std::fabs(std::log(ha / hb)) - (ra + rb));
  return phi * std::min(1.0, excess / std::log(1.5));
}

StereoMatching MatchStereo(const std::vector<SegmentFeatures>& seg_a,
                           const std::vector<SegmentFeatures>& seg_b, const RigCamera& a,
                           const RigCamera& b, const AppearanceSettings& appearance,
                           const MatchSettings& match, const MatchInterpretation& interp) {
  StereoMatching m;
  const int na = static_cast<int>(seg_a.size()), nb = static_cast<int>(seg_b.size());
  m.cost = CostMatrix(na, nb);
  m.pairs.resize(size_t(na) * nb);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      m.pairs[size_t(i) * nb + j] = StereoPairCost(seg_a[i], seg_b[j], a, b, appearance, match, interp);
      m.cost(i, j) = m.pairs[size_t(i) * nb + j].total;
    }
  m.a_to_b = SolveAssignment(m.cost, match.reject_cost);
  m.b_to_a = InvertAssignment(m.a_to_b, nb);
  return m;
}

}  // namespace panopose
