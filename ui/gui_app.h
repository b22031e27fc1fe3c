// The application: window, session, panels, command queue, background tasks and the
// per-frame order that ties them together:
//   1. collect finished background results (TaskRunner::Drain) and apply them;
//   2. new ImGui frame (+ the test input hook), shortcuts, panels draw and emit commands;
//   3. render; 4. apply the frame's commands. AppState changes only in steps 1 and 4.
// Tests construct a GuiApp in-process (deterministic mode) and call Frame() directly.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "ui/app_state.h"
#include "ui/autosave.h"
#include "ui/command.h"
#include "ui/gl_window.h"
#include "ui/gui_main.h"
#include "ui/panels.h"
#include "ui/render_target.h"
#include "ui/task_runner.h"
#include "ui/fitting.h"
#include "ui/tracking.h"

struct ImGuiIO;

namespace panopose::ui {

class GuiApp {
 public:
  // Opens the window and, when options.project is set, the project. Throws Error when
  // there is no display; a project that fails to load is an Error in deterministic
  // mode and a status message otherwise.
  explicit GuiApp(const GuiOptions& options);
  ~GuiApp();

  // One frame (no event wait). Returns false once the app should quit.
  bool Frame();
  // The interactive loop: waits for events when idle (low rate), polls while the user
  // interacts or a task runs. Returns the exit status.
  int Run();
  // Renders `frames` frames (so the layout settles) and returns the last as BGR.
  cv::Mat Capture(int frames = 3);

  // Called after the backend's new-frame and before ImGui::NewFrame: tests set
  // io.MousePos / io.MouseDown[] / io.KeysDown[] here (ImGui 1.86 has no input events).
  void SetInputHook(std::function<void(ImGuiIO&)> hook) { input_hook_ = std::move(hook); }

  AppState& state() { return state_; }
  ViewSettings& view() { return view_; }
  CommandQueue& commands() { return queue_; }
  TaskRunner& tasks() { return tasks_; }
  GlWindow& window() { return *window_; }
  TrackingController& tracking() { return tracking_; }
  FitController& fitting() { return fitting_; }
  // The central panel (its Player), for tests.
  const CentralPanel& central() const { return *central_; }
  const FilesDialogsPanel& files_dialogs() const { return *files_; }

 private:
  void DrawPanels(const Layout& layout);
  // Background tracking and the default tab of a newly opened project.
  void SyncDerived();
  Layout ComputeLayout() const;

  GuiOptions options_;
  std::unique_ptr<GlWindow> window_;
  std::unique_ptr<RenderTarget> offscreen_;  // deterministic mode draws here
  AppState state_;
  ViewSettings view_;
  CommandQueue queue_;
  TaskRunner tasks_{2};
  std::vector<std::unique_ptr<Panel>> panels_;
  std::function<void(ImGuiIO&)> input_hook_;
  TrackingController tracking_;
  FitController fitting_;
  std::unique_ptr<Autosaver> autosave_;  // null: no autosave
  CentralPanel* central_ = nullptr;
  FilesDialogsPanel* files_ = nullptr;
  long tab_generation_ = 0;  // project generation whose default tab was chosen
};

}  // namespace panopose::ui
