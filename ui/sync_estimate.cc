#include "ui/sync_estimate.h"

#include "engine/core/error.h"
#include "ui/app_commands.h"
#include "ui/app_state.h"

namespace panopose::ui {

void ProposeSyncCommand::Do(AppState& s) {
  if (!s.project || s.project_generation != generation_) return;
  const ProjectSyncEstimate e = estimate_;
  const VideoSource* vb = s.project->VideoFor(e.camera_b);
  const int now = vb ? vb->time_offset_frames : 0;
  PendingConfirm c;
  c.title = "Sync estimate (motion energy)";
  c.text =
      e.camera_a + " vs " + e.camera_b + ": " + e.estimate.Describe() +
      "\nSet the sync offset of " + e.camera_b + " to " + std::to_string(e.proposed_offset_b) +
      " frames (now " + std::to_string(now) + ")?" +
      (e.estimate.confident() ? "" : "\nThe estimate is not confident: check it in the Player.");
  c.accept_label = "Apply";
  c.offer_save = false;
  c.on_discard = [e] {
    return std::make_unique<SetVideoOffsetCommand>(e.camera_b, e.proposed_offset_b);
  };
  s.confirm = std::move(c);
  s.status = {"Sync estimate: " + e.estimate.Describe(), false};
}

int SubmitSyncEstimate(TaskRunner& tasks, const AppState& s, const SyncOptions& options) {
  if (!s.project) throw Error("no project open");
  return tasks.Submit(
      "Estimating sync",
      [project = *s.project, gen = s.project_generation, options](TaskContext& ctx) -> CommandPtr {
        ProjectSyncEstimate e;
        try {
          e = EstimateProjectSync(project, options, {}, [&](double f, const std::string& detail) {
            ctx.SetProgress(static_cast<float>(f), detail);
            return !ctx.Cancelled();
          });
        } catch (const Error&) {
          if (ctx.Cancelled()) return nullptr;
          throw;
        }
        return std::make_unique<ProposeSyncCommand>(gen, e);
      });
}

}  // namespace panopose::ui
