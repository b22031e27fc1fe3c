#include "ui/actions.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cmath>

#include "engine/session/joint_fixes.h"
#include "ui/app_commands.h"
#include "ui/fitting.h"
#include "ui/tracking.h"

namespace panopose::ui {

const std::vector<Shortcut>& Shortcuts() {
  static const std::vector<Shortcut> k = {
      {Action::kNewProject, GLFW_KEY_N, true, false, "Ctrl+N", "New project", "File"},
      {Action::kOpenProject, GLFW_KEY_O, true, false, "Ctrl+O", "Open a project file", "File"},
      {Action::kSave, GLFW_KEY_S, true, false, "Ctrl+S", "Save the project", "File"},
      {Action::kSaveAs, GLFW_KEY_S, true, true, "Ctrl+Shift+S", "Save the project as a new file",
       "File"},
      {Action::kQuit, GLFW_KEY_Q, true, false, "Ctrl+Q", "Quit", "File"},
      {Action::kUndo, GLFW_KEY_Z, true, false, "Ctrl+Z", "Undo the last edit", "Edit"},
      {Action::kRedo, GLFW_KEY_Z, true, true, "Ctrl+Shift+Z", "Redo", "Edit"},
      {Action::kRedo, GLFW_KEY_Y, true, false, "Ctrl+Y", "Redo", "Edit"},
      {Action::kSeedSelection, GLFW_KEY_S, false, false, "S", "Player: seed the selection as P",
       "Edit"},
      {Action::kReassignSelection, GLFW_KEY_R, false, false, "R",
       "Player: reassign the selection to P from here", "Edit"},
      {Action::kSwapSelection, GLFW_KEY_W, false, false, "W",
       "Player: swap selected and other id from here", "Edit"},
      {Action::kOccludeSelection, GLFW_KEY_O, false, false, "O",
       "Player: selected person occluded N frames", "Edit"},
      {Action::kSplitSelection, GLFW_KEY_X, false, false, "X", "Player: split selected, rest to other id", "Edit"},
      {Action::kMergeSelection, GLFW_KEY_M, false, false, "M", "Player: merge selected into P", "Edit"},
      {Action::kToggleMoveJoints, GLFW_KEY_J, false, false, "J",
       "Player: move joints mode (drag a joint to fix it)", "Edit"},
      {Action::kDeleteJoint, GLFW_KEY_DELETE, false, false, "Delete",
       "Player (J mode): delete the hovered joint", "Edit"},
      {Action::kAttachSkeleton, GLFW_KEY_A, false, false, "A",
       "Player (J mode): give grey skeleton to P", "Edit"},
      {Action::kFitSkeletons, GLFW_KEY_F, true, false, "Ctrl+F",
       "Fit the 3D skeletons (in the background)", "Edit"},
      {Action::kToggleHistory, GLFW_KEY_H, true, false, "Ctrl+H", "Show the edit history",
       "Edit"},
      {Action::kShowProjectTab, GLFW_KEY_1, true, false, "Ctrl+1", "Project summary", "View"},
      {Action::kShow3DTab, GLFW_KEY_2, true, false, "Ctrl+2", "3D view", "View"},
      {Action::kShowPlayerTab, GLFW_KEY_3, true, false, "Ctrl+3", "Player (both camera views)", "View"},
      {Action::kToggleLayout, GLFW_KEY_L, false, false, "L", "Player: stacked / side by side", "View"},
      {Action::kRollLeft, GLFW_KEY_LEFT_BRACKET, false, false, "[", "Player: roll both views left 1/16 turn",
       "View"},
      {Action::kRollRight, GLFW_KEY_RIGHT_BRACKET, false, false, "]", "Player: roll both views right 1/16 turn",
       "View"},
      {Action::kToggleGroundTruth, GLFW_KEY_G, false, false, "G", "3D view: show / hide the ground-truth skeletons",
       "View"},
      {Action::kPlayPause, GLFW_KEY_SPACE, false, false, "Space", "Play / pause", "Navigate"},
      {Action::kPrevFrame, GLFW_KEY_LEFT, false, false, "Left", "Previous frame", "Navigate"},
      {Action::kNextFrame, GLFW_KEY_RIGHT, false, false, "Right", "Next frame", "Navigate"},
      {Action::kFirstFrame, GLFW_KEY_HOME, false, false, "Home", "First frame", "Navigate"},
      {Action::kLastFrame, GLFW_KEY_END, false, false, "End", "Last frame", "Navigate"},
      {Action::kPrevRepair, GLFW_KEY_LEFT, true, false, "Ctrl+Left",
       "Previous automatic identity repair (the tracker's swap or transfer; check it)", "Navigate"},
      {Action::kNextRepair, GLFW_KEY_RIGHT, true, false, "Ctrl+Right", "Next automatic identity repair",
       "Navigate"},
      {Action::kHelp, GLFW_KEY_F1, false, false, "F1", "Show or hide this help", "Help"},
  };
  return k;
}

const char* ShortcutKeys(Action action) {
  for (const auto& s : Shortcuts())
    if (s.action == action) return s.keys;
  return "";
}

const std::vector<MouseGesture>& MouseGestures() {
  static const std::vector<MouseGesture> k = {
      {"Left drag", "3D view: orbit around the target"},
      {"Right or middle drag", "3D view: pan"},
      {"Wheel", "3D view: zoom towards the target"},
      {"Double click", "3D view: reset the camera; file browser: open"},
      {"Click", "Player: select the segment (person) under the mouse; timeline lane: jump there"},
      {"Ctrl + left drag on a joint", "Player: move that 2D joint (a joint_fix edit; also plain drag in J mode)"},
      {"Shift + left drag", "Player: roll the view horizontally (the seam moves, overlays follow)"},
      {"Drag across a timeline lane", "Player: pick that person's frames, then Mark occluded (or O)"},
      {"Shift + click a timeline lane", "Player: pick that person's frames from the current one to there"},
      {"Right or middle drag", "Player: pan a zoomed view"},
      {"Wheel", "Player: zoom about the mouse"},
  };
  return k;
}

std::optional<Action> PressedShortcut() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return std::nullopt;
  // Longest modifier set first, so Ctrl+Shift+Z is not also read as Ctrl+Z.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& s : Shortcuts()) {
      if ((pass == 0) != s.shift) continue;
      if (s.ctrl != io.KeyCtrl || s.shift != io.KeyShift || io.KeyAlt) continue;
      // Navigation repeats while held; commands (edits, toggles) fire once per press.
      const bool repeat = s.action == Action::kPrevFrame || s.action == Action::kNextFrame ||
                          s.action == Action::kRollLeft || s.action == Action::kRollRight;
      if (ImGui::IsKeyPressed(s.key, repeat)) return s.action;
    }
  return std::nullopt;
}

bool Enabled(Action action, const AppState& s) {
  switch (action) {
    case Action::kSave:
    case Action::kSaveAs:
      return s.HasProject();
    case Action::kUndo:
      return s.history.CanUndo();
    case Action::kRedo:
      return s.history.CanRedo();
    case Action::kPrevFrame:
    case Action::kNextFrame:
    case Action::kFirstFrame:
    case Action::kLastFrame:
    case Action::kPlayPause:
      return s.FrameCount() > 0;
    case Action::kShowPlayerTab:
      return s.HasProject();
    case Action::kFitSkeletons:
      return s.HasProject() && s.tracking.result != nullptr;
    case Action::kPrevRepair:
    case Action::kNextRepair:
      return s.tracking.result &&
             (NextRepairFrame(*s.tracking.result, -1, 1) >= 0);
    case Action::kDeleteJoint:
    case Action::kAttachSkeleton:
      return s.HasProject() && s.tracking.segments != nullptr;
    default:
      return true;
  }
}

void Trigger(Action action, PanelContext& ctx) {
  const AppState& s = ctx.state;
  if (!Enabled(action, s)) return;
  switch (action) {
    case Action::kNewProject:
      ctx.commands.Emplace<NewProjectCommand>();
      break;
    case Action::kOpenProject:
      ctx.view.file_browser = FileBrowserMode::kOpen;
      break;
    case Action::kSave:
      if (s.project->file.empty()) ctx.view.file_browser = FileBrowserMode::kSaveAs;
      else ctx.commands.Emplace<SaveProjectCommand>();
      break;
    case Action::kSaveAs:
      ctx.view.file_browser = FileBrowserMode::kSaveAs;
      break;
    case Action::kQuit:
      ctx.commands.Emplace<QuitCommand>();
      break;
    case Action::kUndo:
      ctx.commands.Emplace<UndoCommand>();
      break;
    case Action::kRedo:
      ctx.commands.Emplace<RedoCommand>();
      break;
    case Action::kShowProjectTab:
      ctx.view.tab = CentralTab::kProject;
      ctx.view.tab_changed = true;
      break;
    case Action::kShow3DTab:
      ctx.view.tab = CentralTab::k3D;
      ctx.view.tab_changed = true;
      break;
    case Action::kShowPlayerTab:
      ctx.view.tab = CentralTab::kPlayer;
      ctx.view.tab_changed = true;
      break;
    case Action::kPlayPause:
      if (!ctx.view.player.playing && s.frame + 1 >= s.FrameCount()) ctx.commands.Emplace<SetFrameCommand>(0);
      ctx.view.player.playing = !ctx.view.player.playing;
      break;
    case Action::kToggleLayout:
      ctx.view.player.stacked = !ctx.view.player.stacked;
      break;
    case Action::kRollLeft:
    case Action::kRollRight:
      for (PlayerViewState& v : ctx.view.player.views) {
        v.roll += action == Action::kRollLeft ? -1.f / 16 : 1.f / 16;
        v.roll -= std::floor(v.roll);
      }
      break;
    case Action::kSeedSelection:
    case Action::kReassignSelection:
    case Action::kSwapSelection:
    case Action::kOccludeSelection:
    case Action::kSplitSelection:
    case Action::kMergeSelection: {
      const EditKind kind = action == Action::kSeedSelection       ? EditKind::kSeed
                            : action == Action::kReassignSelection ? EditKind::kReassign
                            : action == Action::kSwapSelection     ? EditKind::kSwap
                            : action == Action::kSplitSelection    ? EditKind::kSplit
                            : action == Action::kMergeSelection    ? EditKind::kMerge
                                                                   : EditKind::kOccluded;
      if (auto e = EditFromSelection(kind, s, ctx.view.player)) ctx.commands.Emplace<AddEditCommand>(*e);
      else ctx.commands.Emplace<SetStatusCommand>("Select a person in a view first", false);
      break;
    }
    case Action::kToggleMoveJoints:
      ctx.view.player.move_joints = !ctx.view.player.move_joints;
      break;
    case Action::kDeleteJoint: {
      // The joint the Player found under the mouse (J mode), on the tracking of the
      // current edit list (the edit names that result's track id).
      const JointRef& j = ctx.view.player.hover_joint;
      if (j.valid() && j.frame == s.frame && ctx.view.tab == CentralTab::kPlayer && s.tracking.Current(s.edits_version))
        ctx.commands.Emplace<AddEditCommand>(MakeJointDelete(j.person, j.camera, j.frame, j.joint));
      else
        ctx.commands.Emplace<SetStatusCommand>("Point at a tracked person's joint in Move joints mode (J) first", false);
      break;
    }
    case Action::kAttachSkeleton: {
      // The unassigned skeleton the Player found under the mouse (J mode) goes to the
      // edit parameters' person P; its joints can then be moved like P's.
      const SkeletonRef& k = ctx.view.player.hover_skeleton;
      const int person = ctx.view.player.target_person;
      std::optional<Edit> e;
      if (k.valid() && k.frame == s.frame && ctx.view.tab == CentralTab::kPlayer && person >= 0)
        e = MakePoseAttach(person, k.camera, k.frame, k.pose, k.image_width);
      if (e) ctx.commands.Emplace<AddEditCommand>(*e);
      else ctx.commands.Emplace<SetStatusCommand>("Point at a grey (unassigned) skeleton in Move joints mode (J) first", false);
      break;
    }
    case Action::kFitSkeletons:
      ctx.commands.Emplace<RequestFitCommand>();
      break;
    case Action::kToggleHistory:
      ctx.view.show_history = !ctx.view.show_history;
      break;
    case Action::kToggleStatusBar:
      ctx.view.show_status_bar = !ctx.view.show_status_bar;
      break;
    case Action::kToggleGroundTruth:
      ctx.view.show_ground_truth = !ctx.view.show_ground_truth;
      break;
    case Action::kHelp:
      ctx.view.show_help = !ctx.view.show_help;
      break;
    case Action::kPrevFrame:
      ctx.commands.Emplace<SetFrameCommand>(s.frame - 1);
      break;
    case Action::kNextFrame:
      ctx.commands.Emplace<SetFrameCommand>(s.frame + 1);
      break;
    case Action::kFirstFrame:
      ctx.commands.Emplace<SetFrameCommand>(0);
      break;
    case Action::kLastFrame:
      ctx.commands.Emplace<SetFrameCommand>(s.FrameCount() - 1);
      break;
    case Action::kPrevRepair:
    case Action::kNextRepair:
      if (s.tracking.result) {
        const int f = NextRepairFrame(*s.tracking.result, s.frame, action == Action::kPrevRepair ? -1 : 1);
        if (f >= 0) ctx.commands.Emplace<SetFrameCommand>(f);
        else
          ctx.commands.Emplace<SetStatusCommand>(std::string("No automatic identity repair ") +
                                                     (action == Action::kPrevRepair ? "before" : "after") + " frame " +
                                                     std::to_string(s.frame),
                                                 false);
      }
      break;
  }
}

}  // namespace panopose::ui
