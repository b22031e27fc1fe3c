// What the panels read: the session (project document + undo history + status) and,
// separately, the view settings. The split is the UI's one mutation rule:
//   * AppState is changed only by Commands, applied after the frame (command.h);
//     panels get it as `const AppState&`.
//   * ViewSettings is presentation only (which panels are open, the 3D camera); widgets
//     bind to it directly, as ImGui window-open flags do. It never reaches the project.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/session/project.h"
#include "ui/command.h"

namespace panopose::ui {

struct StatusMessage {
  std::string text;
  bool is_error = false;
};

// A question the UI must ask before a destructive command (e.g. discard unsaved
// changes): the confirm dialog shows `text` and, on "Discard", pushes `on_discard()`.
struct PendingConfirm {
  std::string text;
  std::function<CommandPtr()> on_discard;
};

struct AppState {
  std::optional<Project> project;  // empty: no project open
  CommandStack history;            // undo/redo of document edits
  int frame = 0;                   // current frame, [0, FrameCount() - 1]
  StatusMessage status;
  std::vector<std::filesystem::path> recent;  // most recent first
  std::filesystem::path config_dir;           // empty: nothing persisted
  std::optional<PendingConfirm> confirm;
  bool quit = false;  // set by QuitCommand; the event loop ends after this frame

  bool HasProject() const { return project.has_value(); }
  // Unsaved changes: the document differs from its file (or was never saved).
  bool Dirty() const;
  // Frames in the project (0 when unknown or no project).
  int FrameCount() const { return project ? project->frame_count : 0; }
  std::string Title() const;  // window title: "name* — panopose"
};

// Presentation state; see the file comment.
enum class CentralTab { kProject, k3D };

struct OrbitView {  // turntable camera of the 3D view (ui/orbit_camera.h)
  double yaw_deg = -60.0, pitch_deg = 28.0, distance_m = 12.0;
  double target[3] = {0.0, 1.5, 0.8};
};

enum class FileBrowserMode { kClosed, kOpen, kSaveAs };

struct ViewSettings {
  bool show_help = false;
  bool show_history = false;
  bool show_status_bar = true;
  bool show_grid = true;
  bool show_camera_labels = true;
  CentralTab tab = CentralTab::kProject;
  bool tab_changed = false;  // set with `tab` to select it programmatically
  FileBrowserMode file_browser = FileBrowserMode::kClosed;
  OrbitView orbit;
  bool deterministic = false;  // screenshot/test mode: no clocks or fps on screen
};

}  // namespace panopose::ui
