// `panopose run <project>`: the whole headless pipeline in one command.
//   1. detection, only when the project has no detections and the built-in
//      detector's model files are installed (engine/detect/detect_job.h);
//   2. tracking (engine/track/track_project.h): results.tracks + MOT CSVs;
//   3. fitting with the tracker's person association (fit_inputs.h,
//      ObservationsFromTracks): results.skeletons, and --export files.
// Progress goes to stderr, the summary to stdout.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/session/result_paths.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/paths.h"
#include "engine/detect/detect_job.h"
#include "engine/detect/model_files.h"
#include "engine/fit/fit_inputs.h"
#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/track_project.h"

namespace panopose::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Secs(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct RunArgs {
  std::string project, export_dir;
  int threads = 0;
  bool quiet = false;
  std::vector<std::string> overrides;  // --set key=value (FitOptions)
};

int RunPipeline(const RunArgs& a) {
  Project project = LoadProject(a.project);
  // The fit's options first, so that a bad --set fails before any work is done.
  FitOptions options = FitOptions::FromSettings(project.settings);
  for (const std::string& kv : a.overrides) ApplyFitOverride(kv, &options);
  options.Check();
  auto say = [&](const char* fmt, auto... args) {
    if (a.quiet) return;
    std::fprintf(stderr, fmt, args...);
    std::fflush(stderr);
  };
  const auto t0 = Clock::now();

  // 1. Detection.
  if (project.detections.empty()) {
    const fs::path model = BlazePoseModelPath(CacheDir(), BlazePoseVariant::kFull);
    if (!fs::exists(model))
      throw Error(a.project + ": the project has no detections and the built-in detector is not installed (" +
                  model.string() + " is missing). " + FetchModelsHint());
    say("run [1/3] detect: %s\n", project.name.c_str());
    DetectJobOptions o;
    RunDetectJob(&project, o, [&](const DetectProgress& p) {
      say("\r  detect %s: %d/%d frames   ", p.camera.c_str(), p.done, p.total);
      if (p.done == p.total) say("\n");
    });
  } else {
    say("run [1/3] detect: skipped, the project has %zu detection source(s)\n", project.detections.size());
  }
  const auto t1 = Clock::now();

  // 2. Tracking.
  say("run [2/3] track: loading segments\n");
  ProjectSegments segs = LoadProjectSegments(project);
  std::vector<std::string> warnings = segs.warnings;
  const SequenceFeatures features = ComputeProjectFeatures(project, segs, &warnings);
  const Rig& rig = project.rig;
  Tracker tracker(rig.cameras[rig.Find(segs.cameras[0])], rig.cameras[rig.Find(segs.cameras[1])], &features,
                  TrackerOptionsFromProject(project));
  const TrackResult& tracks = tracker.Run(project.edits);
  const fs::path tracks_file = TracksResultPath(project);
  if (tracks_file.has_parent_path()) fs::create_directories(tracks_file.parent_path());
  WriteTracks(tracks_file, segs.cameras, tracks);
  for (int c = 0; c < 2; ++c)
    WriteFileAtomic(tracks_file.parent_path() / (segs.cameras[c] + ".mot.txt"),
                    TracksToMotCsv(segs.detections[c], tracks, c));
  if (!a.quiet)
    for (const auto& w : warnings) std::cerr << "panopose: warning: " << w << "\n";
  const auto t2 = Clock::now();
  say("run [2/3] track: %d frames, wrote %s\n", segs.frame_count(), tracks_file.string().c_str());

  // 3. Fitting with the tracker's association.
  int attached = 0;
  for (int c = 0; c < 2; ++c) attached += AttachPosesToSegments(&segs.detections[c]);
  const LoadedObservations obs = ObservationsFromTracks(rig, segs, tracks, &project.edits);
  if (obs.people.empty()) throw Error(a.project + ": no tracked person has a 2D skeleton; nothing to fit");
  say("run [3/3] fit: %zu tracked people (%d skeletons attached to segments)\n", obs.people.size(), attached);
  const std::vector<PersonFit> fits = FitPeople(rig, obs.people, options, a.threads, [&](int done, int total) {
    say("\r  fit: %d/%d people   ", done, total);
    if (done == total) say("\n");
  });
  const fs::path skel_file = WriteFitOutputs(project, fits, a.export_dir, a.overrides);
  const auto t3 = Clock::now();

  if (!a.quiet) {
    for (const PersonFit& p : fits)
      std::printf("  person %d: fitted %d, single view %d, coasting %d, missing %d%s\n", p.person_id, p.summary.fitted,
                  p.summary.single_view, p.summary.coasting, p.summary.missing,
                  p.summary.monocular ? "; one camera only (depth from the floor)" : "");
    std::printf("run: detect %.1f s, track %.1f s, fit %.1f s; wrote %s, %s", Secs(t0, t1), Secs(t1, t2),
                Secs(t2, t3), tracks_file.string().c_str(), skel_file.string().c_str());
    if (!a.export_dir.empty()) std::printf(", exports in %s", project.Resolve(a.export_dir).string().c_str());
    std::printf("\n");
  }
  return 0;
}

}  // namespace

void RegisterRun(CLI::App& app, Registry& reg) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "Whole headless pipeline: detect (when the project has no detections), track, fit; writes every result");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--threads", a->threads, "Fitting threads across people (0: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--export", a->export_dir, "Also write BVH, CSV, JSON and TRC per person into this directory");
  sub->add_option("--set", a->overrides, "Override a fit option, key=value (repeatable; as `fit --set`)");
  sub->add_flag("--quiet", a->quiet, "Print nothing but errors");
  reg.Add(sub, [a]() { return RunPipeline(*a); });
}

}  // namespace panopose::cli
