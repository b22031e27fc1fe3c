#include "ui/app_commands.h"

#include <algorithm>

#include "engine/core/error.h"
#include "engine/session/project.h"
#include "ui/app_state.h"
#include "ui/autosave.h"
#include "ui/recent_files.h"

namespace panopose::ui {
namespace fs = std::filesystem;
namespace {

// True when the command may go ahead; otherwise opens the confirm dialog, whose
// "Discard" re-issues the command forced.
bool ConfirmDiscard(AppState& s, bool force, const std::string& what,
                    std::function<CommandPtr()> forced) {
  if (force || !s.Dirty()) return true;
  s.confirm = PendingConfirm{
      "\"" + s.project->name + "\" has unsaved changes.\n" + what + " anyway and lose them?",
      std::move(forced)};
  return false;
}

void Remember(AppState& s, const fs::path& file) {
  AddRecentFile(&s.recent, file);
  SaveRecentFiles(s.config_dir, s.recent);
}

}  // namespace

void AdoptOpenedProject(AppState& s, Project project, const fs::path& file) {
  s.project = std::move(project);
  ++s.project_generation;
  s.tracking = {};
  s.history.Clear();
  s.frame = 0;
  s.confirm.reset();
  Remember(s, file);
}

void NewProjectCommand::Do(AppState& s) {
  if (!ConfirmDiscard(s, force_, "Start a new project",
                      [] { return std::make_unique<NewProjectCommand>(true); }))
    return;
  Project p;
  p.rig = MakeStereo360Rig({});
  s.project = std::move(p);
  ++s.project_generation;
  s.tracking = {};
  s.history.Clear();
  s.history.MarkDirty();  // never saved
  s.frame = 0;
  s.confirm.reset();
  s.status = {"New project on the default stereo rig (not saved yet)", false};
}

void OpenProjectCommand::Do(AppState& s) {
  if (!ConfirmDiscard(s, force_, "Open another project",
                      [f = file_] { return std::make_unique<OpenProjectCommand>(f, true); }))
    return;
  AdoptOpenedProject(s, LoadProject(file_), file_);  // LoadProject throws Error; the state is untouched then
  s.status = {"Opened " + file_.string(), false};
  OfferRecovery(s);  // an autosave left by a session that did not end cleanly
}

void SaveProjectCommand::Do(AppState& s) {
  if (!s.project) throw Error("no project to save");
  const fs::path target = file_.empty() ? s.project->file : file_;
  if (target.empty()) throw Error("the project has no file yet: use File \xE2\x80\xBA Save As");
  Project copy = *s.project;  // SaveProject rebases paths; commit only on success
  SaveProject(&copy, target);
  s.project = std::move(copy);
  s.history.MarkClean();
  Remember(s, target);
  s.status = {"Saved " + target.string(), false};
}

void QuitCommand::Do(AppState& s) {
  if (!ConfirmDiscard(s, force_, "Quit", [] { return std::make_unique<QuitCommand>(true); }))
    return;
  s.quit = true;
}

void UndoCommand::Do(AppState& s) {
  if (!s.history.CanUndo()) return;
  const std::string name = s.history.NextUndo()->Name();
  s.history.Undo(s);
  s.status = {"Undid: " + name, false};
}

void RedoCommand::Do(AppState& s) {
  if (!s.history.CanRedo()) return;
  const std::string name = s.history.NextRedo()->Name();
  s.history.Redo(s);
  s.status = {"Redid: " + name, false};
}

void SetFrameCommand::Do(AppState& s) {
  s.frame = std::clamp(frame_, 0, std::max(0, s.FrameCount() - 1));
}

void SetStatusCommand::Do(AppState& s) { s.status = {text_, error_}; }

void DismissConfirmCommand::Do(AppState& s) { s.confirm.reset(); }

void RenameProjectCommand::Do(AppState& s) {
  if (!s.project) throw Error("no project open");
  if (name_.empty()) throw Error("a project name must not be empty");
  old_name_ = s.project->name;
  s.project->name = name_;
}

void RenameProjectCommand::Undo(AppState& s) { s.project->name = old_name_; }

std::string SetVideoOffsetCommand::Name() const {
  return "Set " + camera_ + " offset to " + std::to_string(offset_) + " frames";
}

void SetVideoOffsetCommand::Do(AppState& s) {
  if (!s.project) throw Error("no project open");
  for (auto& v : s.project->videos)
    if (v.camera == camera_) {
      old_offset_ = v.time_offset_frames;
      v.time_offset_frames = offset_;
      return;
    }
  throw Error("camera \"" + camera_ + "\" has no video");
}

void SetVideoOffsetCommand::Undo(AppState& s) {
  for (auto& v : s.project->videos)
    if (v.camera == camera_) v.time_offset_frames = old_offset_;
}

}  // namespace panopose::ui
