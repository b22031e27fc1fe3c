// Every user action with a keyboard shortcut, in one table: the menus, the key handler
// and the help panel all read it, so a shortcut is defined exactly once.
#pragma once

#include <optional>
#include <vector>

#include "ui/panel.h"

namespace panopose::ui {

enum class Action {
  kNewProject,
  kOpenProject,
  kSave,
  kSaveAs,
  kQuit,
  kUndo,
  kRedo,
  kShowProjectTab,
  kShow3DTab,
  kShowPlayerTab,
  kPlayPause,
  kRollLeft,
  kRollRight,
  kToggleLayout,
  kSeedSelection,
  kReassignSelection,
  kSwapSelection,
  kOccludeSelection,
  kSplitSelection,
  kMergeSelection,
  kToggleMoveJoints,
  kDeleteJoint,
  kAttachSkeleton,
  kFitSkeletons,
  kToggleHistory,
  kToggleStatusBar,
  kToggleGroundTruth,
  kHelp,
  kPrevFrame,
  kNextFrame,
  kFirstFrame,
  kLastFrame,
  kPrevRepair,  // the previous / next frame with an automatic identity repair
  kNextRepair,
};

struct Shortcut {
  Action action;
  int key;  // GLFW key code (ImGui 1.86 indexes io.KeysDown by the backend's codes)
  bool ctrl = false, shift = false;
  const char* keys;         // as shown to the user, e.g. "Ctrl+Shift+S"
  const char* description;  // what it does
  const char* group;        // "File", "Edit", "View", "Navigate", "Help"
};

// All shortcuts, in help-panel order. An action may have several (Redo: Ctrl+Shift+Z
// and Ctrl+Y); the first is the one menus show.
const std::vector<Shortcut>& Shortcuts();
const char* ShortcutKeys(Action action);  // "" when the action has no shortcut

// Mouse gestures, for the help panel: {gesture, description}.
struct MouseGesture {
  const char* gesture;
  const char* description;
};
const std::vector<MouseGesture>& MouseGestures();

// The shortcut pressed this frame, if any; none while a text field has focus.
std::optional<Action> PressedShortcut();

// Performs an action: pushes commands or changes view settings (never AppState).
void Trigger(Action action, PanelContext& ctx);
bool Enabled(Action action, const AppState& state);

}  // namespace panopose::ui
