#include "engine/match/stereo_match.h"

#include <algorithm>
#include <cmath>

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
  if (interp.phi_height > 0) {
    p.height = HeightAgreementCost(i, a, j, b, p.tri.point, interp.phi_height);
    p.total += p.height;
  }
  return p;
}

double ImpliedHeight(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point) {
  const auto ray = cam.PixelRay(Eigen::Vector2d(s.stats.x, s.stats.top_y));
  if (!ray) return 0;
  const double horizontal = ray->direction.head<2>().norm();
  const double d = (floor_point - cam.position.head<2>()).norm();
  if (!(horizontal > 1e-6)) return 0;
  return cam.position.z() + d * ray->direction.z() / horizontal;
}

double HeightAgreementCost(const SegmentFeatures& i, const RigCamera& a, const SegmentFeatures& j,
                           const RigCamera& b, const Eigen::Vector2d& floor_point, double phi) {
  const double ha = ImpliedHeight(i, a, floor_point), hb = ImpliedHeight(j, b, floor_point);
  if (!(ha > 0.2) || !(hb > 0.2)) return phi;
  return phi * std::min(1.0, std::fabs(std::log(ha / hb)) / std::log(1.5));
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
