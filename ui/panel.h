// The common interface of every panel. A panel reads the session through a const
// AppState, binds widgets to ViewSettings, and changes the session only by pushing
// Commands, which the app applies after the frame (see app_state.h).
#pragma once

#include <imgui.h>

#include "ui/app_state.h"
#include "ui/command.h"
#include "ui/task_runner.h"

namespace panopose::ui {

// Screen regions of the fixed layout (no docking in ImGui 1.86), in pixels.
struct Layout {
  ImVec2 central_pos, central_size;  // between the menu bar and the status bar
  ImVec2 display_size;
  float status_bar_height = 0.f;
};

struct PanelContext {
  const AppState& state;
  ViewSettings& view;
  CommandQueue& commands;
  TaskRunner& tasks;
  Layout layout;
};

class Panel {
 public:
  virtual ~Panel() = default;
  virtual const char* Name() const = 0;
  // Called once per frame between ImGui::NewFrame and ImGui::Render; decides itself
  // whether it is visible (from ctx.view).
  virtual void Draw(PanelContext& ctx) = 0;
};

}  // namespace panopose::ui
