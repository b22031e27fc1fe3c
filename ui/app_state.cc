#include "ui/app_state.h"

namespace panopose::ui {

bool AppState::Dirty() const { return project.has_value() && !history.IsClean(); }

std::string AppState::Title() const {
  if (!project) return "panopose";
  return project->name + (Dirty() ? "*" : "") + " \xE2\x80\x94 panopose";
}

}  // namespace panopose::ui
