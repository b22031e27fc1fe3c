// Commands: the only way the UI changes AppState. A panel pushes a Command into the
// CommandQueue while drawing; after the frame the app applies the queue in order.
// Undoable commands go through the CommandStack (Ctrl+Z / Ctrl+Shift+Z); others
// (open, save, navigate) run once and are not recorded.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace panopose::ui {

struct AppState;

class Command {
 public:
  virtual ~Command() = default;
  // Short human name, shown in Edit › Undo "…" and the history panel.
  virtual std::string Name() const = 0;
  // Applies the command. May throw panopose::Error: the state must then be unchanged.
  virtual void Do(AppState& state) = 0;
  // Reverts exactly what Do changed. Called only on undoable commands, after Do.
  virtual void Undo(AppState& state) {}
  virtual bool Undoable() const { return true; }
};
using CommandPtr = std::unique_ptr<Command>;

// A linear undo history with a "clean" mark (the state that matches the file).
class CommandStack {
 public:
  // Runs `command` and records it, dropping any redo tail. If Do throws, nothing is
  // recorded and the exception propagates.
  void Execute(CommandPtr command, AppState& state);
  bool CanUndo() const { return position_ > 0; }
  bool CanRedo() const { return position_ < done_.size(); }
  void Undo(AppState& state);  // no-op when !CanUndo()
  void Redo(AppState& state);  // no-op when !CanRedo()
  const Command* NextUndo() const { return CanUndo() ? done_[position_ - 1].get() : nullptr; }
  const Command* NextRedo() const { return CanRedo() ? done_[position_].get() : nullptr; }

  void Clear();      // forget everything; the current state is clean
  void MarkClean();  // the current state was saved
  void MarkDirty();  // the current state is not on disk (e.g. a new project)
  bool IsClean() const { return clean_ && *clean_ == position_; }

  size_t size() const { return done_.size(); }
  size_t position() const { return position_; }  // commands [0, position) are applied
  const Command& at(size_t i) const { return *done_[i]; }

 private:
  std::vector<CommandPtr> done_;
  size_t position_ = 0;
  std::optional<size_t> clean_ = 0;  // nullopt: no history position matches the file
};

// Commands emitted during a frame, applied after it.
class CommandQueue {
 public:
  void Push(CommandPtr command) { pending_.push_back(std::move(command)); }
  template <typename T, typename... Args>
  void Emplace(Args&&... args) {
    pending_.push_back(std::make_unique<T>(std::forward<Args>(args)...));
  }
  bool empty() const { return pending_.empty(); }
  size_t size() const { return pending_.size(); }
  std::vector<CommandPtr> TakeAll() { return std::exchange(pending_, {}); }

 private:
  std::vector<CommandPtr> pending_;
};

// Applies every queued command in order.
// Errors become the status message; a failed command changes nothing.
// Returns the number of commands applied successfully.
int ApplyCommands(CommandQueue& queue, AppState& state);

}  // namespace panopose::ui
