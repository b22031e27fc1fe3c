// Fitting in the GUI: the 3D skeleton fit (eq. 7) runs in the background on the
// tracker's association under the project's edits (joint fixes included), exactly as
// `panopose run` fits, on demand (Fit skeletons, Ctrl+F) and, once fit results are
// shown, again after every edit (ViewSettings::auto_refit). A re-fit resumes each
// person from the first frame its observations changed at (RefitPeople; the edit's
// frame at the earliest) when its bone lengths and psi did not change, else fits it
// in full; progress and cancel are per frame. Results reach AppState::tracking.fits
// only through SetFitsCommand, and are written to results.skeletons when the project
// has a file.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/fit/fit_results_io.h"
#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/tracker.h"
#include "ui/app_state.h"
#include "ui/command.h"
#include "ui/task_runner.h"

namespace panopose::ui {

// What a fit leaves for the next one to resume from: its observations, its fits
// (with the per-frame loop states) and the edit list it was fitted under.
struct FitBasis {
  std::vector<PersonObservations> observations;
  std::shared_ptr<const FitResults> fits;
  std::vector<Edit> edits;
};

// The fit of `panopose run`'s step 3: skeletons attached to segments, observations
// from the tracks (with the project's joint_fix edits), bone lengths and per-frame
// fit of every person. `progress(fraction, detail)` is called once before and then
// after every fitted frame (throttled to ~100 calls); returning false cancels
// (returns nullopt, within a frame). With `previous` (a fit of this project's rig
// and settings), people resume where their observations changed (same results as a
// full fit: RefitPersonFrom). `next` receives this fit's basis, `how` a one-line
// account (who resumed from which frame, who was refitted in full and why).
// Throws Error when no tracked person has a 2D skeleton.
std::optional<FitResults> FitFromTracks(
    const Project& project, const ProjectSegments& segments, const TrackResult& tracks,
    const std::function<bool(float, const std::string&)>& progress = {}, const FitBasis* previous = nullptr,
    FitBasis* next = nullptr, std::string* how = nullptr);

// Asks for a background fit (not undoable). Throws Error when there is nothing to fit.
class RequestFitCommand : public Command {
 public:
  std::string Name() const override { return "Fit skeletons"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }
};

// Installs fit results from a background task; ignored when the project changed.
class SetFitsCommand : public Command {
 public:
  SetFitsCommand(long generation, long edits_version, std::shared_ptr<const FitResults> fits,
                 std::string status)
      : generation_(generation),
        edits_version_(edits_version),
        fits_(std::move(fits)),
        status_(std::move(status)) {}
  std::string Name() const override { return "Fit result"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  long generation_, edits_version_;
  std::shared_ptr<const FitResults> fits_;
  std::string status_;
};

// Starts the "Fitting" task when asked (AppState::fit_requests) or, with
// `auto_refit`, when shown fits are older than the edit list; waits for the re-track
// of the current edits first. A newer request cancels an older fit.
class FitController {
 public:
  void Sync(const AppState& state, bool auto_refit, TaskRunner& tasks);
  bool Pending() const { return task_ != 0; }
  void WaitForJobs(TaskRunner& tasks);

 private:
  long generation_ = -1;
  long handled_requests_ = 0;
  long submitted_version_ = -1;
  int task_ = 0;
  // The last completed fit's basis (written by the task, read by the next one).
  struct BasisBox {
    std::mutex mutex;
    std::shared_ptr<const FitBasis> basis;
  };
  std::shared_ptr<BasisBox> basis_ = std::make_shared<BasisBox>();
};

}  // namespace panopose::ui
