#include "ui/fitting.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "engine/core/error.h"
#include "engine/fit/fit_inputs.h"
#include "engine/session/result_paths.h"
#include "engine/session/settings.h"

namespace panopose::ui {

std::optional<FitResults> FitFromTracks(
    const Project& project, const ProjectSegments& segments, const TrackResult& tracks,
    const std::function<bool(float, const std::string&)>& progress) {
  ProjectSegments segs = segments;  // AttachPosesToSegments moves skeletons into segments
  for (int c = 0; c < 2; ++c) AttachPosesToSegments(&segs.detections[c]);
  const LoadedObservations obs = ObservationsFromTracks(project.rig, segs, tracks, &project.edits);
  if (obs.people.empty())
    throw Error((project.file.empty() ? project.name : project.file.string()) +
                ": no tracked person has a 2D skeleton; nothing to fit");
  const FitOptions options = FitOptions::FromSettings(project.settings);
  FitResults out;
  out.fps = project.fps;
  out.settings = SettingsToJson(project.settings)["fit"];
  // Groups of one person per core: FitPeople's results do not depend on how people
  // are grouped, and a cancel takes effect between groups.
  const int total = static_cast<int>(obs.people.size());
  const int group = std::max(1u, std::thread::hardware_concurrency());
  for (int first = 0; first < total; first += group) {
    if (progress && !progress(float(first) / total, "person " + std::to_string(first + 1) + " of " +
                                                        std::to_string(total)))
      return std::nullopt;
    const std::vector<PersonObservations> part(obs.people.begin() + first,
                                               obs.people.begin() + std::min(total, first + group));
    for (PersonFit& f : FitPeople(project.rig, part, options, 0))
      out.people.push_back(std::move(f));
  }
  if (progress && !progress(1.f, "done")) return std::nullopt;
  return out;
}

void RequestFitCommand::Do(AppState& s) {
  if (!s.project) throw Error("Fit skeletons: no project open");
  if (!s.tracking.error.empty())
    throw Error("Fit skeletons: no tracking (" + s.tracking.error + ")");
  if (s.project->detections.empty()) throw Error("Fit skeletons: the project has no detections");
  ++s.fit_requests;
}

void SetFitsCommand::Do(AppState& s) {
  if (!s.project || s.project_generation != generation_) return;
  s.tracking.fits = fits_;
  s.tracking.fits_edits_version = edits_version_;
  if (!status_.empty()) s.status = {status_, false};
}


void FitController::Sync(const AppState& s, bool auto_refit, TaskRunner& tasks) {
  if (!tasks.Live(task_)) task_ = 0;
  if (!s.project) return;
  if (s.project_generation != generation_) {
    if (task_) tasks.Cancel(task_);
    task_ = 0;
    generation_ = s.project_generation;
    handled_requests_ = s.fit_requests;
    submitted_version_ = -1;
    return;
  }
  const TrackingData& t = s.tracking;
  const bool requested = s.fit_requests != handled_requests_;
  const bool stale = auto_refit && t.fits && t.fits_edits_version != s.edits_version &&
                     submitted_version_ != s.edits_version;
  if (!requested && !stale) return;
  if (!t.Current(s.edits_version) || !t.engine || !t.segments) return;  // after the re-track
  handled_requests_ = s.fit_requests;
  if (task_) tasks.Cancel(task_);  // superseded
  submitted_version_ = s.edits_version;
  const long gen = generation_, version = s.edits_version;
  task_ = tasks.Submit(
      "Fitting",
      [project = *s.project, segments = t.segments, tracks = t.result, gen,
       version](TaskContext& ctx) -> CommandPtr {
        auto fits =
            FitFromTracks(project, *segments, *tracks, [&](float f, const std::string& detail) {
              ctx.SetProgress(f, detail);
              return !ctx.Cancelled();
            });
        if (!fits) return nullptr;
        std::string where;
        if (!project.file.empty()) {
          const auto file = SkeletonsResultPath(project);
          if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
          SaveFitResults(*fits, file);
          where = "; wrote " + file.string();
        }
        const std::string status = "Fitted " + std::to_string(fits->people.size()) +
                                   " people over the whole sequence" + where;
        return std::make_unique<SetFitsCommand>(
            gen, version, std::make_shared<const FitResults>(std::move(*fits)), status);
      });
}

void FitController::WaitForJobs(TaskRunner& tasks) {
  while (tasks.Live(task_)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  task_ = 0;
}

}  // namespace panopose::ui
