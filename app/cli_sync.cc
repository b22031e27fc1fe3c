// `panopose sync <project>`: the automatic sync estimate of the project's first two
// videos by motion energy (engine/sync/motion_sync.h); `--apply` stores the
// proposed time_offset_frames of the second video in the project (atomic save).
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/core/error.h"
#include "engine/session/project.h"
#include "engine/sync/motion_sync.h"

namespace panopose::cli {
namespace {

struct SyncArgs {
  std::string project;
  int max_offset = 150;
  int max_frames = 0;
  bool apply = false, force = false;
};

int RunSync(const SyncArgs& a) {
  Project p = LoadProject(a.project);
  SyncOptions o;
  o.max_offset = a.max_offset;
  MotionEnergyOptions eo;
  eo.max_frames = a.max_frames;
  const ProjectSyncEstimate e =
      EstimateProjectSync(p, o, eo, [](double f, const std::string& detail) {
        std::fprintf(stderr, "\r  motion energy %3.0f%%  %-30s", 100 * f, detail.c_str());
        std::fflush(stderr);
        return true;
      });
  std::fprintf(stderr, "\n");
  const VideoSource* vb = p.VideoFor(e.camera_b);
  std::printf("%s vs %s: %s\n", e.camera_a.c_str(), e.camera_b.c_str(),
              e.estimate.Describe().c_str());
  std::printf("proposed time_offset_frames of %s: %d (now %d)\n", e.camera_b.c_str(),
              e.proposed_offset_b, vb ? vb->time_offset_frames : 0);
  if (!a.apply) return 0;
  if (!e.estimate.confident() && !a.force)
    throw Error(a.project +
                ": the estimate is not confident; not applied (use --force to apply it anyway)");
  for (VideoSource& v : p.videos)
    if (v.camera == e.camera_b) v.time_offset_frames = e.proposed_offset_b;
  SaveProject(&p, p.file);
  std::printf("applied: wrote %s\n", p.file.string().c_str());
  return 0;
}

}  // namespace

void RegisterSync(CLI::App& app, Registry& reg) {
  auto a = std::make_shared<SyncArgs>();
  CLI::App* sub = app.add_subcommand(
      "sync",
      "Estimate the sync offset of the project's two videos by motion energy (cross-correlation)");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--max-offset", a->max_offset, "Search offsets within +/- this many frames")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-frames", a->max_frames,
                  "Read at most this many frames of each video (0: all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--apply", a->apply,
                "Store the proposed offset of the second video in the project");
  sub->add_flag("--force", a->force, "With --apply: apply even a low-confidence estimate");
  reg.Add(sub, [a]() { return RunSync(*a); });
}

}  // namespace panopose::cli
