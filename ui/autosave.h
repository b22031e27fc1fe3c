// Autosave with crash recovery. While a saved project has unsaved changes, the app
// writes the whole document to "<project file>.autosave" (atomically, at most every
// few seconds). A clean exit and every save remove that file, so finding one when a
// project opens means the last session ended without saving (a crash, a kill): the
// app then offers to recover it (RecoverAutosaveCommand).
#pragma once

#include <filesystem>
#include <string>

#include "ui/command.h"

namespace panopose::ui {

struct AppState;

std::filesystem::path AutosavePath(const std::filesystem::path& project_file);

// Writes the open project's autosave file. Throws Error on I/O failure.
void WriteAutosave(const AppState& state);
// Removes the open project's autosave file, if any.
void RemoveAutosave(const AppState& state);

// After opening: when an autosave file newer than the project file exists, asks
// (AppState::confirm) whether to recover it.
void OfferRecovery(AppState& state);

// Replaces the open document by its autosave (same file; unsaved, undo history
// cleared). Not undoable: reopening the file brings the saved version back.
class RecoverAutosaveCommand : public Command {
 public:
  std::string Name() const override { return "Recover autosave"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }
};

// Decides when to autosave; call once per frame on the UI thread.
class Autosaver {
 public:
  explicit Autosaver(double interval_s = 5.0) : interval_s_(interval_s) {}
  // `now_s`: a monotonic clock in seconds. Returns true when it wrote the file.
  bool Tick(const AppState& state, double now_s);

 private:
  double interval_s_;
  double last_write_s_ = -1e9;
  long written_generation_ = -1;
  size_t written_position_ = size_t(-1);
  long written_edits_ = -1;
};

}  // namespace panopose::ui
