// The panels of the main window, one implementation file each (ui/<name>.cc).
// They are created and drawn in order by GuiApp (ui/gui_app.cc).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ui/panel.h"
#include "ui/player_panel.h"
#include "ui/project_files.h"

namespace panopose {
struct FitFrame;
}

namespace panopose::ui {

class LineRenderer;
class RenderTarget;

// File / Edit / View / Help menus (main_menu.cc).
class MainMenuPanel : public Panel {
 public:
  const char* Name() const override { return "Menu"; }
  void Draw(PanelContext& ctx) override;
};

// Bottom bar: status message, background tasks with cancel, frame, fps (status_bar.cc).
class StatusBarPanel : public Panel {
 public:
  const char* Name() const override { return "Status bar"; }
  void Draw(PanelContext& ctx) override;
};

// The 3D view: floor grid, axes, rig cameras; turntable camera (view3d.cc).
class View3DPanel : public Panel {
 public:
  View3DPanel();
  ~View3DPanel() override;
  const char* Name() const override { return "3D view"; }
  void Draw(PanelContext& ctx) override;  // draws into the current ImGui window

  // Where a world point appeared on screen in the last drawn frame (false when behind
  // the camera or nothing was drawn yet), for tests.
  bool ProjectToScreen(const Eigen::Vector3d& world, Eigen::Vector2d* screen) const;

 private:
  Eigen::Matrix4d clip_from_world_ = Eigen::Matrix4d::Zero();
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero(), size_ = Eigen::Vector2d::Zero();
  std::unique_ptr<LineRenderer> lines_;
  std::unique_ptr<RenderTarget> target_;
};

// The central area: tabs "Player" (ui/player_panel.h), "Project" (summary or the
// empty-state page) and "3D view"
// (central_view.cc, project_page.cc).
class CentralPanel : public Panel {
 public:
  const char* Name() const override { return "Central"; }
  void Draw(PanelContext& ctx) override;

 private:
  void DrawProjectPage(PanelContext& ctx);
  void DrawEmptyPage(PanelContext& ctx);
  View3DPanel view3d_;
  PlayerPanel player_;

 public:
  const PlayerPanel& player() const { return player_; }
  const View3DPanel& view3d() const { return view3d_; }

 private:
  std::string name_edit_;  // the project-name field's text
  bool editing_name_ = false;
};

// Every shortcut and mouse gesture, from the actions table (help_panel.cc).
class HelpPanel : public Panel {
 public:
  const char* Name() const override { return "Help"; }
  void Draw(PanelContext& ctx) override;
};

// The undo history; click an entry to see it, no jump (history_panel.cc).
class HistoryPanel : public Panel {
 public:
  const char* Name() const override { return "History"; }
  void Draw(PanelContext& ctx) override;
};

// The selected person's numbers over time: eq. 6 and eq. 3 cost terms from the
// tracker, fit status and per-joint residuals, bone lengths (inspector_panel.cc).
// Clicking a plot moves to that frame.
class InspectorPanel : public Panel {
 public:
  const char* Name() const override { return "Inspector"; }
  void Draw(PanelContext& ctx) override;
};

// The inspector's line for a fitted frame: "Frame N: <status>" and what the fit
// decided there (the backward pass, legs from the other pass, un-swapped groups, ...).
std::string InspectorFitFrameLine(const FitFrame& frame, int index);

// The "unsaved changes" question (confirm_dialog.cc).
class ConfirmPanel : public Panel {
 public:
  const char* Name() const override { return "Confirm"; }
  void Draw(PanelContext& ctx) override;
};

// A small ImGui file browser for Open / Save As (bookworm has no file-dialog library)
// (file_browser.cc).
// File › New project from videos, Import detections, Export results (ui/project_files.h).
class FilesDialogsPanel : public Panel {
 public:
  FilesDialogsPanel();
  ~FilesDialogsPanel() override;
  const char* Name() const override { return "Files"; }
  void Draw(PanelContext& ctx) override;

  // The dialogs' path fields the file browser can fill (ViewSettings::pick_field).
  enum PathFieldId { kVideoA = 1, kVideoB, kRigFile, kProjectFile, kImportPath, kExportDir };
  const NewProjectForm& new_project_form() const;  // for tests

 private:
  std::string* Field(int field);
  struct Forms;
  std::unique_ptr<Forms> forms_;
};

class FileBrowserPanel : public Panel {
 public:
  const char* Name() const override { return "File browser"; }
  void Draw(PanelContext& ctx) override;

  struct Entry {
    std::string name;
    bool is_dir = false;
    std::uintmax_t size = 0;
  };
  // Folders first, then files, each sorted by name; hidden entries ("." prefix)
  // skipped; with `projects_only`, only *.json files. Unreadable folders give {}.
  static std::vector<Entry> List(const std::filesystem::path& dir, bool projects_only);

 private:
  void Open(const PanelContext& ctx);
  void Navigate(const std::filesystem::path& dir);
  void Accept(PanelContext& ctx, const std::filesystem::path& file);

  FileBrowserMode mode_ = FileBrowserMode::kClosed;
  std::filesystem::path dir_;
  std::vector<Entry> entries_;
  std::string path_buf_, name_buf_, error_;
  int selected_ = -1;
  bool projects_only_ = true;
};

}  // namespace panopose::ui
