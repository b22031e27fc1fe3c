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

#include "engine/data/pose2d.h"
#include "engine/session/project.h"
#include "ui/command.h"

namespace panopose {
struct ProjectSegments;
struct TrackResult;
struct FitResults;
struct GroundTruth;
}  // namespace panopose

namespace panopose::ui {

class TrackingEngine;  // ui/tracking.h

// Tracking derived from the project (segments + tracker result under its edits).
// Set only by commands that background tasks return (ui/tracking.h).
struct TrackingData {
  std::shared_ptr<const ProjectSegments> segments;  // null: not loaded (yet)
  std::shared_ptr<const TrackResult> result;        // null: not tracked (yet)
  std::shared_ptr<TrackingEngine> engine;           // the tracker, used by re-track tasks
  std::shared_ptr<const FitResults> fits;           // results.skeletons, when the file exists
  // The project's ground truth (Project::ground_truth, e.g. from `panopose synth`), when
  // it has 3D joints: the 3D view draws these skeletons (ViewSettings::show_ground_truth).
  std::shared_ptr<const GroundTruth> ground_truth;
  long result_edits_version = -1;  // AppState::edits_version the result honours
  long fits_edits_version = -1;    // ... and `fits` (the file's: the version at load)
  std::string error;               // why there is no tracking (no segments, ...)
  bool Current(long edits_version) const { return result && result_edits_version == edits_version; }
};

struct StatusMessage {
  std::string text;
  bool is_error = false;
};

// A question the UI must ask before a destructive command (e.g. discard unsaved
// changes): the confirm dialog shows `text` and, on "Discard", pushes `on_discard()`.
struct PendingConfirm {
  std::string text;
  std::function<CommandPtr()> on_discard;
  std::string accept_label = "Discard";  // the button that runs on_discard
  bool offer_save = true;                // show "Save first"
  std::string title = "Unsaved changes";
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
  // Bumped by every command that opens or creates a project: derived data (tracking,
  // decoded videos) of an older generation is stale.
  long project_generation = 0;
  // Bumped by every change of project->edits (edit commands, their undo/redo).
  long edits_version = 0;
  // Bumped by RequestFitCommand (Fit skeletons): the FitController (ui/fitting.h)
  // starts a background fit.
  long fit_requests = 0;
  TrackingData tracking;

  bool HasProject() const { return project.has_value(); }
  // Unsaved changes: the document differs from its file (or was never saved).
  bool Dirty() const;
  // Frames in the project (0 when unknown or no project).
  int FrameCount() const { return project ? project->frame_count : 0; }
  std::string Title() const;  // window title: "name* — panopose"
};

// Presentation state; see the file comment.
enum class CentralTab { kPlayer, kProject, k3D };

struct OrbitView {  // turntable camera of the 3D view (ui/orbit_camera.h)
  double yaw_deg = -60.0, pitch_deg = 28.0, distance_m = 12.0;
  double target[3] = {0.0, 1.5, 0.8};
};

// kPick: choose any file or folder for a dialog's path field (ViewSettings::pick_field);
// the choice lands in ViewSettings::picked.
enum class FileBrowserMode { kClosed, kOpen, kSaveAs, kPick };

// One equirect view of the player: roll moves the seam, zoom/pan a window onto it.
struct PlayerViewState {
  float roll = 0.f;    // fraction of the width, [0, 1): the image shifts left by it
  float zoom = 1.f;    // >= 1
  float pan_x = 0.f;   // view centre offset, fraction of the width (wraps)
  float pan_y = 0.f;   // view centre offset, fraction of the height
};

struct OverlayToggles {
  bool outlines = true, fills = true, labels = true, joints = true, skeleton = true, trail = true;
  bool ground_truth = false;  // the ground truth's 2D joints (white dashed), View menu
};

// What the user picked in the player (presentation; edits refer to it explicitly).
struct PlayerSelection {
  int camera = -1;   // 0/1: input camera index of the tracker; -1 none
  int segment = -1;  // segment index in that camera at `frame`
  int frame = -1;
  int person = -1;   // track id (of the segment, or picked in the timeline); -1 none
};

// A tracked person's 2D joint in one view at one frame (the one under the mouse in
// Move joints mode: Delete marks it wrong / missing).
struct JointRef {
  int view = -1;          // player view, -1: none
  std::string camera;     // the view's camera
  int person = -1, joint = -1, frame = -1;
  bool valid() const { return view >= 0 && joint >= 0; }
};

// An unassigned (grey) 2D skeleton under the mouse in Move joints mode: A gives it
// to the edit parameters' person (a kPoseAttach edit).
struct SkeletonRef {
  int view = -1;       // player view, -1: none
  std::string camera;  // the view's camera
  int frame = -1;
  int index = -1;  // in that frame's unassigned skeletons
  int image_width = 0;
  Pose2D pose;  // the skeleton (the edit stores its reference point)
  bool valid() const { return view >= 0 && frame >= 0; }
};

// Frames [first, last] of one identity picked on the timeline (a drag across its lane,
// or Shift + click from the current frame): Mark occluded uses it.
struct FrameRange {
  int person = -1, first = -1, last = -1;
  bool valid() const { return person >= 0 && first >= 0 && last >= first; }
};

struct PlayerSettings {
  bool stacked = false;  // views one above the other (else side by side)
  PlayerViewState views[2];
  OverlayToggles overlays;
  PlayerSelection selection;
  bool playing = false;
  double play_clock = 0.0;  // seconds accumulated towards the next frame
  int target_person = 0;    // the id field of the edit bar
  int other_person = 1;
  int occluded_frames = 30;  // length of an "occluded" range from the current frame
  FrameRange range;          // picked on the timeline; replaces occluded_frames for its person
  int trail_frames = 60;
  // "Move joints" (J; Ctrl + left drag works without it): a left drag that starts on a
  // tracked person's 2D joint moves it and adds a joint_fix edit on release.
  bool move_joints = false;
  JointRef hover_joint;  // set by the Player each frame (Move joints mode only)
  SkeletonRef hover_skeleton;  // likewise, for unassigned skeletons
};

struct ViewSettings {
  bool show_help = false;
  bool show_history = false;
  bool show_inspector = false;
  bool show_status_bar = true;
  bool show_grid = true;
  bool show_camera_labels = true;
  bool show_ground_truth = true;  // 3D view: ground-truth skeletons, when the project has them
  CentralTab tab = CentralTab::kProject;
  bool tab_changed = false;  // set with `tab` to select it programmatically
  FileBrowserMode file_browser = FileBrowserMode::kClosed;
  OrbitView orbit;
  PlayerSettings player;
  bool deterministic = false;  // screenshot/test mode: no clocks or fps on screen
  // Re-fit the skeletons in the background after every edit once fit results are
  // shown (Fit › Re-fit after edits); Fit › Fit skeletons runs it on demand.
  bool auto_refit = true;
  // File › New project from videos / Import detections / Export results dialogs.
  bool show_new_project = false, show_import = false, show_export = false;
  int pick_field = -1;                // which dialog field the file browser fills
  std::optional<std::string> picked;  // its choice, taken by that dialog next frame
};

}  // namespace panopose::ui
