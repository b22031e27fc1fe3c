#include "engine/track/tracker.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include <Eigen/Dense>

#include "engine/appearance/appearance.h"
#include "engine/core/angles.h"
#include "engine/core/error.h"

namespace panopose {
namespace {

// The standing height the partial-segment floor assumes (TrackerOptions::partial_floor).
constexpr double kPersonHeightM = 1.7;

constexpr double kForced = -1e6;  // cost of a user-forced (hard) assignment
// Consolidation's size guard: iota x distance within this fraction of the winner's.
constexpr double kConsolidateSizeTolerance = 0.25;
// A floor point is extrapolated by its velocity for at most this many frames.
constexpr int kFloorPredictFrames = 30;
// Swap repair (step 5c) forgets a pair of tracks not voted on for this many frames.
constexpr int kSwapMemoryFrames = 60;
// Merged segments (step 6b): how recently a candidate must have been seen in the
// camera (frames), the relative height miss that still fits a segment, and the least
// miss in pixels (at 1920 columns) that counts as not fitting.
constexpr int kMergedMaxGap = 15;
constexpr double kMergedHeightTolerance = 0.15;
constexpr double kMergedMinMissPx = 20.0;
// TrackerOptions::merged_noise_floor: the floor for an owner whose height miss exceeds
// kMergedNoiseRatio times its own height noise (from kMergedNoiseSamples sightings
// or more); image pixels, not scaled with the width.
constexpr double kMergedMaskNoisePx = 12.0;
constexpr double kMergedNoiseRatio = 8.0;
constexpr int kMergedNoiseSamples = 10;
constexpr double kHeightNoiseWeight = 0.2;  // of the newest sighting in CameraTrackState::iota_noise
// Duplicate merge (step 8b): the unseen track of the two was seen within this many
// frames, and the two floor points lie within this distance (metres; two people
// stand further apart).
constexpr int kDuplicateRecentFrames = 3;
constexpr double kDuplicateFloorM = 0.3;

struct Forced {
  int cam, seg, person;
  bool reset_first;
};

int FindTrack(const TrackerState& s, int id) {
  for (size_t k = 0; k < s.tracks.size(); ++k)
    if (s.tracks[k].id == id) return static_cast<int>(k);
  return -1;
}

// Appends id to ids unless it is there already.
void AddOnce(std::vector<int>* ids, int id) {
  if (std::find(ids->begin(), ids->end(), id) == ids->end()) ids->push_back(id);
}

// Azimuth (radians) at which camera `cam` sees a floor point, at the camera's height.
std::optional<double> AzimuthOfFloorPoint(const RigCamera& cam, const Eigen::Vector2d& p, int width) {
  const auto px = cam.ProjectWorld(Eigen::Vector3d(p.x(), p.y(), cam.position.z()));
  if (!px) return std::nullopt;
  return ColumnToAzimuth(px->x(), width);
}

}  // namespace

struct Tracker::FrameConstraints {
  std::vector<Forced> forced;
  std::vector<std::pair<int, int>> occluded;  // (person, camera)
  std::vector<int> protected_people;          // inside an occluded range: never retired
  std::vector<const Edit*> renames;           // swap / split / merge at this frame
  // An occluded edit marks `person` absent in camera c at this frame.
  bool Occludes(int person, int c) const {
    return std::find(occluded.begin(), occluded.end(), std::make_pair(person, c)) != occluded.end();
  }
};

int EarliestEditDifference(const std::vector<Edit>& a, const std::vector<Edit>& b) {
  int earliest = INT_MAX;
  auto scan = [&](const std::vector<Edit>& x, const std::vector<Edit>& y) {
    for (const Edit& e : x)
      if (std::find(y.begin(), y.end(), e) == y.end())
        earliest = std::min(earliest, EarliestAffectedFrame({e}));
  };
  scan(a, b);
  scan(b, a);
  return earliest;
}

ReidCalibration CalibrateReid(const SequenceFeatures& f, const AppearanceSettings& appearance,
                              double min_separation) {
  ReidCalibration cal;
  const int width = f.image_width > 0 ? f.image_width : 1;
  auto usable = [](const SegmentFeatures& s) { return s.stats.valid && !s.app.empty() && s.stats.iota > 0; };
  // Distance between two segments in units of their height (azimuth and height change).
  auto apart = [&](const SegmentFeatures& a, const SegmentFeatures& b) {
    const double dx = CircularDistRad(a.stats.theta, b.stats.theta) * width / kTwoPi;
    const double h = 0.5 * (a.stats.iota + b.stats.iota);
    return dx / h + std::fabs(a.stats.iota - b.stats.iota) / h;
  };
  std::vector<double> same, diff;
  constexpr int kLag = 30;  // re-identification compares with a first appearance: look a second ahead
  for (int c = 0; c < 2; ++c) {
    const auto& frames = f.cam[c];
    // link[n][i]: the unambiguous nearest segment of frame n + 1, or -1.
    std::vector<std::vector<int>> link(frames.size());
    for (size_t n = 0; n < frames.size(); ++n) {
      const auto& now = frames[n];
      link[n].assign(now.size(), -1);
      for (size_t i = 0; i < now.size(); ++i) {
        if (!usable(now[i])) continue;
        for (size_t j = i + 1; j < now.size(); ++j)
          if (usable(now[j]) && apart(now[i], now[j]) > 1.0) diff.push_back(Col(now[i].app, now[j].app, appearance).total());
        if (n + 1 >= frames.size()) continue;
        const auto& next = frames[n + 1];
        double best = 1e9, second = 1e9;
        int k_best = -1;
        for (size_t k = 0; k < next.size(); ++k) {
          if (!usable(next[k])) continue;
          const double d = apart(now[i], next[k]);
          if (d < best) second = best, best = d, k_best = static_cast<int>(k);
          else if (d < second) second = d;
        }
        // ... and nothing else of this frame is close to it either.
        bool crowded = false;
        for (size_t j = 0; j < now.size() && k_best >= 0; ++j)
          if (j != i && usable(now[j]) && apart(now[j], next[k_best]) < 1.0) crowded = true;
        if (k_best >= 0 && best < 0.1 && second > 1.0 && !crowded) link[n][i] = k_best;
      }
    }
    // "Same": the ends of unbroken chains of kLag links.
    for (size_t n = 0; n + kLag < frames.size(); ++n)
      for (size_t i = 0; i < frames[n].size(); ++i) {
        int k = static_cast<int>(i);
        for (int l = 0; l < kLag && k >= 0; ++l) k = link[n + l][k];
        if (k >= 0) same.push_back(Col(frames[n][i].app, frames[n + kLag][k].app, appearance).total());
      }
  }
  cal.same_pairs = static_cast<int>(same.size());
  cal.different_pairs = static_cast<int>(diff.size());
  if (same.size() < 20 || diff.size() < 20) {  // too little to tell: no evidence, stay off
    cal.separation = 0;
    cal.informative = diff.size() < 20 && same.size() >= 20;  // one person at a time: nobody to confuse
    return cal;
  }
  std::sort(diff.begin(), diff.end());
  const double p5 = diff[diff.size() / 20];
  const auto below = std::count_if(same.begin(), same.end(), [&](double v) { return v < p5; });
  cal.separation = static_cast<double>(below) / static_cast<double>(same.size());
  cal.informative = cal.separation >= min_separation;
  return cal;
}

Tracker::Tracker(const RigCamera& camera_a, const RigCamera& camera_b,
                 const SequenceFeatures* features, TrackerOptions options)
    : cams_{camera_a, camera_b}, features_(features), options_(std::move(options)) {
  if (!features_) throw Error("tracker: no segment features");
  if (features_->cam[0].size() != features_->cam[1].size())
    throw Error("tracker: camera '" + cams_[0].name + "' has " +
                std::to_string(features_->cam[0].size()) + " frames but camera '" + cams_[1].name +
                "' has " + std::to_string(features_->cam[1].size()));
  if (options_.reid && !options_.nearest_centroid_baseline) {
    reid_calibration_ = CalibrateReid(*features_, options_.appearance);
    reid_on_ = reid_calibration_.informative;
  }
  if (options_.nearest_centroid_baseline) {
    options_.appearance.phi_glo = options_.appearance.phi_reg = options_.appearance.phi_loc = 0;
    options_.track.phi_p = options_.track.phi_o = 0;
    options_.agreement = options_.triangulation_check = options_.world_prediction = false;
  }
}

int Tracker::CameraIndex(const std::string& name) const {
  for (int c = 0; c < 2; ++c)
    if (cams_[c].name == name) return c;
  return -1;
}

void Tracker::ValidateEdits(const std::vector<Edit>& edits) const {
  const int n_frames = features_->frame_count();
  for (size_t k = 0; k < edits.size(); ++k) {
    const Edit& e = edits[k];
    const std::string where = "edit " + std::to_string(k) + " (" + ToString(e.kind) + ")";
    if (e.kind == EditKind::kJointFix || e.kind == EditKind::kPoseAttach) continue;  // the fit's, not the tracker's
    if (e.frame < 0 || e.frame >= n_frames)
      throw Error(where + ": frame " + std::to_string(e.frame) + " is outside the sequence [0, " +
                  std::to_string(n_frames) + ")");
    if (e.person < 0) throw Error(where + ": person must be a non-negative id");
    if (!e.camera.empty() && CameraIndex(e.camera) < 0)
      throw Error(where + ": camera '" + e.camera + "' is not an input camera of the tracker");
    if (e.kind == EditKind::kSeed || e.kind == EditKind::kReassign) {
      const int c = CameraIndex(e.camera);
      if (c < 0) throw Error(where + ": needs a camera");
      const int n_seg = static_cast<int>(features_->cam[c][e.frame].size());
      if (e.segment < 0 || e.segment >= n_seg)
        throw Error(where + ": camera '" + e.camera + "' frame " + std::to_string(e.frame) + " has " +
                    std::to_string(n_seg) + " segments; segment " + std::to_string(e.segment) +
                    " does not exist");
    }
    if ((e.kind == EditKind::kSwap || e.kind == EditKind::kSplit || e.kind == EditKind::kMerge) &&
        (e.other_person < 0 || e.other_person == e.person))
      throw Error(where + ": needs a different other_person");
  }
}

Tracker::FrameConstraints Tracker::ConstraintsAt(int n) const {
  FrameConstraints fc;
  for (const Edit& e : edits_) {
    switch (e.kind) {
      case EditKind::kSeed:
      case EditKind::kReassign:
        if (e.frame == n) fc.forced.push_back({CameraIndex(e.camera), e.segment, e.person, e.kind == EditKind::kSeed});
        break;
      case EditKind::kSwap:
      case EditKind::kSplit:
      case EditKind::kMerge:
        if (e.frame == n) fc.renames.push_back(&e);
        break;
      case EditKind::kOccluded: {
        const int end = e.frame_end < 0 ? e.frame : e.frame_end;
        if (n >= e.frame && n <= end) {
          for (int c = 0; c < 2; ++c)
            if (e.camera.empty() || CameraIndex(e.camera) == c) fc.occluded.push_back({e.person, c});
          fc.protected_people.push_back(e.person);
        }
        break;
      }
      case EditKind::kJointFix:
      case EditKind::kPoseAttach:
        break;
    }
  }
  return fc;
}

const TrackResult& Tracker::Run(const std::vector<Edit>& edits) {
  ValidateEdits(edits);
  edits_ = edits;
  before_.assign(features_->frame_count(), TrackerState{});
  forward_.frames.assign(features_->frame_count(), TrackFrame{});
  backward_.reset();  // a full run recomputes the backward run too (Update keeps it)
  RunFrom(0);
  return result_;
}

int Tracker::Update(const std::vector<Edit>& edits) {
  ValidateEdits(edits);
  const int n_frames = features_->frame_count();
  if (static_cast<int>(before_.size()) != n_frames) {
    Run(edits);
    return 0;
  }
  int diff = EarliestEditDifference(edits_, edits);
  if (stopped_at_ >= 0) diff = std::min(diff, stopped_at_);  // finish a stopped run
  edits_ = edits;
  if (diff >= n_frames) {
    frames_processed_last_ = 0;
    ApplyBackwardFill();  // occluded edits outside the frames still change the fill
    return n_frames;
  }
  const int start = std::max(0, diff);
  RunFrom(start);
  return start;
}

void Tracker::RunFrom(int frame) {
  const int n_frames = features_->frame_count();
  TrackerState state = frame < n_frames ? before_[frame] : TrackerState{};
  stopped_at_ = -1;
  for (int n = frame; n < n_frames; ++n) {
    before_[n] = state;
    ProcessFrame(n, &state, &forward_.frames[n]);
    if (progress_ && !progress_(n - frame + 1, n_frames - frame)) {
      // before_[n] is current; frames after n are not: the next run starts at n.
      stopped_at_ = n;
      frames_processed_last_ = n - frame + 1;
      result_ = forward_;
      return;
    }
  }
  frames_processed_last_ = n_frames - frame;
  ApplyBackwardFill();
}

void Tracker::ApplyBackwardFill() {
  result_ = forward_;
  backward_filled_ = 0;
  if (!options_.backward_fill || options_.nearest_centroid_baseline) return;
  const int nf = features_->frame_count();
  if (!backward_) {
    SequenceFeatures rev;
    rev.image_width = features_->image_width;
    for (int c = 0; c < 2; ++c) rev.cam[c].assign(features_->cam[c].rbegin(), features_->cam[c].rend());
    TrackerOptions ob = options_;
    ob.backward_fill = false;
    Tracker back(cams_[0], cams_[1], &rev, ob);
    // Progress: a second sweep over the frames; a cancel there leaves the forward
    // result (complete) and makes the next Run/Update finish the fill.
    if (progress_) back.SetProgress(progress_);
    const TrackResult& br = back.Run({});
    if (back.cancelled()) {
      stopped_at_ = nf - 1;
      return;
    }
    backward_ = std::make_shared<const TrackResult>(br);
  }
  const TrackResult& br = *backward_;
  // Overlap: segments on which forward track f and backward track b agree.
  std::map<std::pair<int, int>, int> overlap;
  for (int n = 0; n < nf; ++n)
    for (int c = 0; c < 2; ++c) {
      const auto& fw = forward_.frames[n].segment_person[c];
      const auto& bw = br.frames[nf - 1 - n].segment_person[c];
      for (size_t s = 0; s < fw.size() && s < bw.size(); ++s)
        if (fw[s] >= 0 && bw[s] >= 0) ++overlap[{fw[s], bw[s]}];
    }
  std::vector<std::pair<int, std::pair<int, int>>> by_count;
  for (const auto& [k, v] : overlap) by_count.push_back({v, k});
  std::sort(by_count.begin(), by_count.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::map<int, int> fwd_of_back;
  std::set<int> taken;
  for (const auto& [count, k] : by_count) {
    if (count < options_.backward_fill_min_overlap) break;
    if (fwd_of_back.count(k.second) || taken.count(k.first)) continue;
    fwd_of_back[k.second] = k.first;
    taken.insert(k.first);
  }
  for (int n = 0; n < nf; ++n) {
    TrackFrame& out = result_.frames[n];
    const TrackFrame& bf = br.frames[nf - 1 - n];
    const FrameConstraints fc = ConstraintsAt(n);
    for (int c = 0; c < 2; ++c) {
      auto& seg = out.segment_person[c];
      for (size_t s = 0; s < seg.size() && s < bf.segment_person[c].size(); ++s) {
        if (seg[s] >= 0) continue;
        if (s >= features_->cam[c][n].size() || features_->cam[c][n][s].stats.area < options_.backward_fill_min_area)
          continue;
        const auto it = fwd_of_back.find(bf.segment_person[c][s]);
        if (it == fwd_of_back.end()) continue;
        const int f = it->second;
        if (std::find(seg.begin(), seg.end(), f) != seg.end()) continue;  // already seen here
        if (fc.Occludes(f, c)) continue;
        seg[s] = f;
        ++backward_filled_;
        auto p = std::find_if(out.people.begin(), out.people.end(), [&](const TrackedPerson& q) { return q.id == f; });
        if (p == out.people.end()) {
          TrackedPerson tp;
          tp.id = f;
          out.people.push_back(tp);
          p = out.people.end() - 1;
        }
        p->segment[c] = static_cast<int>(s);
      }
    }
  }
}

void Tracker::ProcessFrame(int n, TrackerState* state, TrackFrame* out) {
  FrameConstraints fc = ConstraintsAt(n);
  const TrackSettings& ts = options_.track;
  const int width = features_->image_width > 0 ? features_->image_width : 1;
  const std::vector<SegmentFeatures>* segs[2] = {&features_->cam[0][n], &features_->cam[1][n]};
  auto& tracks = state->tracks;
  // A placed track's floor point predicted for this frame (constant velocity, at
  // most kFloorPredictFrames on), and how far a pair's floor point may lie from it: depth is
  // only known since the last two-camera frame, so the slack grows from there.
  auto predicted_floor = [&](const TrackState& tr) -> Eigen::Vector2d {
    return tr.floor + tr.velocity * std::min(n - tr.floor_frame, kFloorPredictFrames);
  };
  FloorFilterSettings ffs;
  ffs.accel_sd = options_.floor_accel_sd_mps2 / (options_.fps * options_.fps);
  ffs.initial_speed_sd = options_.floor_initial_speed_sd_mps / options_.fps;
  ffs.azimuth_sd = options_.floor_azimuth_sd_rad;
  ffs.max_speed = ts.max_speed_mps / options_.fps;
  auto floor_slack = [&](const TrackState& tr) {
    const int unsure = n - (tr.tri_frame >= 0 ? tr.tri_frame : tr.floor_frame);
    return ts.triangulation_slack_m + ts.max_speed_mps * unsure / options_.fps;
  };
  // An identity a constraint of this frame names (seed, reassign, rename; occluded,
  // which ConstraintsAt also lists in protected_people): consolidation and the
  // duplicate merge never move it.
  auto named_now = [&](int id) {
    for (const Forced& f : fc.forced)
      if (f.person == id) return true;
    for (const Edit* e : fc.renames)
      if (e->person == id || e->other_person == id) return true;
    return std::find(fc.protected_people.begin(), fc.protected_people.end(), id) != fc.protected_people.end();
  };

  // 1. Identity edits effective at this frame. The swap repair's evidence is keyed
  // by id, so it starts afresh when ids change.
  if (!fc.renames.empty()) state->swaps.clear();
  for (const Edit* e : fc.renames) {
    const int p = FindTrack(*state, e->person), q = FindTrack(*state, e->other_person);
    if (e->kind == EditKind::kSwap) {
      if (p >= 0) tracks[p].id = e->other_person;
      if (q >= 0) tracks[q].id = e->person;
    } else if (e->kind == EditKind::kSplit) {
      if (q >= 0) tracks[q].id = state->next_id++;
      if (p >= 0) tracks[p].id = e->other_person;
    } else if (e->kind == EditKind::kMerge && q >= 0) {
      if (p >= 0) {
        for (int c = 0; c < 2; ++c)
          if (!tracks[p].cam[c].first.empty()) {
            tracks[q].cam[c].first = tracks[p].cam[c].first;
            tracks[q].cam[c].first_app = tracks[p].cam[c].first_app;
          }
        tracks[q].id = e->person;
        tracks.erase(tracks.begin() + p);
      } else {
        tracks[q].id = e->person;
      }
    }
    state->next_id = std::max({state->next_id, e->person + 1, e->other_person + 1});
  }
  // Re-identification (ours): eq. 3's full colour cost of segment s of camera c
  // against track t's first appearance (this camera's, else the other camera's);
  // NaN when either has no colour model.
  auto reid_cost = [&](int t, int c, int s) {
    const CameraTrackState& cs = tracks[t].cam[c];
    const Appearance* model = cs.first_app ? cs.first_app.get() : tracks[t].cam[1 - c].first_app.get();
    const Appearance& a = (*segs[c])[s].app;
    if (!model || a.empty()) return std::numeric_limits<double>::quiet_NaN();
    return Col(a, *model, options_.appearance).total();
  };
  // The segment does not look clearly more like another track than like t.
  auto reid_ok = [&](int t, int c, int s) {
    if (!reid_on_) return true;
    const double mine = reid_cost(t, c, s);
    if (std::isnan(mine)) return true;
    if (mine > ts.reid_gate) return false;
    for (int u = 0; u < static_cast<int>(tracks.size()); ++u) {
      if (u == t) continue;
      const double other = reid_cost(u, c, s);
      if (!std::isnan(other) && other + ts.reid_margin < mine) return false;
    }
    return true;
  };
  auto occluded = [&](int t, int c) { return fc.Occludes(tracks[t].id, c); };
  // 3. Inter-frame costs (eq. 6) of camera c for the current tracks.
  CostMatrix F[2];
  std::vector<TemporalPrediction> preds[2];
  auto build_costs = [&](int c) {
    const int nt = static_cast<int>(tracks.size());
    const int ns = static_cast<int>(segs[c]->size());
    F[c] = CostMatrix(nt, ns);
    preds[c].assign(nt, TemporalPrediction{});
    for (int t = 0; t < nt; ++t) {
      const TrackState& tr = tracks[t];
      const CameraTrackState& cs = tr.cam[c];
      const CameraTrackState& other = tr.cam[1 - c];
      TemporalPrediction pred;
      bool have_pred = true;
      const int gap1 = n - cs.frame1;
      const bool world = options_.world_prediction && tr.floor_frame >= 0;
      Eigen::Vector2d floor_pred = tr.floor;
      if (world) floor_pred += tr.velocity * std::min(n - tr.floor_frame, kFloorPredictFrames);
      if (cs.frame1 >= 0 && (gap1 == 1 || !world)) {
        const int gap12 = cs.frame2 >= 0 ? cs.frame1 - cs.frame2 : 0;
        pred.theta = PredictAzimuth(cs.theta1, cs.theta2, gap1, gap12,
                                    options_.track_interp.literal_azimuth_prediction);
        pred.iota = PredictHeight(cs.iota1, cs.iota2, gap1, gap12,
                                  options_.track_interp.literal_height_prediction);
        if (cs.full1 > 0) {
          pred.has_top = true;
          pred.top = PredictRow(cs.top1, cs.top2, gap1, gap12);
          pred.full_iota = std::max(1.0, PredictRow(cs.full1, cs.full2 > 0 ? cs.full2 : cs.full1, gap1, gap12));
        }
        if (options_.nearest_centroid_baseline) {
          pred.theta = cs.theta1;
          pred.iota = cs.iota1;
        }
      } else if (world) {
        const auto th = AzimuthOfFloorPoint(cams_[c], floor_pred, width);
        const double dist = (floor_pred - cams_[c].position.head<2>()).norm();
        if (!th || dist < 1e-3) {
          have_pred = false;
        } else {
          pred.theta = *th;
          if (cs.frame1 >= 0 && cs.dist1 > 0) pred.iota = cs.iota1 * cs.dist1 / dist;
          else if (other.frame1 >= 0 && other.dist1 > 0) pred.iota = other.iota1 * other.dist1 / dist;
          else pred.iota = cs.frame1 >= 0 ? cs.iota1 : other.iota1;
        }
      } else {
        have_pred = false;
      }
      const int missed = cs.frame1 >= 0 ? gap1 - 1 : n - tr.created;
      pred.widen = 1.0 + ts.lost_gate_growth * std::max(0, missed);
      preds[c][t] = pred;
      if (!have_pred || occluded(t, c)) continue;
      const BandModel& prev = cs.last.empty() ? other.last : cs.last;
      const BandModel& first = cs.first.empty() ? other.first : cs.first;
      for (int s = 0; s < ns; ++s) {
        const SegmentFeatures& sf = (*segs[c])[s];
        if (!sf.stats.valid) continue;
        if (options_.nearest_centroid_baseline) {
          // No wraparound: the plain column difference, as a perspective tracker sees it.
          const double x_pred = AzimuthToColumn(pred.theta, width);
          const double cost = std::fabs(sf.stats.x - x_pred) / std::max(1.0, pred.iota);
          if (cost < 0.5 * pred.widen) F[c](t, s) = cost;
          continue;
        }
        const TemporalCost tc = TemporalAssociationCost(sf, prev, first, pred, width, ts, options_.track_interp);
        if (!tc.rejected) F[c](t, s) = tc.total;
      }
    }
  };
  // 4 (early). Inter-camera matching set (eq. 3, eq. 5): it depends on this frame's
  // segments only.
  const StereoMatching M = MatchStereo(*segs[0], *segs[1], cams_[0], cams_[1], options_.appearance,
                                       options_.match, options_.match_interp);
  // 2a. A seed names one camera's segment; the person's segment in the other camera
  // is its partner in the inter-camera set, as at a birth (ours,
  // TrackerOptions::seed_partner). Not where the edits name the person or the
  // partner there already, or mark the person occluded there; not for a reassign,
  // which corrects the one camera it names.
  if (options_.seed_partner) {
    const size_t given = fc.forced.size();
    for (size_t k = 0; k < given; ++k) {
      const Forced f = fc.forced[k];
      if (!f.reset_first) continue;  // a reassign corrects the one camera it names
      const int o = 1 - f.cam;
      const int j = M.partner(f.cam, f.seg);
      if (j < 0 || fc.Occludes(f.person, o)) continue;
      const bool named = std::any_of(fc.forced.begin(), fc.forced.end(), [&](const Forced& g) {
        return g.cam == o && (g.person == f.person || g.seg == j);
      });
      if (!named) fc.forced.push_back({o, j, f.person, f.reset_first});
    }
  }
  // 2. Seed / reassign name the track that would take the segment (or start a new
  // one): the track through that segment is P from this frame on.
  for (const Forced& f : fc.forced) {
    build_costs(f.cam);
    const std::vector<int> natural = InvertAssignment(SolveAssignment(F[f.cam], 1e6), F[f.cam].cols);
    const int t_star = natural[f.seg], tp = FindTrack(*state, f.person);
    if (t_star >= 0 && tracks[t_star].id != f.person) {
      if (tp >= 0) tracks[tp].id = tracks[t_star].id;
      tracks[t_star].id = f.person;
    } else if (t_star < 0 && tp < 0) {
      TrackState t;
      t.id = f.person;
      t.created = n;
      tracks.push_back(t);
    }
    state->next_id = std::max(state->next_id, f.person + 1);
  }
  const int nt = static_cast<int>(tracks.size());
  std::vector<std::vector<char>> locked(2, std::vector<char>(nt, 0));
  for (int c = 0; c < 2; ++c) {
    build_costs(c);
    const int ns = static_cast<int>(segs[c]->size());
    // Hard constraints: a forced segment belongs to its person only.
    for (const Forced& f : fc.forced) {
      if (f.cam != c) continue;
      const int t = FindTrack(*state, f.person);
      for (int r = 0; r < nt; ++r) F[c](r, f.seg) = kForbidden;
      for (int s = 0; s < ns; ++s) F[c](t, s) = kForbidden;
      F[c](t, f.seg) = kForced;
      locked[c][t] = 1;
    }
  }
  std::vector<int> asg[2], owner[2];
  for (int c = 0; c < 2; ++c) {
    asg[c] = SolveAssignment(F[c], 1e6);
    owner[c] = InvertAssignment(asg[c], F[c].cols);
  }
  // 3b. Recovery pass (ours): tracks the rejection rule left unmatched are offered
  // the segments no track took, ranked by the full eq. 6 cost but gated on its
  // position part (Phi_D D + Phi_A A, widened after misses) at position_gate:
  // appearance changes under partial occlusion and mask noise, position does not jump. A
  // recovered pair costs the rejection gate plus F, so it ranks below every
  // first-pass pair.
  if (!options_.nearest_centroid_baseline && ts.position_gate > 0) {
    const double gate = TemporalRejectCost(ts);
    for (int c = 0; c < 2; ++c) {
      std::vector<int> rows, cols;
      for (int t = 0; t < nt; ++t)
        if (asg[c][t] < 0 && !occluded(t, c) && !locked[c][t]) rows.push_back(t);
      for (int s = 0; s < F[c].cols; ++s)
        if (owner[c][s] < 0 && (*segs[c])[s].stats.valid) cols.push_back(s);
      if (rows.empty() || cols.empty()) continue;
      CostMatrix P(static_cast<int>(rows.size()), static_cast<int>(cols.size()));
      bool forced_col = false;
      for (const Forced& f : fc.forced) forced_col = forced_col || f.cam == c;
      for (size_t r = 0; r < rows.size(); ++r) {
        const TrackState& tr = tracks[rows[r]];
        const bool known = tr.cam[c].frame1 >= 0 || (options_.world_prediction && tr.floor_frame >= 0);
        if (!known) continue;
        for (size_t k = 0; k < cols.size(); ++k) {
          bool is_forced = false;
          for (const Forced& f : fc.forced) is_forced = is_forced || (f.cam == c && f.seg == cols[k]);
          if (is_forced) continue;
          const TemporalPrediction& pred = preds[c][rows[r]];
          const SegmentFeatures& sf = (*segs[c])[cols[k]];
          const CameraTrackState& cs = tr.cam[c];
          const BandModel& prev = cs.last.empty() ? tr.cam[1 - c].last : cs.last;
          const BandModel& first = cs.first.empty() ? tr.cam[1 - c].first : cs.first;
          const TemporalCost tc = TemporalAssociationCost(sf, prev, first, pred, width, ts, options_.track_interp);
          double pos = tc.total - tc.app_prev - tc.app_first;
          // A partial segment (TrackerOptions::partial_floor): D and A normalised by at
          // least partial_floor x the height of a 1.7 m person at the track's distance.
          const double dist = cs.dist1 > 0 ? cs.dist1 : tr.cam[1 - c].dist1;
          if (options_.partial_floor > 0 && dist > 0 && !options_.track_interp.occlusion_aware_height) {
            const double h = cams_[c].position.z();
            const double expected = (0.5 * width / kPi) * (std::atan((kPersonHeightM - h) / dist) + std::atan(h / dist));
            const double floor_px = options_.partial_floor * expected;
            const double iota_pred = std::max(1.0, pred.iota);
            if (sf.stats.iota < options_.partial_max * expected && floor_px > iota_pred)
              pos = (ts.phi_d * tc.d + ts.phi_a * tc.a) * iota_pred / floor_px / std::max(1.0, pred.widen);
          }
          if (pos <= ts.position_gate && reid_ok(rows[r], c, cols[k])) P(r, k) = tc.total;
        }
      }
      (void)forced_col;
      const std::vector<int> a = SolveAssignment(P, 1e6);
      for (size_t r = 0; r < rows.size(); ++r) {
        if (a[r] < 0) continue;
        const int t = rows[r], s = cols[a[r]];
        asg[c][t] = s;
        owner[c][s] = t;
        F[c](t, s) = gate + P(r, a[r]);  // P holds F
      }
    }
  }

  // 4. Inter-camera matching set (eq. 3, eq. 5): M, above.
  auto pair_cost = [&](int i, int j) { return M.cost(i, j); };
  std::vector<char> adopted[2] = {std::vector<char>(nt, 0), std::vector<char>(nt, 0)};

  // 5. Agreement between the inter-frame sets and the inter-camera set: where they
  // disagree, the option of lowest total cost (pair cost + both temporal costs) wins.
  if (options_.agreement) {
    std::vector<char> agree(nt, 0);
    for (int t = 0; t < nt; ++t) {
      const int i = asg[0][t], j = asg[1][t];
      agree[t] = i >= 0 && j >= 0 && M.a_to_b[i] == j;
    }
    for (int t = 0; t < nt; ++t) {
      const int i = asg[0][t], j = asg[1][t];
      if (i < 0 || j < 0 || agree[t]) continue;
      double best = pair_cost(i, j) + F[0](t, i) + F[1](t, j);
      int choice_cam = -1, choice_seg = -1;
      const int j2 = M.a_to_b[i];
      if (j2 >= 0 && !locked[1][t] && !(owner[1][j2] >= 0 && agree[owner[1][j2]]) &&
          std::isfinite(F[1](t, j2))) {
        const double cost = pair_cost(i, j2) + F[0](t, i) + F[1](t, j2);
        if (cost < best) best = cost, choice_cam = 1, choice_seg = j2;
      }
      const int i2 = M.b_to_a[j];
      if (i2 >= 0 && !locked[0][t] && !(owner[0][i2] >= 0 && agree[owner[0][i2]]) &&
          std::isfinite(F[0](t, i2))) {
        const double cost = pair_cost(i2, j) + F[0](t, i2) + F[1](t, j);
        if (cost < best) best = cost, choice_cam = 0, choice_seg = i2;
      }
      if (choice_cam < 0) continue;
      const int c = choice_cam, old_seg = asg[c][t], u = owner[c][choice_seg];
      if (u >= 0 && locked[c][u]) continue;
      asg[c][t] = choice_seg;
      owner[c][choice_seg] = t;
      owner[c][old_seg] = -1;
      if (u >= 0) {
        const bool can_take = std::isfinite(F[c](u, old_seg));
        asg[c][u] = can_take ? old_seg : -1;
        if (can_take) owner[c][old_seg] = u;
      }
      agree[t] = 1;
    }
    // A track seen in one camera adopts the inter-camera partner of its segment when
    // that partner is free (re-acquisition after a one-camera occlusion).
    for (int t = 0; t < nt; ++t)
      for (int c = 0; c < 2; ++c) {
        const int mine = asg[c][t];
        if (mine < 0 || asg[1 - c][t] >= 0 || occluded(t, 1 - c)) continue;
        const int partner = M.partner(c, mine);
        if (partner < 0 || owner[1 - c][partner] >= 0) continue;
        if (!reid_ok(t, 1 - c, partner)) continue;
        asg[1 - c][t] = partner;
        owner[1 - c][partner] = t;
        adopted[1 - c][t] = 1;
      }
  }

  // 5b. Consolidation (ours): track t seen only in camera c on segment i, track u
  // seen only in the other camera on segment j, and (i, j) the inter-camera match:
  // both tracks are on one person (after a crossing, each camera followed a
  // different track). The track predicted nearer the pair's floor point takes the
  // pair; the other goes unseen this frame and is predicted from the floor. Only
  // where re-identification's calibration says colour separates people: in
  // look-alike crowds the inter-camera match itself is unreliable (docs/tracking.md).
  if (options_.consolidate && reid_on_ && options_.agreement && !options_.nearest_centroid_baseline) {
    for (int c = 0; c < 2; ++c)
      for (int t = 0; t < nt; ++t) {
        const int i = asg[c][t];
        if (i < 0 || asg[1 - c][t] >= 0) continue;
        const int j = M.partner(c, i);
        if (j < 0) continue;
        const int u = owner[1 - c][j];
        if (u < 0 || u == t || asg[c][u] >= 0) continue;
        const int a = c == 0 ? i : j, b = c == 0 ? j : i;
        if (!std::isfinite(pair_cost(a, b))) continue;
        // Which track is it? Where both tracks have a floor point, the one predicted
        // nearer the pair's triangulated point (within the validity slack of step 6);
        // else the lower eq. 6 cost for both segments.
        const PairCost& pc = M.pair(a, b);
        auto allowed = [&](int r) { return !(locked[0][r] || locked[1][r] || occluded(r, 0) || occluded(r, 1)); };
        auto floor_miss = [&](int r) {
          const TrackState& tr = tracks[r];
          if (tr.floor_frame < 0 || pc.tri.status != TriangulationStatus::kOk)
            return std::numeric_limits<double>::quiet_NaN();
          const double d = (pc.tri.point - predicted_floor(tr)).norm();
          return d <= floor_slack(tr) ? d : std::numeric_limits<double>::infinity();
        };
        double ct = allowed(t) ? floor_miss(t) : std::numeric_limits<double>::infinity();
        double cu = allowed(u) ? floor_miss(u) : std::numeric_limits<double>::infinity();
        if (std::isnan(ct) || std::isnan(cu)) {
          ct = allowed(t) ? F[0](t, a) + F[1](t, b) : std::numeric_limits<double>::infinity();
          cu = allowed(u) ? F[0](u, a) + F[1](u, b) : std::numeric_limits<double>::infinity();
        }
        // The segment the winner would take from the other track must have the
        // winner's size at the winner's predicted distance (an occluder's segment
        // triangulates onto the person it hides, but is nearer and so larger).
        auto size_ok = [&](int r, int k) {
          const TrackState& tr = tracks[r];
          const int seg = k == 0 ? a : b;
          if (tr.floor_frame < 0) return true;
          double h = 0;  // pixels x metres
          for (int q : {k, 1 - k})
            if (h <= 0 && tr.cam[q].frame1 >= 0 && tr.cam[q].dist1 > 0) h = tr.cam[q].iota1 * tr.cam[q].dist1;
          if (h <= 0) return true;
          const double d = (predicted_floor(tr) - cams_[k].position.head<2>()).norm();
          const double ratio = (*segs[k])[seg].stats.iota * d / h;
          return ratio > 1.0 - kConsolidateSizeTolerance && ratio < 1.0 + kConsolidateSizeTolerance;
        };
        if (std::isfinite(ct) && !size_ok(t, 1 - c)) ct = std::numeric_limits<double>::infinity();
        if (std::isfinite(cu) && !size_ok(u, c)) cu = std::numeric_limits<double>::infinity();
        if (!std::isfinite(ct) && !std::isfinite(cu)) continue;
        if (locked[c][t] || locked[1 - c][u]) continue;  // a user constraint holds one of them
        const int win = ct <= cu ? t : u, lose = win == t ? u : t;
        // The identity is the older track's (the younger one is the duplicate a
        // missed pairing gave birth to); the state (floor, velocity, history) the
        // winner's, whose prediction explained the pair.
        // Never across an identity the user constrains (seeded, occluded, edited).
        // Two tracks once both seen in both cameras at one frame are two people, and
        // neither is the other's duplicate: each keeps its identity
        // (TrackerOptions::consolidate_keeps_people).
        const auto& paired = tracks[win].paired_with;
        const bool two_people = options_.consolidate_keeps_people &&
                                std::find(paired.begin(), paired.end(), tracks[lose].id) != paired.end();
        if (tracks[lose].created < tracks[win].created && !two_people && !named_now(tracks[win].id) &&
            !named_now(tracks[lose].id)) {
          std::swap(tracks[win].id, tracks[lose].id);
          std::swap(tracks[win].created, tracks[lose].created);
          std::swap(tracks[win].seen_with, tracks[lose].seen_with);
          std::swap(tracks[win].paired_with, tracks[lose].paired_with);
          for (int k = 0; k < 2; ++k) {
            std::swap(tracks[win].cam[k].first, tracks[lose].cam[k].first);
            std::swap(tracks[win].cam[k].first_app, tracks[lose].cam[k].first_app);
          }
        }
        asg[0][win] = a;
        asg[1][win] = b;
        owner[0][a] = owner[1][b] = win;
        asg[0][lose] = asg[1][lose] = -1;
        adopted[0][win] = adopted[1][win] = 0;
        adopted[0][lose] = adopted[1][lose] = 0;
      }
  }

  // Exchanges camera c's per-camera history of tracks t and u (not their first
  // appearance, which is the person's), this frame's predictions and eq. 6 rows: the
  // swap repair and its transfer, once their segments have moved.
  auto exchange_history = [&](int c, int t, int u) {
    std::swap(adopted[c][t], adopted[c][u]);
    CameraTrackState& x = tracks[t].cam[c];
    CameraTrackState& y = tracks[u].cam[c];
    std::swap(x, y);
    std::swap(x.first, y.first);
    std::swap(x.first_app, y.first_app);
    std::swap(preds[c][t], preds[c][u]);
    for (int s = 0; s < F[c].cols; ++s) std::swap(F[c](t, s), F[c](u, s));
  };

  std::vector<TrackRepair> repairs;
  // 5c. Swap repair (ours, TrackerOptions::swap_repair, docs/tracking.md).
  if (options_.swap_repair && options_.agreement && !options_.nearest_centroid_baseline) {
    auto& ev = state->swaps;
    // Forget pairs not voted on for a while, or whose tracks are gone.
    ev.erase(std::remove_if(ev.begin(), ev.end(), [&](const SwapEvidence& e) {
               return n - e.last_frame > kSwapMemoryFrames || FindTrack(*state, e.a) < 0 || FindTrack(*state, e.b) < 0;
             }), ev.end());
    auto both = [&](int t) { return asg[0][t] >= 0 && asg[1][t] >= 0 && !locked[0][t] && !locked[1][t]; };
    for (int t = 0; t < nt; ++t) {
      for (int u = t + 1; u < nt; ++u) {
        if (!both(t) || !both(u)) continue;
        const int it = asg[0][t], jt = asg[1][t], iu = asg[0][u], ju = asg[1][u];
        const double swapped = pair_cost(it, ju) + pair_cost(iu, jt);
        if (!std::isfinite(swapped)) continue;  // the exchange is no valid pairing
        const double current = pair_cost(it, jt) + pair_cost(iu, ju);
        const int a = std::min(tracks[t].id, tracks[u].id), b = std::max(tracks[t].id, tracks[u].id);
        auto e = std::find_if(ev.begin(), ev.end(),
                              [&](const SwapEvidence& x) { return x.a == a && x.b == b && x.camera < 0; });
        if (e == ev.end()) {
          ev.push_back(SwapEvidence{a, b, -1, 0.0, n, {kPi, kPi}});
          e = ev.end() - 1;
        }
        e->score = options_.swap_repair_decay * e->score + (swapped < current ? 1.0 : -1.0);
        e->score = std::max(e->score, 0.0);
        e->last_frame = n;
        // No evidence for the exchange: the labels are right as of this frame, so a
        // trade to come happens after it (TrackerOptions::swap_separation_since_doubt).
        if (options_.swap_separation_since_doubt && e->score <= 0.0) e->min_separation = {kPi, kPi};
        for (int c = 0; c < 2; ++c) {
          const double sep = std::fabs(WrapRad((*segs[c])[asg[c][t]].stats.theta - (*segs[c])[asg[c][u]].stats.theta));
          e->min_separation[c] = std::min(e->min_separation[c], sep);
        }
        if (e->score < options_.swap_repair_threshold) continue;
        // Exchange camera c's identities of t and u: segments, history (not the
        // first appearance, which is the person's), this frame's predictions and costs.
        const int c = e->min_separation[0] <= e->min_separation[1] ? 0 : 1;
        repairs.push_back({TrackRepair::Kind::kSwap, c, a, b});
        ev.erase(e);
        std::swap(asg[c][t], asg[c][u]);
        owner[c][asg[c][t]] = t;
        owner[c][asg[c][u]] = u;
        exchange_history(c, t, u);
      }
    }
  }

  // 5c'. Transfer (TrackerOptions::swap_repair_transfer): t seen in both cameras,
  // u only in camera k; the vote is on u's segment with t's segment of camera x = 1 - k
  // against t's own pair, and moves t's camera-x segment and history to u.
  if (options_.swap_repair && options_.swap_repair_transfer && options_.agreement &&
      !options_.nearest_centroid_baseline) {
    auto& ev = state->swaps;
    auto free_track = [&](int t) { return !locked[0][t] && !locked[1][t]; };
    for (int t = 0; t < nt; ++t) {
      if (asg[0][t] < 0 || asg[1][t] < 0 || !free_track(t)) continue;
      for (int u = 0; u < nt; ++u) {
        if (u == t || !free_track(u)) continue;
        int k = -1;
        if (asg[0][u] >= 0 && asg[1][u] < 0) k = 0;
        if (asg[1][u] >= 0 && asg[0][u] < 0) k = 1;
        if (k < 0) continue;
        const int x = 1 - k;
        if (occluded(u, x)) continue;
        const double current = pair_cost(asg[0][t], asg[1][t]);
        const double moved = k == 0 ? pair_cost(asg[0][u], asg[1][t]) : pair_cost(asg[0][t], asg[1][u]);
        if (!std::isfinite(moved)) continue;
        const int a = tracks[t].id, b = tracks[u].id;
        const bool pro = moved < current;
        auto e = std::find_if(ev.begin(), ev.end(),
                              [&](const SwapEvidence& y) { return y.a == a && y.b == b && y.camera == x; });
        if (e == ev.end()) {
          // A vote against, with no evidence yet, would leave score 0: the same as no
          // entry (and the snapshot of every frame copies the entries).
          if (!pro) continue;
          ev.push_back(SwapEvidence{a, b, x, 0.0, n, {kPi, kPi}});
          e = ev.end() - 1;
        }
        e->score = options_.swap_repair_decay * e->score + (pro ? 1.0 : -1.0);
        e->score = std::max(e->score, 0.0);
        e->last_frame = n;
        if (e->score < options_.swap_repair_threshold) continue;
        repairs.push_back({TrackRepair::Kind::kTransfer, x, a, b});
        ev.erase(e);
        const int seg = asg[x][t];
        asg[x][u] = seg;
        asg[x][t] = -1;
        owner[x][seg] = u;
        exchange_history(x, t, u);
        // t's floor point came from the wrong pair (the two people are at one azimuth
        // of camera x only roughly: the rays met off both); it is unknown until t
        // is seen in both cameras again.
        TrackState& g = tracks[t];
        g.floor_frame = g.tri_frame = -1;
        g.velocity.setZero();
        g.filter = FloorFilter();
        break;  // t is seen in one camera now
      }
    }
  }

  // 6. Triangulation validity: the pair must meet in front of both cameras, near
  // where the person can have walked to.
  auto pair_valid = [&](const TrackState& tr, const PairCost& pc) {
    if (!options_.triangulation_check) return true;
    if (!std::isfinite(pc.total)) return false;
    if (tr.floor_frame < 0 || pc.tri.status != TriangulationStatus::kOk) return true;
    return (pc.tri.point - predicted_floor(tr)).norm() <= floor_slack(tr);
  };
  std::vector<const PairCost*> tri(nt, nullptr);
  std::vector<char> restart_floor(nt, 0);
  for (int t = 0; t < nt; ++t) {
    const int i = asg[0][t], j = asg[1][t];
    if (i < 0 || j < 0) continue;
    const PairCost& pc = M.pair(i, j);
    if (pair_valid(tracks[t], pc)) {
      tri[t] = &pc;
      continue;
    }
    // Drop the weaker observation: an adopted one first, then the costlier one.
    int drop;
    if (adopted[0][t] || adopted[1][t]) drop = adopted[0][t] ? 0 : 1;
    else if (locked[0][t] && locked[1][t]) continue;
    else if (locked[0][t]) drop = 1;
    else if (locked[1][t]) drop = 0;
    else drop = F[0](t, i) > F[1](t, j) ? 0 : 1;
    const int dropped = asg[drop][t];
    owner[drop][dropped] = -1;
    asg[drop][t] = -1;
    // Re-adoption (TrackerOptions::readopt_partner): the kept segment's inter-camera
    // partner, when free and valid, is the person in the dropped camera. Not the
    // segment just dropped: an adopted segment is that partner, and the check just
    // found its pair far from the track (TrackerOptions::readopt_not_dropped).
    if (!options_.readopt_partner || occluded(t, drop) || locked[drop][t]) continue;
    const int k = 1 - drop, mine = asg[k][t];
    const int partner = M.partner(k, mine);
    if (partner < 0 || owner[drop][partner] >= 0 || !reid_ok(t, drop, partner)) continue;
    if (options_.readopt_not_dropped && partner == dropped) continue;
    const PairCost& pp = M.pair_of(k, mine, partner);
    // A young track's floor point came from the pairing now in doubt: it restarts.
    const bool young = n - tracks[t].created <= options_.readopt_young_frames;
    if (!pair_valid(tracks[t], pp)) {
      if (!young || !std::isfinite(pp.total) || pp.tri.status != TriangulationStatus::kOk) continue;
      restart_floor[t] = 1;
    }
    asg[drop][t] = partner;
    owner[drop][partner] = t;
    adopted[drop][t] = 1;
    tri[t] = &pp;
  }

  // 6b. Merged segments (ours, docs/tracking.md "Merged segments"): when two people
  // stand at nearly the same azimuth of camera c their masks merge into one segment
  // (or the nearer hides the farther), and the segment shows the nearer person whole:
  // it has that person's height. Eq. 6's position terms cannot tell which track
  // the segment belongs to (the centroid lies between the people), the height can.
  // Candidates: the segment's owner and the tracks unseen in c this frame, each seen
  // in c within kMergedMaxGap frames and predicted inside the segment's width. If
  // the owner's predicted height misses the segment's by more than
  // kMergedHeightTolerance (relative) and by kMergedMinMissPx (or the mask noise, for
  // a steady owner: merged_noise_floor) and a candidate's is within it, the candidate
  // of the closest height takes the segment and the owner is unseen in c. A segment
  // nobody took goes to such a candidate when it is the only one of the segment's
  // height among two or more (the others missing by kMergedMinMissPx too). The change
  // must keep the winner's two-camera pair valid as step 6 judges it.
  if (options_.merged_segments && !options_.nearest_centroid_baseline) {
    // A height miss counts beyond mask noise only where it is also kMergedMinMissPx
    // (at 1920 columns; scaled with the width): far people are a few dozen pixels tall.
    const double min_px = kMergedMinMissPx * width / 1920.0;
    for (int c = 0; c < 2; ++c) {
      for (int s = 0; s < static_cast<int>(segs[c]->size()); ++s) {
        const SegmentFeatures& sf = (*segs[c])[s];
        if (!sf.stats.valid) continue;
        const int cur = owner[c][s];
        if (cur >= 0 && locked[c][cur]) continue;
        auto candidate = [&](int t) {
          const TrackState& tr = tracks[t];
          if (tr.floor_frame < 0 || tr.cam[c].frame1 < 0 || n - tr.cam[c].frame1 > kMergedMaxGap) return false;
          if (occluded(t, c) || locked[c][t] || !(preds[c][t].iota > 0)) return false;  // no prediction
          return CircularDistRad(sf.stats.theta, preds[c][t].theta) * width / kTwoPi <= 0.5 * sf.stats.width_px;
        };
        auto height_miss = [&](int t) { return std::fabs(preds[c][t].iota / sf.stats.iota - 1.0); };
        if (cur >= 0) {
          // The owner's own height noise in c can lower the floor (merged_noise_floor).
          const CameraTrackState& oc = tracks[cur].cam[c];
          const double owner_px = options_.merged_noise_floor && oc.iota_noise_n >= kMergedNoiseSamples &&
                                          height_miss(cur) > kMergedNoiseRatio * oc.iota_noise
                                      ? std::min(min_px, kMergedMaskNoisePx)
                                      : min_px;
          if (!candidate(cur) || height_miss(cur) <= kMergedHeightTolerance ||
              std::fabs(preds[c][cur].iota - sf.stats.iota) < owner_px)
            continue;
        }
        int win = -1, others = 0, fitting = 0;
        bool others_clear = true;  // every other candidate misses by min_px too
        for (int t = 0; t < nt; ++t) {
          if (asg[c][t] >= 0 || !candidate(t)) continue;
          ++others;
          if (height_miss(t) > kMergedHeightTolerance) {
            others_clear = others_clear && std::fabs(preds[c][t].iota - sf.stats.iota) >= min_px;
            continue;
          }
          ++fitting;
          if (win < 0 || height_miss(t) < height_miss(win)) win = t;
        }
        if (win < 0) continue;
        if (cur < 0 && (others < 2 || fitting != 1 || !others_clear)) continue;
        // The winner's pair with its other-camera segment must stay valid (step 6).
        const PairCost* pair = nullptr;
        const int j = asg[1 - c][win];
        if (j >= 0) {
          const PairCost& pc = M.pair_of(c, s, j);
          if (!pair_valid(tracks[win], pc)) continue;
          pair = &pc;
        }
        if (cur >= 0) {
          asg[c][cur] = -1;
          adopted[c][cur] = 0;
          tri[cur] = nullptr;
        }
        asg[c][win] = s;
        owner[c][s] = win;
        adopted[c][win] = 0;
        tri[win] = pair;
      }
    }
  }

  // 7a. Re-identification (ours): an inter-camera pair no track took goes to a lost
  // track (seen in neither camera this frame) that it looks like and that could have
  // walked to the pair's floor point since it was last placed; lowest total colour
  // cost first (optimal assignment).
  if (reid_on_) {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < static_cast<int>(segs[0]->size()); ++i) {
      const int j = M.a_to_b[i];
      if (j < 0 || owner[0][i] >= 0 || owner[1][j] >= 0) continue;
      if (!(*segs[0])[i].stats.valid || !(*segs[1])[j].stats.valid) continue;
      pairs.push_back({i, j});
    }
    std::vector<int> lost;
    for (int t = 0; t < nt; ++t) {
      if (asg[0][t] >= 0 || asg[1][t] >= 0 || locked[0][t] || locked[1][t]) continue;
      if (occluded(t, 0) || occluded(t, 1)) continue;  // the user says it is not there
      lost.push_back(t);
    }
    if (!pairs.empty() && !lost.empty()) {
      CostMatrix R(static_cast<int>(lost.size()), static_cast<int>(pairs.size()));
      for (size_t r = 0; r < lost.size(); ++r) {
        const int t = lost[r];
        const TrackState& tr = tracks[t];
        for (size_t k = 0; k < pairs.size(); ++k) {
          const auto [i, j] = pairs[k];
          const PairCost& pc = M.pair(i, j);
          if (tr.floor_frame >= 0 && pc.tri.status == TriangulationStatus::kOk) {
            const double reach = ts.triangulation_slack_m + ts.max_speed_mps * (n - tr.floor_frame) / options_.fps;
            if ((pc.tri.point - tr.floor).norm() > reach) continue;
          }
          const double ca = reid_cost(t, 0, i), cb = reid_cost(t, 1, j);
          if (std::isnan(ca) || std::isnan(cb)) continue;  // no colour: nothing to re-identify by
          const double cost = 0.5 * (ca + cb);
          if (cost > ts.reid_gate || !reid_ok(t, 0, i) || !reid_ok(t, 1, j)) continue;
          R(static_cast<int>(r), static_cast<int>(k)) = cost;
        }
      }
      const std::vector<int> a = SolveAssignment(R, 1e6);
      for (size_t r = 0; r < lost.size(); ++r) {
        if (a[r] < 0) continue;
        const int t = lost[r];
        const auto [i, j] = pairs[a[r]];
        asg[0][t] = i;
        asg[1][t] = j;
        owner[0][i] = owner[1][j] = t;
        tri[t] = &M.pair(i, j);
      }
    }
  }

  // 7. New people: inter-camera pairs of segments no track took.
  for (int i = 0; i < static_cast<int>(segs[0]->size()); ++i) {
    const int j = M.a_to_b[i];
    if (j < 0 || owner[0][i] >= 0 || owner[1][j] >= 0) continue;
    if (!(*segs[0])[i].stats.valid || !(*segs[1])[j].stats.valid) continue;
    TrackState t;
    t.id = state->next_id++;
    t.created = n;
    tracks.push_back(t);
    asg[0].push_back(i);
    asg[1].push_back(j);
    owner[0][i] = owner[1][j] = static_cast<int>(tracks.size()) - 1;
    tri.push_back(&M.pair(i, j));
  }

  // 7b. One-camera segments no track took (ours): first re-identify them with a
  // track this camera does not see now, that looks like them and could be there
  // (its floor point near the segment's ray, or a valid pair with the track's
  // segment in the other camera); the rest start tentative tracks.
  if (options_.single_camera_births && !options_.nearest_centroid_baseline) {
    for (int c = 0; c < 2; ++c) {
      std::vector<int> free_segs;
      for (int s = 0; s < static_cast<int>(segs[c]->size()); ++s)
        if (owner[c][s] < 0 && (*segs[c])[s].stats.valid) free_segs.push_back(s);
      if (free_segs.empty()) continue;
      std::vector<int> cand;
      for (int t = 0; t < nt; ++t)
        if (asg[c][t] < 0 && !locked[c][t] && !occluded(t, c)) cand.push_back(t);
      if (reid_on_ && !cand.empty()) {
        CostMatrix R(static_cast<int>(cand.size()), static_cast<int>(free_segs.size()));
        for (size_t r = 0; r < cand.size(); ++r) {
          const int t = cand[r];
          const TrackState& tr = tracks[t];
          for (size_t k = 0; k < free_segs.size(); ++k) {
            const int s = free_segs[k];
            const double cost = reid_cost(t, c, s);
            if (std::isnan(cost) || cost > ts.reid_gate || !reid_ok(t, c, s)) continue;
            const int other = asg[1 - c][t];
            if (other >= 0) {
              const PairCost& pc = M.pair_of(c, s, other);
              if (!std::isfinite(pc.total)) continue;
              if (tr.floor_frame >= 0 && pc.tri.status == TriangulationStatus::kOk) {
                if ((pc.tri.point - predicted_floor(tr)).norm() > floor_slack(tr)) continue;
              }
            } else if (tr.floor_frame >= 0) {
              const Eigen::Vector2d origin = cams_[c].position.head<2>();
              Eigen::Vector2d dir = cams_[c].AzimuthToWorldDirection((*segs[c])[s].stats.theta).head<2>();
              if (dir.norm() < 1e-9) continue;
              dir.normalize();
              const Eigen::Vector2d rel = tr.floor - origin;
              const double along = std::max(0.0, rel.dot(dir));
              const double off = (rel - along * dir).norm();
              const double reach = ts.triangulation_slack_m + ts.max_speed_mps * (n - tr.floor_frame) / options_.fps;
              if (off > reach) continue;
            } else if (tr.cam[c].frame1 < 0) {
              continue;  // never placed and never seen here: nothing says it could be there
            }
            R(static_cast<int>(r), static_cast<int>(k)) = cost;
          }
        }
        const std::vector<int> a = SolveAssignment(R, 1e6);
        for (size_t r = 0; r < cand.size(); ++r) {
          if (a[r] < 0) continue;
          const int t = cand[r], s = free_segs[a[r]];
          asg[c][t] = s;
          owner[c][s] = t;
          const int other = asg[1 - c][t];
          if (other >= 0) {
            const PairCost& pc = M.pair_of(c, s, other);
            if (std::isfinite(pc.total)) tri[t] = &pc;
          }
        }
      }
      for (int s : free_segs) {
        if (owner[c][s] >= 0) continue;
        TrackState t;
        t.id = state->next_id++;
        t.created = n;
        t.confirmed = false;
        tracks.push_back(t);
        asg[c].push_back(s);
        asg[1 - c].push_back(-1);
        owner[c][s] = static_cast<int>(tracks.size()) - 1;
        tri.push_back(nullptr);
      }
    }
  }

  // 8. State update and output.
  out->segment_person[0].assign(segs[0]->size(), -1);
  out->segment_person[1].assign(segs[1]->size(), -1);
  out->people.clear();
  out->repairs = std::move(repairs);
  for (int t = 0; t < static_cast<int>(tracks.size()); ++t) {
    TrackState& tr = tracks[t];
    const bool reset_first_any = std::any_of(fc.forced.begin(), fc.forced.end(), [&](const Forced& f) {
      return f.person == tr.id && f.reset_first;
    });
    // The cost terms of this association, from the state before it is updated.
    AssociationTerms terms;
    for (int c = 0; c < 2; ++c) {
      const int s = asg[c][t];
      if (s < 0 || t >= static_cast<int>(preds[c].size()) || options_.nearest_centroid_baseline) continue;
      const CameraTrackState& cs = tr.cam[c];
      const CameraTrackState& other = tr.cam[1 - c];
      if (cs.frame1 < 0 && other.frame1 < 0) continue;  // born this frame: nothing to compare
      const BandModel& prev = cs.last.empty() ? other.last : cs.last;
      const BandModel& first = cs.first.empty() ? other.first : cs.first;
      const TemporalCost tc =
          TemporalAssociationCost((*segs[c])[s], prev, first, preds[c][t], width, ts, options_.track_interp);
      terms.temporal[c] = tc.total;
      terms.app_prev[c] = tc.app_prev;
      terms.app_first[c] = tc.app_first;
      terms.height[c] = tc.d;
      terms.azimuth[c] = tc.a;
    }
    if (asg[0][t] >= 0 && asg[1][t] >= 0) {
      const PairCost& pc = M.pair(asg[0][t], asg[1][t]);
      if (std::isfinite(pc.total)) {
        terms.pair = pc.total;
        terms.pair_colour = pc.col.total();
        terms.pair_scale = pc.scale;
        terms.pair_height = pc.height;
        terms.pair_extent = pc.extent;
      }
    }
    bool seen = false;
    for (int c = 0; c < 2; ++c) {
      const int s = asg[c][t];
      if (s < 0) continue;
      const SegmentFeatures& sf = (*segs[c])[s];
      CameraTrackState& cs = tr.cam[c];
      // Velocity restart (TrackerOptions::restart_velocity): eq. 6's position part of
      // this sighting against the prediction, as the first pass judges it.
      bool jump = false;
      if (options_.restart_velocity && cs.frame1 >= 0 && terms.height[c] >= 0 && t < static_cast<int>(preds[c].size()))
        jump = (ts.phi_d * terms.height[c] + ts.phi_a * terms.azimuth[c]) / std::max(1.0, preds[c][t].widen) >
               ts.position_gate;
      cs.frame2 = cs.frame1;
      cs.theta2 = cs.theta1;
      cs.iota2 = cs.iota1;
      // Full height: the observed one unless the bottom ended clearly short of the
      // predicted full body while the top matched (legs hidden): then carry the
      // prediction.
      // (tracks born this frame have no prediction)
      const TemporalPrediction pr =
          t < static_cast<int>(preds[c].size()) ? preds[c][t] : TemporalPrediction{};
      double full = sf.stats.iota;
      if (pr.has_top) {
        const double bottom_pred = pr.top + pr.full_iota - 1.0;
        const bool cut = sf.stats.bottom_y < bottom_pred - 0.1 * pr.full_iota &&
                         std::fabs(sf.stats.top_y - pr.top) < 0.1 * pr.full_iota;
        if (cut) full = std::max(sf.stats.iota, pr.full_iota);
      }
      // The track's height noise in c (merged_noise_floor), from continuations only.
      if (!jump && pr.iota > 0 && cs.frame1 >= 0 && sf.stats.iota > 0) {
        const double r = std::fabs(sf.stats.iota / pr.iota - 1.0);
        cs.iota_noise = cs.iota_noise_n == 0 ? r : (1.0 - kHeightNoiseWeight) * cs.iota_noise + kHeightNoiseWeight * r;
        ++cs.iota_noise_n;
      }
      cs.top2 = cs.frame1 >= 0 ? cs.top1 : sf.stats.top_y;
      cs.full2 = cs.frame1 >= 0 ? cs.full1 : full;
      cs.top1 = sf.stats.top_y;
      cs.full1 = full;
      cs.frame1 = n;
      cs.theta1 = sf.stats.theta;
      cs.iota1 = sf.stats.iota;
      cs.dist1 = 0;
      if (jump) {
        cs.frame2 = -1;  // no velocity from a step that is not a continuation
        cs.top2 = cs.top1;
        cs.full2 = cs.full1;
      }
      if (!sf.app.empty()) {
        cs.last = BandModel::From(sf.app);
        if (cs.first.empty() || reset_first_any) {
          cs.first = cs.last;
          cs.first_app = std::make_shared<const Appearance>(sf.app);
        }
      }
      out->segment_person[c][s] = tr.id;
      seen = true;
    }
    if (!seen) continue;
    tr.last_seen = n;
    ++tr.sightings;
    // Floor position: triangulated when both cameras see the person, else on the
    // one observed ray (the floor filter's ray update; without it, the predicted
    // point dropped onto the ray).
    bool floor_valid = false;
    if (t < static_cast<int>(restart_floor.size()) && restart_floor[t]) {  // re-adoption of a young track
      tr.filter = FloorFilter{};
      tr.velocity = Eigen::Vector2d::Zero();
      tr.floor_frame = -1;  // no velocity from the old point either (without the filter)
    }
    if (t < static_cast<int>(tri.size()) && tri[t] && tri[t]->tri.status == TriangulationStatus::kOk) {
      const Eigen::Vector2d p = tri[t]->tri.point;
      if (options_.floor_filter) {
        if (tr.filter.initialised) tr.filter.Predict(n - tr.floor_frame, ffs);
        tr.filter.UpdatePoint(p, FloorPointCovariance(cams_[0].position.head<2>(), cams_[1].position.head<2>(), p,
                                                      ffs.azimuth_sd),
                              ffs);
        tr.velocity = tr.filter.velocity();
      } else if (tr.floor_frame >= 0 && n > tr.floor_frame) {
        Eigen::Vector2d v = (p - tr.floor) / (n - tr.floor_frame);
        const double vmax = ts.max_speed_mps / options_.fps;
        if (v.norm() > vmax) v *= vmax / v.norm();
        tr.velocity = 0.5 * tr.velocity + 0.5 * v;
      }
      // With the filter too, the floor point stays the triangulated point itself (the
      // filtered one tracked worse: synth seminar-room 85.3 vs 87.1 %, docs/tracking.md).
      tr.floor = p;
      tr.floor_frame = n;
      tr.tri_frame = n;
      floor_valid = true;
      tr.confirmed = true;
    } else if (tr.floor_frame >= 0) {
      const int c = asg[0][t] >= 0 ? 0 : 1;
      if (asg[c][t] >= 0) {
        const Eigen::Vector2d origin = cams_[c].position.head<2>();
        Eigen::Vector2d dir = cams_[c].AzimuthToWorldDirection((*segs[c])[asg[c][t]].stats.theta).head<2>();
        if (dir.norm() > 1e-9) {
          dir.normalize();
          if (options_.floor_filter && tr.filter.initialised) {
            tr.filter.Predict(n - tr.floor_frame, ffs);
            const double range = std::max(0.3, (tr.filter.position() - origin).norm());
            tr.filter.UpdateRay(origin, dir, range * ffs.azimuth_sd);
            tr.floor = tr.filter.position();
            tr.velocity = tr.filter.velocity();
          } else {
            const Eigen::Vector2d predicted = tr.floor + tr.velocity * std::min(n - tr.floor_frame, kFloorPredictFrames);
            const double along = std::max(0.3, (predicted - origin).dot(dir));
            tr.floor = origin + along * dir;
          }
          tr.floor_frame = n;
        }
      }
    }
    for (int c = 0; c < 2; ++c)
      if (asg[c][t] >= 0 && tr.floor_frame == n)
        tr.cam[c].dist1 = (tr.floor - cams_[c].position.head<2>()).norm();
    if (tr.sightings >= options_.confirm_frames) tr.confirmed = true;
    TrackedPerson person;
    person.id = tr.id;
    person.segment = {asg[0][t], asg[1][t]};
    person.floor = tr.floor;
    person.floor_valid = floor_valid;
    person.terms = terms;
    out->people.push_back(person);
  }
  // 8a. Co-sightings of two tracks this frame: in one camera (TrackState::seen_with,
  // for the duplicate merge), in both cameras each (TrackState::paired_with, for
  // consolidation).
  const bool note_seen = options_.merge_duplicates && !options_.nearest_centroid_baseline;
  for (int t = 0; t < static_cast<int>(tracks.size()); ++t)
    for (int u = t + 1; u < static_cast<int>(tracks.size()); ++u) {
      bool one = false, both = true;
      for (int c = 0; c < 2; ++c) {
        const bool here = asg[c][t] >= 0 && asg[c][u] >= 0;
        one = one || here;
        both = both && here;
      }
      if (note_seen && one) {
        AddOnce(&tracks[t].seen_with, tracks[u].id);
        AddOnce(&tracks[u].seen_with, tracks[t].id);
      }
      if (options_.consolidate_keeps_people && both) {
        AddOnce(&tracks[t].paired_with, tracks[u].id);
        AddOnce(&tracks[u].paired_with, tracks[t].id);
      }
    }
  // 8b. Duplicate merge (ours, TrackerOptions::merge_duplicates, docs/tracking.md
  // "Duplicate merge"): tracks seen in one camera together (8a) are different people.
  // Identities this frame's constraints name are never merged now, and kept for good
  // (TrackerState::user_named); only this frame's constraints and the state decide,
  // so an incremental re-track equals a full run.
  if (options_.merge_duplicates && !options_.nearest_centroid_baseline) {
    auto& named = state->user_named;
    for (const TrackState& tr : tracks)
      if (named_now(tr.id)) AddOnce(&named, tr.id);
    auto user_named = [&](const TrackState& tr) { return std::find(named.begin(), named.end(), tr.id) != named.end(); };
    for (int s = 0; s < static_cast<int>(tracks.size()); ++s) {
      TrackState& seen = tracks[s];
      if (seen.last_seen != n || seen.floor_frame != n || !seen.confirmed || named_now(seen.id)) continue;
      int best = -1;
      double best_d = kDuplicateFloorM;
      for (int d = 0; d < static_cast<int>(tracks.size()); ++d) {
        const TrackState& gone = tracks[d];
        if (d == s || gone.last_seen == n || gone.last_seen < n - kDuplicateRecentFrames || !gone.confirmed ||
            gone.floor_frame < 0 || named_now(gone.id) || (user_named(seen) && user_named(gone)))
          continue;
        auto saw = [](const TrackState& x, const TrackState& y) {
          return std::find(x.seen_with.begin(), x.seen_with.end(), y.id) != x.seen_with.end();
        };
        if (saw(seen, gone) || saw(gone, seen)) continue;
        const double dist = (predicted_floor(gone) - seen.floor).norm();
        if (dist <= best_d) {
          best_d = dist;
          best = d;
        }
      }
      if (best < 0) continue;
      TrackState& gone = tracks[best];
      // The older identity, unless the user named the other one.
      const bool keep_gone = user_named(gone) || (!user_named(seen) && gone.created < seen.created);
      const int keep_id = keep_gone ? gone.id : seen.id;
      const int drop_id = keep_id == seen.id ? gone.id : seen.id;
      if (keep_id != seen.id) {
        // The track seen now carries on with the older identity and first appearance.
        for (int c = 0; c < 2; ++c) {
          for (int& p : out->segment_person[c])
            if (p == seen.id) p = keep_id;
          if (!gone.cam[c].first.empty()) {
            seen.cam[c].first = gone.cam[c].first;
            seen.cam[c].first_app = gone.cam[c].first_app;
          }
        }
        for (TrackedPerson& p : out->people)
          if (p.id == seen.id) p.id = keep_id;
        seen.id = keep_id;
      }
      seen.created = std::min(seen.created, gone.created);
      for (int id : gone.seen_with) AddOnce(&seen.seen_with, id);
      for (int id : gone.paired_with) AddOnce(&seen.paired_with, id);
      seen.sightings += gone.sightings;
      for (TrackState& other : tracks) {
        for (int& id : other.seen_with)
          if (id == drop_id) id = keep_id;
        for (int& id : other.paired_with)
          if (id == drop_id) id = keep_id;
      }
      state->swaps.erase(std::remove_if(state->swaps.begin(), state->swaps.end(),
                                        [&](const SwapEvidence& e) {
                                          return e.a == keep_id || e.b == keep_id || e.a == drop_id ||
                                                 e.b == drop_id;
                                        }),
                         state->swaps.end());
      out->repairs.push_back({TrackRepair::Kind::kMerge, -1, keep_id, drop_id});
      tracks.erase(tracks.begin() + best);
      if (best < s) --s;
    }
  }
  std::sort(out->people.begin(), out->people.end(),
            [](const TrackedPerson& a, const TrackedPerson& b) { return a.id < b.id; });
  // 9. Retire people lost for too long (never those the user marked occluded now).
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                              [&](const TrackState& tr) {
                                const int since = n - std::max(tr.last_seen, tr.created);
                                const bool prot = std::find(fc.protected_people.begin(), fc.protected_people.end(),
                                                            tr.id) != fc.protected_people.end();
                                if (!tr.confirmed && !prot && since > options_.confirm_frames) return true;
                                return !prot && since > ts.max_lost_frames;
                              }),
               tracks.end());
}

}  // namespace panopose
