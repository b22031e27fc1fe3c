#include "ui/fitting.h"

#include <algorithm>
#include <climits>
#include <chrono>
#include <thread>

#include "engine/core/error.h"
#include "engine/fit/fit_inputs.h"
#include "engine/session/result_paths.h"
#include "engine/session/settings.h"

namespace panopose::ui {

std::optional<FitResults> FitFromTracks(
    const Project& project, const ProjectSegments& segments, const TrackResult& tracks,
    const std::function<bool(float, const std::string&)>& progress, const FitBasis* previous, FitBasis* next,
    std::string* how) {
  ProjectSegments segs = segments;  // AttachPosesToSegments moves skeletons into segments
  for (int c = 0; c < 2; ++c) AttachPosesToSegments(&segs.detections[c]);
  LoadedObservations obs = ObservationsFromTracks(project.rig, segs, tracks, &project.edits);
  if (obs.people.empty())
    throw Error((project.file.empty() ? project.name : project.file.string()) +
                ": no tracked person has a 2D skeleton; nothing to fit");
  FitOptions options = FitOptions::FromSettings(project.settings);
  options.keep_loop_states = true;  // for the next re-fit's resume
  FitResults out;
  out.fps = project.fps;
  out.settings = SettingsToJson(project.settings)["fit"];
  if (progress && !progress(0.f, "starting")) return std::nullopt;
  std::vector<PersonRefitRequest> requests;
  if (previous && previous->fits)
    requests = ResumeRequests(previous->observations, previous->fits->people, obs.people);
  int last_pct = -1;
  RefitPeopleResult r = RefitPeople(project.rig, obs.people, options, requests, 0, [&](long done, long total) {
    if (!progress) return true;
    const int pct = static_cast<int>(100 * done / std::max(1L, total));
    if (pct == last_pct && done < total) return true;
    last_pct = pct;
    return progress(float(done) / std::max(1L, total),
                    "frame " + std::to_string(done) + " of " + std::to_string(total) + " (all people)");
  });
  if (r.cancelled) return std::nullopt;
  out.people = std::move(r.people);
  if (how) {
    int resumed = 0, unchanged = 0, earliest = INT_MAX;
    std::string full;
    for (size_t i = 0; i < r.info.size(); ++i) {
      const RefitInfo& in = r.info[i];
      const int nf = static_cast<int>(obs.people[i].frames.size());
      if (in.resumed && in.from_frame >= nf) ++unchanged;
      else if (in.resumed) ++resumed, earliest = std::min(earliest, in.from_frame);
      else full += (full.empty() ? "" : "; ") + ("P" + std::to_string(obs.people[i].person_id) + ": " + in.why_full);
    }
    if (!previous || !previous->fits) {
      *how = "over the whole sequence";
    } else {
      const int edit = EarliestEditDifference(previous->edits, project.edits);
      *how = std::to_string(resumed) + " resumed" +
             (resumed ? " from frame " + std::to_string(earliest) + " on" : std::string()) +
             (edit != INT_MAX ? " (edit at frame " + std::to_string(edit) + ")" : std::string()) + ", " +
             std::to_string(unchanged) + " unchanged, " +
             std::to_string(static_cast<int>(r.info.size()) - resumed - unchanged) + " in full" +
             (full.empty() ? std::string() : " (" + full + ")");
    }
  }
  if (progress && !progress(1.f, "done")) return std::nullopt;
  if (next) {
    next->observations = std::move(obs.people);
    next->edits = project.edits;
    next->fits = nullptr;  // the caller shares the results it installs
  }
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
    basis_ = std::make_shared<BasisBox>();  // a fit of another project is no basis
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
      [project = *s.project, segments = t.segments, tracks = t.result, gen, version,
       box = basis_](TaskContext& ctx) -> CommandPtr {
        std::shared_ptr<const FitBasis> previous;
        {
          std::lock_guard<std::mutex> lock(box->mutex);
          previous = box->basis;
        }
        auto next = std::make_shared<FitBasis>();
        std::string how;
        auto fits = FitFromTracks(
            project, *segments, *tracks,
            [&](float f, const std::string& detail) {
              ctx.SetProgress(f, detail);
              return !ctx.Cancelled();
            },
            previous.get(), next.get(), &how);
        if (!fits) return nullptr;
        std::string where;
        if (!project.file.empty()) {
          const auto file = SkeletonsResultPath(project);
          if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
          SaveFitResults(*fits, file);
          where = "; wrote " + file.string();
        }
        const std::string status = "Fitted " + std::to_string(fits->people.size()) + " people " + how + where;
        auto shared = std::make_shared<const FitResults>(std::move(*fits));
        next->fits = shared;
        {
          std::lock_guard<std::mutex> lock(box->mutex);
          box->basis = std::move(next);
        }
        return std::make_unique<SetFitsCommand>(gen, version, shared, status);
      });
}

void FitController::WaitForJobs(TaskRunner& tasks) {
  while (tasks.Live(task_)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  task_ = 0;
}

}  // namespace panopose::ui
