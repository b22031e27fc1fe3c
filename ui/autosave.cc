#include "ui/autosave.h"

#include <system_error>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/session/project.h"
#include "ui/app_state.h"

namespace panopose::ui {
namespace fs = std::filesystem;

fs::path AutosavePath(const fs::path& project_file) {
  fs::path p = project_file;
  p += ".autosave";
  return p;
}

void WriteAutosave(const AppState& s) {
  if (!s.project || s.project->file.empty()) return;
  WriteFileAtomic(AutosavePath(s.project->file), ProjectToJson(*s.project).dump(2) + "\n");
}

void RemoveAutosave(const AppState& s) {
  if (!s.project || s.project->file.empty()) return;
  std::error_code ec;
  fs::remove(AutosavePath(s.project->file), ec);
  fs::remove(BackupPath(AutosavePath(s.project->file)), ec);
}

void OfferRecovery(AppState& s) {
  if (!s.project || s.project->file.empty()) return;
  const fs::path a = AutosavePath(s.project->file);
  std::error_code ec;
  if (!fs::exists(a, ec)) return;
  if (fs::last_write_time(a, ec) < fs::last_write_time(s.project->file, ec)) return;
  PendingConfirm c;
  c.title = "Recover unsaved changes?";
  c.text = "\"" + s.project->name +
           "\" has an autosave from a session that did not end cleanly:\n" + a.string() +
           "\nRecover it (the project then has unsaved changes), or keep the saved file?";
  c.on_discard = [] { return std::make_unique<RecoverAutosaveCommand>(); };
  c.accept_label = "Recover";
  c.offer_save = false;
  s.confirm = std::move(c);
}

void RecoverAutosaveCommand::Do(AppState& s) {
  if (!s.project || s.project->file.empty()) throw Error("no project to recover");
  const fs::path file = s.project->file;
  const fs::path a = AutosavePath(file);
  const Json j = ReadJsonFile(a);
  Project p = ProjectFromJson(JsonCursor(j, a.string()), file);
  p.file = file;
  s.project = std::move(p);
  ++s.project_generation;
  ++s.edits_version;
  s.tracking = {};
  s.history.Clear();
  s.history.MarkDirty();
  s.confirm.reset();
  s.status = {"Recovered the autosave of " + file.string() + " (not saved yet)", false};
}

bool Autosaver::Tick(const AppState& s, double now_s) {
  if (!s.project || s.project->file.empty()) return false;
  if (!s.Dirty()) {
    if (written_generation_ == s.project_generation && written_position_ != size_t(-1)) {
      RemoveAutosave(s);  // saved (or undone back to the file): nothing to recover
      written_position_ = size_t(-1);
    }
    return false;
  }
  if (s.project_generation == written_generation_ && s.history.position() == written_position_ &&
      s.edits_version == written_edits_)
    return false;
  if (now_s - last_write_s_ < interval_s_) return false;
  try {
    WriteAutosave(s);
  } catch (const Error&) {
    return false;  // a read-only folder: no autosave, no nagging every frame
  }
  last_write_s_ = now_s;
  written_generation_ = s.project_generation;
  written_position_ = s.history.position();
  written_edits_ = s.edits_version;
  return true;
}

}  // namespace panopose::ui
