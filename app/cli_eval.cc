// `panopose eval`: scores a project's tracks against ground truth masks.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/session/result_paths.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/eval/track_ground_truth.h"
#include "engine/session/project.h"
#include "engine/track/track_project.h"

namespace panopose::cli {
namespace fs = std::filesystem;

void RegisterEval(CLI::App& app, Registry& reg) {
  struct Args {
    std::string project, gt, tracks, out;
    TrackGroundTruthOptions labels;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("eval", "Score tracks against ground truth: accuracy, jumps, MOTA, IDF1, ID switches");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--gt", a->gt, "Ground-truth directory (default: the project's ground_truth)");
  sub->add_option("--tracks", a->tracks, "Tracks file (default: as 'panopose track' writes it)");
  sub->add_option("--out", a->out, "JSON report (default: track_eval.json beside the tracks)");
  sub->add_option("--min-iou", a->labels.min_iou,
                  "A segment is a person's when its mask and the person's ground-truth mask overlap with at "
                  "least this IoU (default 0.5; small people's masks may need less, docs/tracking.md)")
      ->check(CLI::Range(0.01, 1.0));
  sub->add_option("--min-visible-px", a->labels.min_visible_px,
                  "A ground-truth person with fewer mask pixels counts as not visible (default 60)")
      ->check(CLI::NonNegativeNumber);
  reg.Add(sub, [a]() {
    const Project p = LoadProject(a->project);
    fs::path gt = a->gt.empty() ? p.ground_truth : fs::path(a->gt);
    if (gt.empty()) throw Error("no ground truth: pass --gt DIR or set ground_truth in the project");
    if (a->gt.empty()) gt = p.Resolve(gt);
    fs::path tracks = a->tracks.empty()
                          ? TracksResultPath(p)
                          : fs::path(a->tracks);
    if (!fs::exists(tracks)) throw Error("no tracks file " + tracks.string() + ": run 'panopose track' first");
    const TracksFile tf = ReadTracks(tracks);
    const ProjectSegments segs = LoadProjectSegments(p);
    if (tf.cameras != segs.cameras)
      throw Error("tracks file " + tracks.string() + " is for cameras '" + tf.cameras[0] + "', '" + tf.cameras[1] +
                  "' but the project tracks '" + segs.cameras[0] + "', '" + segs.cameras[1] + "'");
    const TrackEvalInput in = BuildTrackEvalInput(gt, segs, tf.result, p.settings.track.jump_min_frames, a->labels);
    const TrackEvalReport report = EvaluateTracking(in);
    const fs::path out = a->out.empty() ? tracks.parent_path() / "track_eval.json" : fs::path(a->out);
    WriteFileAtomic(out, TrackEvalReportToJson(report).dump(2) + "\n");
    std::cout << FormatTrackEvalTable(report);
    std::cout << FormatNegativeFrames(report);
    std::cout << "wrote " << out.string() << "\n";
    return 0;
  });
}

}  // namespace panopose::cli
