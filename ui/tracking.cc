#include "ui/tracking.h"

#include <chrono>
#include <set>
#include <system_error>
#include <thread>

#include "engine/session/result_paths.h"
#include "engine/core/error.h"
#include "engine/fit/fit_inputs.h"
#include "engine/track/track_project.h"

namespace panopose::ui {

std::shared_ptr<TrackingEngine> TrackingEngine::Load(const Project& project, TaskContext* ctx) {
  auto e = std::make_shared<TrackingEngine>();
  if (ctx) ctx->SetProgress(0.05f, "loading segments");
  auto segs = std::make_shared<ProjectSegments>(LoadProjectSegments(project));
  e->warnings_ = segs->warnings;
  if (ctx && ctx->Cancelled()) return nullptr;
  if (ctx) ctx->SetProgress(0.3f, "appearance features");
  e->features_ = ComputeProjectFeatures(project, *segs, &e->warnings_);
  if (ctx && ctx->Cancelled()) return nullptr;
  // Each skeleton goes to the segment holding it (as `panopose run` does before its
  // fit; the features above do not depend on it): the Player draws it in the
  // identity's colour, a joint drag knows whose joint it is, the fit finds it.
  for (int c = 0; c < 2; ++c) AttachPosesToSegments(&segs->detections[c]);
  if (ctx) ctx->SetProgress(0.9f, "tracking");
  const Rig& rig = project.rig;
  e->tracker_ = std::make_unique<Tracker>(rig.cameras[rig.Find(segs->cameras[0])],
                                          rig.cameras[rig.Find(segs->cameras[1])], &e->features_,
                                          TrackerOptionsFromProject(project));
  e->segments_ = std::move(segs);
  {
    // The same file `panopose fit` / `panopose run` write (the default when the
    // project names none).
    const auto file = SkeletonsResultPath(project);
    std::error_code ec;
    if (std::filesystem::exists(file, ec)) {
      try {
        e->fits_ = std::make_shared<const FitResults>(LoadFitResults(file));
      } catch (const Error& err) {
        e->warnings_.push_back(std::string("fitted skeletons not shown: ") + err.what());
      }
    }
  }
  if (!project.ground_truth.empty()) {
    // Ground-truth 3D skeletons for the 3D view (what `panopose eval` compares with).
    try {
      auto gt = std::make_shared<GroundTruth>(LoadGroundTruth(project));
      if (!gt->joints3d.empty()) e->ground_truth_ = std::move(gt);
    } catch (const Error& err) {
      e->warnings_.push_back(std::string("ground truth not shown: ") + err.what());
    }
  }
  return e;
}

std::optional<TrackResult> TrackingEngine::Update(const std::vector<Edit>& edits, TaskContext* ctx) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (ctx)
    tracker_->SetProgress([ctx, last = -1](int done, int total) mutable {
      // At most ~100 updates (each takes the context's lock).
      const int pct = 100 * done / std::max(1, total);
      if (pct != last) {
        last = pct;
        ctx->SetProgress(float(done) / std::max(1, total),
                         "frame " + std::to_string(done) + " of " + std::to_string(total));
      }
      return !ctx->Cancelled();
    });
  else
    tracker_->SetProgress({});
  if (!ran_) {
    tracker_->Run(edits);
    ran_ = true;
  } else {
    tracker_->Update(edits);
  }
  tracker_->SetProgress({});
  if (tracker_->cancelled()) return std::nullopt;
  return tracker_->result();
}

void SetTrackingCommand::Do(AppState& s) {
  if (!s.project || s.project_generation != generation_) return;  // stale
  if (engine_ && engine_ != s.tracking.engine) {  // a (re)load: the results file's fits
    s.tracking.segments = engine_->segments();
    s.tracking.fits = engine_->fits();
    s.tracking.ground_truth = engine_->ground_truth();
    s.tracking.fits_edits_version = edits_version_;
  }
  s.tracking.engine = engine_;
  s.tracking.result = result_;
  s.tracking.result_edits_version = edits_version_;
  s.tracking.error.clear();
  if (!status_.empty()) s.status = {status_, false};
}

void SetTrackingErrorCommand::Do(AppState& s) {
  if (!s.project || s.project_generation != generation_) return;
  s.tracking.error = error_;
  s.status = {"Tracking: " + error_, true};
}

std::string DescribeEdit(const Edit& e) {
  const std::string p = "P" + std::to_string(e.person);
  const std::string q = "P" + std::to_string(e.other_person);
  const std::string at = " at frame " + std::to_string(e.frame);
  const std::string seg = e.camera + " segment " + std::to_string(e.segment);
  switch (e.kind) {
    case EditKind::kSeed: return "Seed " + seg + at + " as " + p;
    case EditKind::kReassign: return "Reassign " + seg + " to " + p + " from frame " + std::to_string(e.frame);
    case EditKind::kSwap: return "Swap " + p + " and " + q + " from frame " + std::to_string(e.frame);
    case EditKind::kSplit: return "Split " + p + at + " into " + q;
    case EditKind::kMerge: return "Merge " + q + " into " + p + " from frame " + std::to_string(e.frame);
    case EditKind::kOccluded:
      return p + " occluded in frames " + std::to_string(e.frame) + "\xE2\x80\x93" + std::to_string(e.frame_end) +
             (e.camera.empty() ? "" : " (" + e.camera + ")");
    case EditKind::kJointFix:
      return (e.missing ? "Delete joint " : "Move joint ") + std::to_string(e.joint) + " of " + p + at;
    case EditKind::kPoseAttach:
      return "Attach " + e.camera + " skeleton" + at + " to " + p;
  }
  return "Edit";
}

std::string DescribeRepair(const TrackRepair& r, const std::array<std::string, 2>& cameras) {
  const std::string cam = r.camera >= 0 && r.camera < 2 && !cameras[r.camera].empty()
                              ? cameras[r.camera]
                              : "camera " + std::to_string(r.camera);
  const std::string a = "P" + std::to_string(r.a), b = "P" + std::to_string(r.b);
  const std::string kind = std::string(" (") + RepairKindName(r.kind) + ")";
  if (r.kind == TrackRepair::Kind::kMerge) return b + " was a duplicate of " + a + ": merged into " + a + kind;
  if (r.kind == TrackRepair::Kind::kSwap) return cam + ": " + a + " and " + b + " exchanged their segments" + kind;
  return cam + ": " + a + "'s segment went to " + b + kind;
}

int NextRepairFrame(const TrackResult& r, int frame, int dir) {
  const int n = static_cast<int>(r.frames.size());
  const int step = dir < 0 ? -1 : 1;
  for (int f = frame + step; f >= 0 && f < n; f += step)
    if (!r.frames[f].repairs.empty()) return f;
  return -1;
}

std::optional<Edit> EditFromSelection(EditKind kind, const AppState& s, const PlayerSettings& p) {
  const PlayerSelection& sel = p.selection;
  if (!s.project) return std::nullopt;
  Edit e;
  e.kind = kind;
  e.frame = s.frame;
  switch (kind) {
    case EditKind::kSeed:
    case EditKind::kReassign:
      if (!s.tracking.segments || sel.camera < 0 || sel.camera > 1 || sel.segment < 0 || sel.frame != s.frame ||
          p.target_person < 0)
        return std::nullopt;
      e.camera = s.tracking.segments->cameras[sel.camera];
      e.segment = sel.segment;
      e.person = p.target_person;
      return e;
    case EditKind::kSwap:
      if (sel.person < 0 || p.other_person < 0 || p.other_person == sel.person) return std::nullopt;
      e.person = sel.person;
      e.other_person = p.other_person;
      return e;
    case EditKind::kSplit:  // the selected person's track from here on becomes other_person
      if (sel.person < 0 || p.other_person < 0 || p.other_person == sel.person) return std::nullopt;
      e.person = sel.person;
      e.other_person = p.other_person;
      return e;
    case EditKind::kMerge:  // the selected person is target_person (from here on)
      if (sel.person < 0 || p.target_person < 0 || p.target_person == sel.person) return std::nullopt;
      e.person = p.target_person;
      e.other_person = sel.person;
      return e;
    case EditKind::kOccluded:
      if (sel.person < 0 || s.FrameCount() <= 0) return std::nullopt;
      e.person = sel.person;
      if (p.range.valid() && p.range.person == sel.person) {  // a range picked on the timeline
        e.frame = std::min(p.range.first, s.FrameCount() - 1);
        e.frame_end = std::min(p.range.last, s.FrameCount() - 1);
        return e;
      }
      e.frame_end = std::min(s.FrameCount() - 1, s.frame + std::max(1, p.occluded_frames) - 1);
      return e;
    default:
      return std::nullopt;
  }
}

std::string AddEditCommand::Name() const { return DescribeEdit(edit_); }

void AddEditCommand::Do(AppState& s) {
  if (!s.project) throw Error("no project open");
  if (s.project->frame_count > 0 && (edit_.frame < 0 || edit_.frame >= s.project->frame_count))
    throw Error("edit frame " + std::to_string(edit_.frame) + " is outside the project");
  s.project->edits.push_back(edit_);
  ++s.edits_version;
}

void AddEditCommand::Undo(AppState& s) {
  auto& edits = s.project->edits;
  for (auto it = edits.rbegin(); it != edits.rend(); ++it)
    if (*it == edit_) {
      edits.erase(std::next(it).base());
      break;
    }
  ++s.edits_version;
}


// What the features depend on besides the edits: a change (e.g. a video's sync offset)
// reloads the tracking.
std::string InputsKey(const Project& p) {
  std::string k;
  for (const auto& v : p.videos) k += v.camera + "|" + v.path.string() + "|" + std::to_string(v.time_offset_frames) + ";";
  for (const auto& d : p.detections) k += d.camera + "|" + ToString(d.format) + "|" + d.path.string() + ";";
  return k;
}

void TrackingController::Sync(const AppState& state, TaskRunner& tasks) {
  if (!tasks.Live(load_task_)) load_task_ = 0;
  if (!tasks.Live(track_task_)) track_task_ = 0;
  if (!state.project) return;
  const std::string key = InputsKey(*state.project);
  if (state.project_generation != generation_ || key != inputs_key_) {
    inputs_key_ = key;
    if (load_task_) tasks.Cancel(load_task_);
    if (track_task_) tasks.Cancel(track_task_);
    load_task_ = track_task_ = 0;
    generation_ = state.project_generation;
    submitted_version_ = state.edits_version;
    if (state.project->detections.empty()) return;  // nothing to track (e.g. a new project)
    const long gen = generation_, version = state.edits_version;
    load_task_ = tasks.Submit("Tracking", [project = *state.project, gen, version](TaskContext& ctx) -> CommandPtr {
      std::shared_ptr<TrackingEngine> engine;
      try {
        engine = TrackingEngine::Load(project, &ctx);
      } catch (const Error& e) {
        return std::make_unique<SetTrackingErrorCommand>(gen, e.what());
      }
      if (!engine) return nullptr;
      auto tracked = engine->Update(project.edits, &ctx);
      if (!tracked) return nullptr;  // cancelled
      auto result = std::make_shared<const TrackResult>(std::move(*tracked));
      std::set<int> ids;
      for (const auto& f : result->frames)
        for (const auto& p : f.people) ids.insert(p.id);
      ctx.SetProgress(1.f, "done");
      return std::make_unique<SetTrackingCommand>(
          gen, version, engine, result,
          "Tracked " + std::to_string(ids.size()) + " people over " + std::to_string(result->frames.size()) +
              " frames");
    });
    return;
  }
  if (load_task_ || !state.tracking.engine) return;
  if (state.edits_version == submitted_version_ || state.tracking.result_edits_version == state.edits_version)
    return;
  if (track_task_) tasks.Cancel(track_task_);  // its result is superseded
  submitted_version_ = state.edits_version;
  track_task_ = tasks.Submit(
      "Re-tracking", [engine = state.tracking.engine, edits = state.project->edits, gen = generation_,
                      version = state.edits_version](TaskContext& ctx) -> CommandPtr {
        auto tracked = engine->Update(edits, &ctx);
        if (!tracked || ctx.Cancelled()) return nullptr;
        auto result = std::make_shared<const TrackResult>(std::move(*tracked));
        ctx.SetProgress(1.f, "done");
        return std::make_unique<SetTrackingCommand>(gen, version, engine, result, "Re-tracked after the edit");
      });
}

void TrackingController::WaitForJobs(TaskRunner& tasks) {
  while (tasks.Live(load_task_) || tasks.Live(track_task_))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  load_task_ = track_task_ = 0;
}

}  // namespace panopose::ui
