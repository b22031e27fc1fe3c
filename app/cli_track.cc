// `panopose track`, `panopose eval` (tracking) and `panopose bench track`.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "app/cli.h"
#include "engine/session/result_paths.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/eval/track_metrics.h"
#include "engine/session/project.h"
#include "engine/track/synthetic_bed.h"
#include "engine/track/track_project.h"
#include "engine/track/track_variants.h"

namespace panopose::cli {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<int> ParseIntList(const std::string& s) {
  std::vector<int> out;
  for (const std::string& item : SplitCommas(s)) out.push_back(std::stoi(item));
  return out;
}

TrackEvalInput BedEval(const BedSequence& seq, const TrackResult& result, int jump_min_frames) {
  TrackEvalInput in;
  in.jump_min_frames = jump_min_frames;
  in.cameras = {seq.detections[0].camera, seq.detections[1].camera};
  in.frames.resize(2);
  for (int c = 0; c < 2; ++c)
    for (size_t n = 0; n < result.frames.size(); ++n)
      in.frames[c].push_back({seq.truth[c][n].segment_person, result.frames[n].segment_person[c],
                              seq.truth[c][n].visible});
  return in;
}

// A bed preset at the bench's length and image size.
BedScene SizedBedPreset(const std::string& name, uint64_t seed, int frames, int width) {
  BedScene scene = MakeBedPreset(name, seed);
  scene.frames = frames;
  scene.rig.width = width;
  scene.rig.height = width / 2;
  return scene;
}

// One tracker variant on a rendered bed sequence (its options returned in *used).
TrackResult RunBedVariant(const BedScene& scene, const BedSequence& seq, const std::string& variant,
                          TrackerOptions* used = nullptr) {
  TrackerOptions o;
  o.fps = scene.fps;
  ApplyTrackerVariant(variant, &o);
  const auto inputs = seq.rig.InputCameras();
  Tracker t(seq.rig.cameras[inputs[0]], seq.rig.cameras[inputs[1]], &seq.features, o);
  if (used) *used = o;
  return t.Run({});
}

// `bench track --trace PRESET`: two variants on one bed preset, person by person.
// Each person's main track per variant is the track that holds the person's
// segments most often; a person-frame is wrong where the person's segment is not
// on its main track, or the main track holds a segment while the person has none.
// Prints every frame and camera where either variant is wrong, then the totals:
// what a developer reads to see where an option gains or loses on the bed.
int BenchTrackTrace(const std::string& preset, int frames, int width, const std::vector<std::string>& variants,
                    uint64_t seed, int from, int to) {
  if (variants.size() != 2)
    throw Error("bench track --trace: give exactly two --variants to compare (e.g. ours,no-app-prev)");
  const BedScene scene = SizedBedPreset(preset, seed, frames, width);
  const BedSequence seq = RenderBed(scene);
  const std::array<TrackResult, 2> res = {RunBedVariant(scene, seq, variants[0]),
                                          RunBedVariant(scene, seq, variants[1])};
  const int np = static_cast<int>(scene.people.size());
  std::array<std::vector<int>, 2> main_track;
  for (int k = 0; k < 2; ++k) {
    for (int p = 0; p < np; ++p) {
      std::map<int, int> count;
      for (int n = 0; n < scene.frames; ++n)
        for (int c = 0; c < 2; ++c) {
          const auto& gt = seq.truth[c][n].segment_person;
          const auto& got = res[k].frames[n].segment_person[c];
          for (size_t s = 0; s < gt.size() && s < got.size(); ++s)
            if (gt[s] == scene.people[p].id && got[s] >= 0) ++count[got[s]];
        }
      int best = -1, most = 0;
      for (const auto& [id, m] : count)
        if (m > most) most = m, best = id;
      main_track[k].push_back(best);
    }
  }
  std::printf("trace of bed preset %s, seed %llu, %d frames at %d columns: A = %s, B = %s\n", preset.c_str(),
              static_cast<unsigned long long>(seed), scene.frames, width, variants[0].c_str(), variants[1].c_str());
  for (int k = 0; k < 2; ++k) {
    std::printf("main tracks %c:", k == 0 ? 'A' : 'B');
    for (int p = 0; p < np; ++p) std::printf(" person %d = track %d", scene.people[p].id, main_track[k][p]);
    std::printf("\n");
  }
  std::printf("frame camera: person[segment A-track B-track] for every person; ! marks a wrong one\n");
  std::array<int, 2> wrong{0, 0};
  for (int n = 0; n < scene.frames; ++n)
    for (int c = 0; c < 2; ++c) {
      const auto& gt = seq.truth[c][n].segment_person;
      std::string line;
      bool show = false;
      for (int p = 0; p < np; ++p) {
        int seg = -1;
        for (size_t s = 0; s < gt.size(); ++s)
          if (gt[s] == scene.people[p].id) seg = static_cast<int>(s);
        std::string cell;
        for (int k = 0; k < 2; ++k) {
          const auto& got = res[k].frames[n].segment_person[c];
          const int on = seg >= 0 && seg < static_cast<int>(got.size()) ? got[seg] : -1;
          const bool main_elsewhere = std::find(got.begin(), got.end(), main_track[k][p]) != got.end();
          const bool ok = seg >= 0 ? on == main_track[k][p] : !main_elsewhere;
          if (!ok) ++wrong[k];
          if (!ok && n >= from && n <= to) show = true;
          cell += " " + std::string(ok ? "" : "!") + (seg >= 0 ? std::to_string(on) : "-");
        }
        line += " " + std::to_string(scene.people[p].id) + "[" + (seg >= 0 ? std::to_string(seg) : "-") + cell + "]";
      }
      if (show) std::printf("%d %s:%s\n", n, seq.detections[c].camera.c_str(), line.c_str());
    }
  std::printf("wrong person-frames: A (%s) %d, B (%s) %d of %d\n", variants[0].c_str(), wrong[0],
              variants[1].c_str(), wrong[1], 2 * np * scene.frames);
  return 0;
}

int BenchTrack(const std::string& people_list, int frames, int width, bool presets,
               const std::string& variants_list, uint64_t seed) {
  const auto people = ParseIntList(people_list);
  if (presets) {
    const std::vector<std::string> variants =
        variants_list == "all" ? TrackerVariantNames() : SplitCommas(variants_list);
    std::printf("| preset | variant | accuracy %% | jumps | MOTA %% | IDF1 %% | IDSW |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& name : BedPresetNames()) {
      const BedScene scene = SizedBedPreset(name, seed, frames, width);
      const BedSequence seq = RenderBed(scene);
      for (const std::string& v : variants) {
        TrackerOptions o;
        const TrackResult result = RunBedVariant(scene, seq, v, &o);
        const TrackEvalReport r = EvaluateTracking(BedEval(seq, result, o.track.jump_min_frames));
        std::printf("| %s | %s | %.1f | %d | %.1f | %.1f | %d |\n", name.c_str(), v.c_str(),
                    100 * r.combined.accuracy, r.combined.jumps, 100 * r.combined.mota, 100 * r.combined.idf1,
                    r.combined.id_switches);
        std::fflush(stdout);
      }
    }
    return 0;
  }
  std::printf("| people | frames | segments/frame | tracking ms/frame | features ms/frame | accuracy %% | IDF1 %% |\n"
              "|---|---|---|---|---|---|---|\n");
  for (int n : people) {
    const BedScene scene = SizedBedPreset("crowd-" + std::to_string(n), seed, frames, width);
    BedRenderOptions ro;
    ro.compute_features = false;
    ro.keep_images = false;
    // Features: timed on their own (segmentation itself is excluded).
    BedSequence seq = RenderBed(scene, ro);
    double feat_ms = 0;
    int segments = 0;
    {
      BedScene short_scene = scene;
      short_scene.frames = std::min(frames, 30);
      BedRenderOptions keep;
      keep.compute_features = false;
      keep.keep_images = true;
      const BedSequence imgs = RenderBed(short_scene, keep);
      const auto t0 = Clock::now();
      for (int c = 0; c < 2; ++c)
        for (int f = 0; f < short_scene.frames; ++f)
          ComputeFrameFeatures(imgs.images[c][f], imgs.detections[c].frames[f], AppearanceSettings{});
      feat_ms = Ms(t0, Clock::now()) / short_scene.frames;
    }
    ro.compute_features = true;
    seq = RenderBed(scene, ro);
    for (int c = 0; c < 2; ++c)
      for (const auto& f : seq.features.cam[c]) segments += static_cast<int>(f.size());
    const auto inputs = seq.rig.InputCameras();
    TrackerOptions o;
    Tracker t(seq.rig.cameras[inputs[0]], seq.rig.cameras[inputs[1]], &seq.features, o);
    t.Run({});  // warm-up
    const int reps = 3;
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) t.Run({});
    const double track_ms = Ms(t0, Clock::now()) / (reps * frames);
    const TrackEvalReport rep = EvaluateTracking(BedEval(seq, t.result(), o.track.jump_min_frames));
    std::printf("| %d | %d | %.1f | %.3f | %.2f | %.1f | %.1f |\n", n, frames, segments / (2.0 * frames), track_ms,
                feat_ms, 100 * rep.combined.accuracy, 100 * rep.combined.idf1);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

void RegisterTrack(CLI::App& app, Registry& reg) {
  struct Args {
    std::string project, out, mot_dir, variant = "ours";
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("track", "Track people across both cameras; writes tracks JSON and MOT CSVs");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--out", a->out, "Tracks file (default: the project's results.tracks, else results/tracks.json)");
  sub->add_option("--mot-dir", a->mot_dir, "Directory for per-camera MOTChallenge CSVs (default: beside --out)");
  sub->add_option("--variant", a->variant, "Tracker variant: ours, baseline-nearest-centroid, no-<term>, literal-<term>");
  sub->add_flag("--quiet", a->quiet, "Print nothing but errors");
  reg.Add(sub, [a]() {
    const Project p = LoadProject(a->project);
    const auto t0 = Clock::now();
    const ProjectSegments segs = LoadProjectSegments(p);
    std::vector<std::string> warnings = segs.warnings;
    const SequenceFeatures features = ComputeProjectFeatures(p, segs, &warnings);
    const auto t1 = Clock::now();
    TrackerOptions o = TrackerOptionsFromProject(p);
    ApplyTrackerVariant(a->variant, &o);
    const Rig& rig = p.rig;
    Tracker tracker(rig.cameras[rig.Find(segs.cameras[0])], rig.cameras[rig.Find(segs.cameras[1])], &features, o);
    const TrackResult& result = tracker.Run(p.edits);
    const auto t2 = Clock::now();
    const fs::path out = a->out.empty() ? TracksResultPath(p) : fs::path(a->out);
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    WriteTracks(out, segs.cameras, result);
    const fs::path mot = a->mot_dir.empty() ? out.parent_path() : fs::path(a->mot_dir);
    if (!mot.empty()) fs::create_directories(mot);
    for (int c = 0; c < 2; ++c)
      WriteFileAtomic(mot / (segs.cameras[c] + ".mot.txt"), TracksToMotCsv(segs.detections[c], result, c));
    if (!a->quiet) {
      for (const auto& w : warnings) std::cerr << "panopose: warning: " << w << "\n";
      std::set<int> ids;
      for (const auto& f : result.frames)
        for (const auto& q : f.people) ids.insert(q.id);
      std::printf("tracked %zu people over %d frames (%s); features %.1f ms/frame, tracking %.3f ms/frame\n",
                  ids.size(), segs.frame_count(), a->variant.c_str(), Ms(t0, t1) / std::max(1, segs.frame_count()),
                  Ms(t1, t2) / std::max(1, segs.frame_count()));
      const ReidCalibration& rc = tracker.reid_calibration();
      if (o.reid && !o.nearest_centroid_baseline)
        std::printf("re-identification by colour: %s (separation %.2f over %d same / %d different pairs; on at >= 0.8)\n",
                    rc.informative ? "on" : "off, colour does not separate these people", rc.separation,
                    rc.same_pairs, rc.different_pairs);
      // The identity changes the tracker made on its own: where a user should check.
      std::string repairs;
      int n_repairs = 0;
      for (size_t n = 0; n < result.frames.size(); ++n)
        for (const TrackRepair& r : result.frames[n].repairs) {
          if (++n_repairs > 8) continue;
          char line[160];
          if (r.kind == TrackRepair::Kind::kMerge)
            std::snprintf(line, sizeof line, "%s frame %zu merge: %d <- %d", n_repairs > 1 ? "," : "", n, r.a, r.b);
          else
            std::snprintf(line, sizeof line, "%s frame %zu %s %s: %d %s %d", n_repairs > 1 ? "," : "", n,
                          segs.cameras[r.camera].c_str(), RepairKindName(r.kind), r.a,
                          r.kind == TrackRepair::Kind::kSwap ? "<->" : "->", r.b);
          repairs += line;
        }
      if (n_repairs > 0)
        std::printf("automatic identity repairs: %d (%s%s)\n", n_repairs, repairs.c_str() + 1,
                    n_repairs > 8 ? ", ..." : "");
      std::printf("wrote %s and %s/<camera>.mot.txt\n", out.string().c_str(), mot.string().c_str());
    }
    return 0;
  });

  struct BenchArgs {
    std::string people = "2,4,6,8,16", variants = "ours,baseline-nearest-centroid";
    int frames = 300, width = 1920;
    bool presets = false;
    uint64_t seed = 1;
    std::string trace;
    int from = 0, to = 1 << 30;
  };
  auto b = std::make_shared<BenchArgs>();
  CLI::App* bench = BenchCommand(app)->add_subcommand(
      "track", "Tracking ms/frame for crowds of 2..16 people on the built-in synthetic bed (segmentation excluded); "
               "--presets prints accuracy tables of tracker variants instead");
  bench->add_option("--people", b->people, "Comma-separated crowd sizes");
  bench->add_option("--frames", b->frames, "Frames per scene")->check(CLI::PositiveNumber);
  bench->add_option("--width", b->width, "Equirect width (height = width / 2)")->check(CLI::Range(64, 8192));
  bench->add_flag("--presets", b->presets, "Accuracy of --variants on every bed preset");
  bench->add_option("--variants", b->variants, "Comma-separated tracker variants, or 'all'");
  bench->add_option("--seed", b->seed, "Scene seed");
  bench->add_option("--trace", b->trace,
                    "Trace two --variants on this bed preset: every frame where a person is on the wrong track");
  bench->add_option("--from", b->from, "With --trace: first frame printed");
  bench->add_option("--to", b->to, "With --trace: last frame printed");
  reg.Add(bench, [b]() {
    if (!b->trace.empty())
      return BenchTrackTrace(b->trace, b->frames, b->width, SplitCommas(b->variants), b->seed, b->from, b->to);
    return BenchTrack(b->people, b->frames, b->width, b->presets, b->variants, b->seed);
  });
}

}  // namespace panopose::cli
