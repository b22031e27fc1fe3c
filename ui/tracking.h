// Tracking in the GUI: the project's segments and the tracker live in a
// TrackingEngine built by a background task when a project opens; every change of the
// edit list re-tracks in the background from the earliest changed frame
// (Tracker::Update). Results reach AppState::tracking only through commands.
// Edits themselves are undoable commands on Project::edits (AddEditCommand).
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/fit/fit_results_io.h"
#include "engine/io/segments_project.h"
#include "engine/match/segment_features.h"
#include "engine/session/project.h"
#include "engine/track/tracker.h"
#include "ui/app_state.h"
#include "ui/command.h"
#include "ui/task_runner.h"

namespace panopose::ui {

// Segments, features and the tracker of one project. Thread-safe: Update locks.
class TrackingEngine {
 public:
  // Loads segments and computes features (reads the videos for colour), as
  // `panopose track` does. Throws Error (e.g. a project without segment sources).
  // Returns null when cancelled between stages.
  static std::shared_ptr<TrackingEngine> Load(const Project& project, TaskContext* ctx);

  std::shared_ptr<const ProjectSegments> segments() const { return segments_; }
  // Tracks under `edits` (re-tracking from the earliest frame where they differ from
  // the previous call). Throws Error for an invalid edit. With `ctx`, reports
  // per-frame progress and stops when it is cancelled (returns nullopt; the next
  // call finishes the stopped frames).
  std::optional<TrackResult> Update(const std::vector<Edit>& edits, TaskContext* ctx = nullptr);
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The fitted skeletons of results.skeletons (null when the project has none).
  std::shared_ptr<const FitResults> fits() const { return fits_; }
  // The project's ground truth with its 3D joints (null when it has none).
  std::shared_ptr<const GroundTruth> ground_truth() const { return ground_truth_; }

 private:
  std::shared_ptr<const ProjectSegments> segments_;
  SequenceFeatures features_;
  std::unique_ptr<Tracker> tracker_;
  bool ran_ = false;
  std::mutex mutex_;
  std::vector<std::string> warnings_;
  std::shared_ptr<const FitResults> fits_;
  std::shared_ptr<const GroundTruth> ground_truth_;
};

// Installs a tracking result (from a background task). Ignored when the project it
// was computed for is no longer open. Not undoable.
class SetTrackingCommand : public Command {
 public:
  SetTrackingCommand(long generation, long edits_version, std::shared_ptr<TrackingEngine> engine,
                     std::shared_ptr<const TrackResult> result, std::string status)
      : generation_(generation), edits_version_(edits_version), engine_(std::move(engine)),
        result_(std::move(result)), status_(std::move(status)) {}
  std::string Name() const override { return "Tracking result"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  long generation_, edits_version_;
  std::shared_ptr<TrackingEngine> engine_;
  std::shared_ptr<const TrackResult> result_;
  std::string status_;
};

// Records that tracking is unavailable for this project (e.g. no segments).
class SetTrackingErrorCommand : public Command {
 public:
  SetTrackingErrorCommand(long generation, std::string error)
      : generation_(generation), error_(std::move(error)) {}
  std::string Name() const override { return "Tracking unavailable"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  long generation_;
  std::string error_;
};

// Appends one edit to the project's edit list (undo removes it).
class AddEditCommand : public Command {
 public:
  explicit AddEditCommand(Edit edit) : edit_(std::move(edit)) {}
  std::string Name() const override;
  void Do(AppState& s) override;
  void Undo(AppState& s) override;
  const Edit& edit() const { return edit_; }

 private:
  Edit edit_;
};

// The edit the Player's edit bar makes of `kind` from the current selection and its
// id fields (seed/reassign: the selected segment becomes P = target_person from the
// current frame; swap: the selected person and other_person from the current frame;
// split: the selected person's track from here on becomes other_person; merge: the
// selected person is target_person from here on; occluded: the selected person over
// the timeline range picked for them, else over the next occluded_frames frames).
// Empty when the selection does not allow it.
std::optional<Edit> EditFromSelection(EditKind kind, const AppState& state, const PlayerSettings& player);

// A human description of an edit, e.g. "Seed cam_a segment 2 at frame 41 as P3".
std::string DescribeEdit(const Edit& e);

// A human description of an automatic identity repair (TrackFrame::repairs), e.g.
// "cam_b: P4's segment went to P1 (transfer)"; `cameras` names the tracked cameras
// (ProjectSegments::cameras; "camera k" when empty).
std::string DescribeRepair(const TrackRepair& r, const std::array<std::string, 2>& cameras);

// The nearest frame after (dir > 0) or before (dir < 0) `frame` at which the tracker
// made an automatic identity repair; -1 when there is none that way.
int NextRepairFrame(const TrackResult& r, int frame, int dir);

// Starts the background jobs that keep AppState::tracking current: the first load
// when a project opens, a re-track whenever the edit list changed. Call once per
// frame on the UI thread (it reads the state; the jobs return commands).
class TrackingController {
 public:
  void Sync(const AppState& state, TaskRunner& tasks);
  bool Pending() const { return load_task_ != 0 || track_task_ != 0; }
  // Blocks until this controller's jobs finished (deterministic mode: screenshots and
  // tests see the tracking of the frame they capture).
  void WaitForJobs(TaskRunner& tasks);

 private:
  long generation_ = -1;         // project generation the jobs were started for
  std::string inputs_key_;       // videos (with sync offsets) and detections loaded
  long submitted_version_ = -1;  // edits version of the last re-track job
  int load_task_ = 0, track_task_ = 0;
};

}  // namespace panopose::ui
