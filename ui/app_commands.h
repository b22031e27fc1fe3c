// The concrete commands of the application shell. Document edits (undoable) and
// session actions (open, save, navigate; not recorded) alike go through the queue.
#pragma once

#include <filesystem>
#include <string>

#include "ui/command.h"

namespace panopose {
struct Project;
}

namespace panopose::ui {

struct AppState;

// Makes `project`, just read from `file`, the open document (Open, and File > New
// project from videos once it is saved): a new project generation, no tracking yet,
// an empty undo history at the clean mark, frame 0, no pending question, `file` first
// in the recent files. The caller sets the status.
void AdoptOpenedProject(AppState& s, Project project, const std::filesystem::path& file);

// --- session actions (not undoable) -------------------------------------------------

// A new project on the default stereo rig (engine MakeStereo360Rig), not yet saved.
// Unless `force`, asks first when the open project has unsaved changes.
class NewProjectCommand : public Command {
 public:
  explicit NewProjectCommand(bool force = false) : force_(force) {}
  std::string Name() const override { return "New project"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  bool force_;
};

class OpenProjectCommand : public Command {
 public:
  explicit OpenProjectCommand(std::filesystem::path file, bool force = false)
      : file_(std::move(file)), force_(force) {}
  std::string Name() const override { return "Open project"; }
  void Do(AppState& s) override;  // throws Error when the file cannot be loaded
  bool Undoable() const override { return false; }

 private:
  std::filesystem::path file_;
  bool force_;
};

// Saves atomically to `file`, or to the project's own file when `file` is empty.
class SaveProjectCommand : public Command {
 public:
  explicit SaveProjectCommand(std::filesystem::path file = {}) : file_(std::move(file)) {}
  std::string Name() const override { return "Save project"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  std::filesystem::path file_;
};

class QuitCommand : public Command {
 public:
  explicit QuitCommand(bool force = false) : force_(force) {}
  std::string Name() const override { return "Quit"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  bool force_;
};

class UndoCommand : public Command {
 public:
  std::string Name() const override { return "Undo"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }
};

class RedoCommand : public Command {
 public:
  std::string Name() const override { return "Redo"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }
};

// Moves to `frame`, clamped to the project's frames.
class SetFrameCommand : public Command {
 public:
  explicit SetFrameCommand(int frame) : frame_(frame) {}
  std::string Name() const override { return "Go to frame"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  int frame_;
};

class SetStatusCommand : public Command {
 public:
  SetStatusCommand(std::string text, bool is_error) : text_(std::move(text)), error_(is_error) {}
  std::string Name() const override { return "Status"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  std::string text_;
  bool error_;
};

// Closes the confirm dialog without acting.
class DismissConfirmCommand : public Command {
 public:
  std::string Name() const override { return "Cancel"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }
};

// --- document edits (undoable) -------------------------------------------------------

class RenameProjectCommand : public Command {
 public:
  explicit RenameProjectCommand(std::string name) : name_(std::move(name)) {}
  std::string Name() const override { return "Rename project to \"" + name_ + "\""; }
  void Do(AppState& s) override;
  void Undo(AppState& s) override;

 private:
  std::string name_, old_name_;
};

// The sync offset of one camera's video (VideoSource::time_offset_frames).
class SetVideoOffsetCommand : public Command {
 public:
  SetVideoOffsetCommand(std::string camera, int offset_frames)
      : camera_(std::move(camera)), offset_(offset_frames) {}
  std::string Name() const override;
  void Do(AppState& s) override;
  void Undo(AppState& s) override;

 private:
  std::string camera_;
  int offset_, old_offset_ = 0;
};

}  // namespace panopose::ui
