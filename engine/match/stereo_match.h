// Cross-camera person matching (paper section 3.1): eq. 3 cost of pairing segment
// i of camera a with segment j of camera b, with the scale term eq. 5, solved as an
// optimal assignment over every segment of the frame.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/camera/rig.h"
#include "engine/geometry/triangulation.h"
#include "engine/match/assignment.h"
#include "engine/match/segment_features.h"
#include "engine/session/settings.h"

namespace panopose {

// How a paper term is read; the default is ours (a cost), the alternative is the
// paper's formula taken literally (for the ablation table, docs/tracking.md).
struct MatchInterpretation {
  bool literal_loc = false;    // col_loc = Phi * share of similar rows (a similarity)
  bool literal_scale = false;  // scale = Phi * min(T/rho, rho/T) (a similarity)
};

// eq. 5 as a cost: Phi_scale * (1 - min(T/rho, rho/T)), 0 when T = rho, towards
// Phi_scale as T -> 0 or infinity. `literal` returns the paper's value unchanged.
double ScaleCost(double T, double rho, double phi_scale, bool literal = false);

struct PairCost {
  ColourCost col;
  double scale = 0;
  double height = 0;  // MatchSettings::phi_height's term
  double extent = 0;  // MatchSettings::phi_extent's term
  double T = 0;  // max(tau_a, tau_b), metres
  AzimuthTriangulation tri;
  double total = kForbidden;  // eq. 3; kForbidden when the rays cannot meet
};

// eq. 3: C(i, j) = col(i, j) + scale(i, j). Rays that are parallel or meet behind a
// camera are physically impossible pairs: total = kForbidden. A person on the
// baseline (status on-baseline) is allowed, with tau = rho / 2.
PairCost StereoPairCost(const SegmentFeatures& i, const SegmentFeatures& j, const RigCamera& a,
                        const RigCamera& b, const AppearanceSettings& appearance,
                        const MatchSettings& match, const MatchInterpretation& interp = {});

// The standing height (metres above the floor) a segment's top row implies for a
// person at `floor_point`; 0 when the top row has no ray.
double ImpliedHeight(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point);
// MatchSettings::phi_height's term for segments i (camera a) and j (camera b).
double HeightAgreementCost(const SegmentFeatures& i, const RigCamera& a, const SegmentFeatures& j,
                           const RigCamera& b, const Eigen::Vector2d& floor_point, double phi);

// The height span (metres) from segment s's top row to its bottom row at horizontal
// distance `floor_point` from the camera; NaN where a row has no ray or it is
// vertical (people at the poles).
double VisibleExtent(const SegmentFeatures& s, const RigCamera& cam, const Eigen::Vector2d& floor_point);
// MatchSettings::phi_extent's term for segments i (camera a) and j (camera b); 0 when
// either span is unknown.
double ExtentPlausibilityCost(const SegmentFeatures& i, const RigCamera& a, const SegmentFeatures& j,
                              const RigCamera& b, const Eigen::Vector2d& floor_point, const MatchSettings& match);

struct StereoMatching {
  CostMatrix cost;             // eq. 3 for every pair (rows: camera a segments)
  std::vector<PairCost> pairs;  // row-major, same layout as cost
  std::vector<int> a_to_b;     // optimal assignment, -1 = unpaired
  std::vector<int> b_to_a;
  const PairCost& pair(int i, int j) const { return pairs[size_t(i) * cost.cols + j]; }
  // Camera `cam`'s (0 = a, 1 = b) segment s: its partner in the other camera under
  // the optimal assignment (-1 = unpaired), and its pair with the other camera's
  // segment `other`.
  int partner(int cam, int s) const { return cam == 0 ? a_to_b[s] : b_to_a[s]; }
  const PairCost& pair_of(int cam, int s, int other) const { return cam == 0 ? pair(s, other) : pair(other, s); }
};

// All pairs, then the optimal assignment rejecting pairs with cost >= reject_cost.
StereoMatching MatchStereo(const std::vector<SegmentFeatures>& seg_a,
                           const std::vector<SegmentFeatures>& seg_b, const RigCamera& a,
                           const RigCamera& b, const AppearanceSettings& appearance,
                           const MatchSettings& match, const MatchInterpretation& interp = {});

}  // namespace panopose
