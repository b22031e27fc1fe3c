#include "engine/eval/track_metrics.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "engine/core/error.h"
#include "engine/match/assignment.h"

namespace panopose {
namespace {

enum class State { kSkip, kRight, kWrong };

int SegmentOf(const TrackEvalFrame& f, int person) {
  for (size_t s = 0; s < f.segment_gt.size(); ++s)
    if (f.segment_gt[s] == person) return static_cast<int>(s);
  return -1;
}
int SegmentOfTrack(const TrackEvalFrame& f, int track) {
  if (track < 0) return -1;
  for (size_t s = 0; s < f.segment_track.size(); ++s)
    if (f.segment_track[s] == track) return static_cast<int>(s);
  return -1;
}

// Jumps: runs of more than `min_frames` wrong frames; skipped frames neither
// extend nor end a run.
int CountJumps(const std::vector<State>& states, int min_frames) {
  int jumps = 0, run = 0;
  bool counted = false;
  for (State s : states) {
    if (s == State::kSkip) continue;
    if (s == State::kWrong) {
      ++run;
      if (run > min_frames && !counted) ++jumps, counted = true;
    } else {
      run = 0;
      counted = false;
    }
  }
  return jumps;
}

}  // namespace

TrackEvalReport EvaluateTracking(const TrackEvalInput& in) {
  const int nc = static_cast<int>(in.frames.size());
  if (nc == 0) throw Error("tracking evaluation: no cameras");
  if (static_cast<int>(in.cameras.size()) != nc) throw Error("tracking evaluation: camera names and frames differ");
  const int nf = static_cast<int>(in.frames[0].size());
  for (int c = 0; c < nc; ++c) {
    if (static_cast<int>(in.frames[c].size()) != nf)
      throw Error("tracking evaluation: camera '" + in.cameras[c] + "' has " +
                  std::to_string(in.frames[c].size()) + " frames, camera '" + in.cameras[0] + "' has " +
                  std::to_string(nf));
    for (int n = 0; n < nf; ++n)
      if (in.frames[c][n].segment_gt.size() != in.frames[c][n].segment_track.size())
        throw Error("tracking evaluation: camera '" + in.cameras[c] + "' frame " + std::to_string(n) +
                    ": ground truth labels " + std::to_string(in.frames[c][n].segment_gt.size()) +
                    " segments but the tracks " + std::to_string(in.frames[c][n].segment_track.size()));
  }
  TrackEvalReport r;
  r.cameras = in.cameras;
  r.per_camera.resize(nc);
  // People: everyone ground truth mentions.
  std::set<int> people_set;
  for (const auto& cam : in.frames)
    for (const auto& f : cam) {
      for (int p : f.visible) people_set.insert(p);
      for (int p : f.segment_gt)
        if (p >= 0) people_set.insert(p);
    }
  // Seed mapping: the track on the person at the first frame where the person is
  // detected with a track, and that track is on no other person in any camera (a
  // user seeds a person they can single out: where one track holds two people, as
  // when a segment merged them, there is nothing to click). When there is no such
  // frame, the first detected frame's track.
  auto shared_track = [&](int n, int p, int k) {
    for (int c = 0; c < nc; ++c) {
      const TrackEvalFrame& f = in.frames[c][n];
      for (size_t s = 0; s < f.segment_track.size(); ++s)
        if (f.segment_track[s] == k && f.segment_gt[s] >= 0 && f.segment_gt[s] != p) return true;
    }
    return false;
  };
  for (int p : people_set) {
    PersonTrackMetrics pm;
    pm.person = p;
    int first = -1;
    for (int n = 0; n < nf && pm.track < 0; ++n)
      for (int c = 0; c < nc && pm.track < 0; ++c) {
        const int s = SegmentOf(in.frames[c][n], p);
        if (s < 0 || in.frames[c][n].segment_track[s] < 0) continue;
        const int k = in.frames[c][n].segment_track[s];
        if (first < 0) first = k;
        if (!shared_track(n, p, k)) pm.track = k;
      }
    if (pm.track < 0) pm.track = first;
    std::vector<std::vector<State>> states(nc + 1, std::vector<State>(nf, State::kSkip));
    std::vector<int> positive(nc + 1, 0);
    pm.negative_ranges.assign(nc + 1, {});
    auto mark_negative = [&](int c, int n) {
      auto& ranges = pm.negative_ranges[c];
      if (!ranges.empty() && ranges.back().second == n - 1)
        ranges.back().second = n;
      else
        ranges.emplace_back(n, n);
    };
    for (int n = 0; n < nf; ++n) {
      bool all_pos = true, any_visible = false, any_wrong = false;
      for (int c = 0; c < nc; ++c) {
        const TrackEvalFrame& f = in.frames[c][n];
        const int mine = SegmentOf(f, p);
        const int on = SegmentOfTrack(f, pm.track);
        const bool pos = mine >= 0 ? on == mine : on < 0;
        positive[c] += pos;
        if (!pos) mark_negative(c, n);
        all_pos = all_pos && pos;
        State st = State::kSkip;
        if (mine >= 0) {
          any_visible = true;
          st = (on >= 0 && on != mine && f.segment_gt[on] >= 0) ? State::kWrong : State::kRight;
          if (on >= 0 && on != mine && f.segment_gt[on] < 0) st = State::kWrong;
        }
        states[c][n] = st;
        any_wrong = any_wrong || st == State::kWrong;
      }
      positive[nc] += all_pos;
      if (!all_pos) mark_negative(nc, n);
      states[nc][n] = !any_visible ? State::kSkip : (any_wrong ? State::kWrong : State::kRight);
    }
    for (int c = 0; c <= nc; ++c) {
      pm.accuracy.push_back(nf > 0 ? double(positive[c]) / nf : 1.0);
      pm.jumps.push_back(CountJumps(states[c], in.jump_min_frames));
      TrackMetrics& m = c < nc ? r.per_camera[c] : r.combined;
      m.positive_frames += positive[c];
      m.person_frames += nf;
      m.jumps += pm.jumps.back();
    }
    r.people.push_back(pm);
  }
  // CLEAR-MOT and identity metrics.
  std::map<int, int> track_index, person_index;
  for (int p : people_set) person_index.emplace(p, static_cast<int>(person_index.size()));
  for (const auto& cam : in.frames)
    for (const auto& f : cam)
      for (int k : f.segment_track)
        if (k >= 0) track_index.emplace(k, static_cast<int>(track_index.size()));
  const int np = static_cast<int>(person_index.size()), nk = static_cast<int>(track_index.size());
  std::vector<std::vector<double>> co_all(np, std::vector<double>(nk, 0));
  for (int c = 0; c <= nc; ++c) {
    TrackMetrics& m = c < nc ? r.per_camera[c] : r.combined;
    if (c < nc) {
      std::vector<std::vector<double>> co(np, std::vector<double>(nk, 0));
      std::map<int, int> last_track;
      for (int n = 0; n < nf; ++n) {
        const TrackEvalFrame& f = in.frames[c][n];
        std::set<int> matched;
        m.gt_objects += static_cast<int>(f.visible.size());
        for (size_t s = 0; s < f.segment_track.size(); ++s) {
          const int k = f.segment_track[s];
          if (k < 0) continue;
          ++m.hypotheses;
          const int p = f.segment_gt[s];
          const bool vis = p >= 0 && std::find(f.visible.begin(), f.visible.end(), p) != f.visible.end();
          if (!vis || matched.count(p)) {
            ++m.false_positives;
            continue;
          }
          matched.insert(p);
          co[person_index[p]][track_index[k]] += 1;
          auto it = last_track.find(p);
          if (it != last_track.end() && it->second != k) ++m.id_switches;
          last_track[p] = k;
        }
        m.misses += static_cast<int>(f.visible.size() - matched.size());
      }
      for (int i = 0; i < np; ++i)
        for (int j = 0; j < nk; ++j) co_all[i][j] += co[i][j];
      CostMatrix cost(np, nk);
      for (int i = 0; i < np; ++i)
        for (int j = 0; j < nk; ++j) cost(i, j) = co[i][j] > 0 ? -co[i][j] : kForbidden;
      const auto a = SolveAssignment(cost, 0.5);
      double idtp = 0;
      for (int i = 0; i < np; ++i)
        if (a[i] >= 0) idtp += co[i][a[i]];
      m.idf1 = (m.gt_objects + m.hypotheses) > 0 ? 2 * idtp / (m.gt_objects + m.hypotheses) : 1.0;
      r.combined.gt_objects += m.gt_objects;
      r.combined.hypotheses += m.hypotheses;
      r.combined.false_positives += m.false_positives;
      r.combined.misses += m.misses;
      r.combined.id_switches += m.id_switches;
    } else {
      CostMatrix cost(np, nk);
      for (int i = 0; i < np; ++i)
        for (int j = 0; j < nk; ++j) cost(i, j) = co_all[i][j] > 0 ? -co_all[i][j] : kForbidden;
      const auto a = SolveAssignment(cost, 0.5);
      double idtp = 0;
      for (int i = 0; i < np; ++i)
        if (a[i] >= 0) idtp += co_all[i][a[i]];
      m.idf1 = (m.gt_objects + m.hypotheses) > 0 ? 2 * idtp / (m.gt_objects + m.hypotheses) : 1.0;
    }
    m.mota = m.gt_objects > 0 ? 1.0 - double(m.misses + m.false_positives + m.id_switches) / m.gt_objects : 1.0;
    m.accuracy = m.person_frames > 0 ? double(m.positive_frames) / m.person_frames : 1.0;
  }
  return r;
}

Json TrackEvalReportToJson(const TrackEvalReport& r) {
  auto metrics = [](const TrackMetrics& m) {
    Json j;
    j["accuracy"] = m.accuracy;
    j["positive_frames"] = m.positive_frames;
    j["person_frames"] = m.person_frames;
    j["jumps"] = m.jumps;
    j["mota"] = m.mota;
    j["idf1"] = m.idf1;
    j["id_switches"] = m.id_switches;
    j["false_positives"] = m.false_positives;
    j["misses"] = m.misses;
    j["gt_objects"] = m.gt_objects;
    j["hypotheses"] = m.hypotheses;
    return j;
  };
  Json j;
  j["cameras"] = Json::object();
  for (size_t c = 0; c < r.cameras.size(); ++c) j["cameras"][r.cameras[c]] = metrics(r.per_camera[c]);
  j["combined"] = metrics(r.combined);
  j["people"] = Json::array();
  for (const auto& p : r.people) {
    Json q;
    q["person"] = p.person;
    q["track"] = p.track;
    q["accuracy"] = p.accuracy;
    q["jumps"] = p.jumps;
    q["negative_frames"] = Json::array();
    for (const auto& ranges : p.negative_ranges) {
      Json rj = Json::array();
      for (const auto& [a, b] : ranges) rj.push_back(Json::array({a, b}));
      q["negative_frames"].push_back(rj);
    }
    j["people"].push_back(q);
  }
  return j;
}

std::string FormatTrackEvalTable(const TrackEvalReport& r) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %9s %6s %7s %7s %6s %6s %6s\n", "camera", "accuracy", "jumps",
                "MOTA", "IDF1", "IDSW", "FP", "FN");
  os << line;
  auto row = [&](const std::string& name, const TrackMetrics& m) {
    std::snprintf(line, sizeof line, "%-12s %8.2f%% %6d %6.2f%% %6.2f%% %6d %6d %6d\n", name.c_str(),
                  100 * m.accuracy, m.jumps, 100 * m.mota, 100 * m.idf1, m.id_switches, m.false_positives,
                  m.misses);
    os << line;
  };
  for (size_t c = 0; c < r.cameras.size(); ++c) row(r.cameras[c], r.per_camera[c]);
  row("combined", r.combined);
  return os.str();
}

double MaskIoU(const WrappedMask& a, const WrappedMask& b) {
  const int area_a = a.Area(), area_b = b.Area();
  if (area_a == 0 || area_b == 0) return 0.0;
  const WrappedMask& small = area_a <= area_b ? a : b;
  const WrappedMask& big = area_a <= area_b ? b : a;
  int inter = 0;
  for (int v = 0; v < small.crop.rows; ++v)
    for (int u = 0; u < small.crop.cols; ++u)
      if (small.crop(v, u) && big.Contains(small.x0 + u, small.y0 + v)) ++inter;
  return double(inter) / (area_a + area_b - inter);
}

std::vector<int> LabelSegmentsByIoU(const std::vector<Segment>& segments,
                                    const std::vector<std::pair<int, WrappedMask>>& truth, double min_iou) {
  const int ns = static_cast<int>(segments.size()), nt = static_cast<int>(truth.size());
  CostMatrix cost(ns, nt);
  for (int s = 0; s < ns; ++s)
    for (int t = 0; t < nt; ++t) {
      const double iou = MaskIoU(segments[s].mask, truth[t].second);
      if (iou >= min_iou) cost(s, t) = 1.0 - iou;
    }
  const auto a = SolveAssignment(cost, 1.5);
  std::vector<int> out(ns, -1);
  for (int s = 0; s < ns; ++s)
    if (a[s] >= 0) out[s] = truth[a[s]].first;
  return out;
}

std::string FormatNegativeFrames(const TrackEvalReport& r, int max_ranges) {
  std::ostringstream os;
  for (const auto& p : r.people) {
    if (p.negative_ranges.empty() || p.negative_ranges.back().empty()) continue;
    const auto& ranges = p.negative_ranges.back();
    int frames = 0;
    for (const auto& [a, b] : ranges) frames += b - a + 1;
    const int nr = static_cast<int>(ranges.size());
    os << "person " << p.person << " (track " << p.track << "): " << frames << " negative frame"
       << (frames == 1 ? "" : "s") << " in " << nr << " range" << (nr == 1 ? "" : "s");
    for (int k = 0; k < nr && k < max_ranges; ++k) {
      os << (k ? ", " : ": ") << ranges[k].first;
      if (ranges[k].second > ranges[k].first) os << "-" << ranges[k].second;
    }
    if (nr > max_ranges && max_ranges > 0) os << ", ...";
    os << "\n";
  }
  return os.str();
}

}  // namespace panopose
