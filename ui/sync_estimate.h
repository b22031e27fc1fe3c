// The Project tab's "Estimate sync from motion" button: the motion-energy estimate
// (engine/sync/motion_sync.h) of the first two videos on a worker, then a question
// proposing the second video's offset; "Apply" emits the undoable
// SetVideoOffsetCommand (the tracking then reloads).
#pragma once

#include <string>

#include "engine/sync/motion_sync.h"
#include "ui/command.h"
#include "ui/task_runner.h"

namespace panopose::ui {

struct AppState;

// Shows the estimate and offers to apply it; ignored when the project changed.
class ProposeSyncCommand : public Command {
 public:
  ProposeSyncCommand(long generation, ProjectSyncEstimate estimate)
      : generation_(generation), estimate_(std::move(estimate)) {}
  std::string Name() const override { return "Sync estimate"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  long generation_;
  ProjectSyncEstimate estimate_;
};

// Submits the "Estimating sync" task (progress per frame read, Cancel stops it).
int SubmitSyncEstimate(TaskRunner& tasks, const AppState& state, const SyncOptions& options = {});

}  // namespace panopose::ui
