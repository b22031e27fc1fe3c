#include "ui/command.h"

#include <exception>

#include "engine/core/error.h"
#include "ui/app_state.h"

namespace panopose::ui {

void CommandStack::Execute(CommandPtr command, AppState& state) {
  command->Do(state);
  done_.resize(position_);  // drop the redo tail
  if (clean_ && *clean_ > position_) clean_.reset();
  done_.push_back(std::move(command));
  ++position_;
}

void CommandStack::Undo(AppState& state) {
  if (!CanUndo()) return;
  done_[position_ - 1]->Undo(state);
  --position_;
}

void CommandStack::Redo(AppState& state) {
  if (!CanRedo()) return;
  done_[position_]->Do(state);
  ++position_;
}

void CommandStack::Clear() {
  done_.clear();
  position_ = 0;
  clean_ = 0;
}

void CommandStack::MarkClean() { clean_ = position_; }
void CommandStack::MarkDirty() { clean_.reset(); }

int ApplyCommands(CommandQueue& queue, AppState& state) {
  int applied = 0;
  for (CommandPtr& c : queue.TakeAll()) {
    const std::string name = c->Name();
    try {
      if (c->Undoable()) state.history.Execute(std::move(c), state);
      else c->Do(state);
      ++applied;
    } catch (const std::exception& e) {
      state.status = {name + " failed: " + e.what(), true};
    }
  }
  return applied;
}

}  // namespace panopose::ui
