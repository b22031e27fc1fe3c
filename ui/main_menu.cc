#include <string>

#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/panels.h"

namespace panopose::ui {
namespace {

void Item(const char* label, Action action, PanelContext& ctx) {
  if (ImGui::MenuItem(label, ShortcutKeys(action), false, Enabled(action, ctx.state)))
    Trigger(action, ctx);
}

void FileMenu(PanelContext& ctx) {
  if (!ImGui::BeginMenu("File")) return;
  Item("New", Action::kNewProject, ctx);
  if (ImGui::MenuItem("New project from videos\xE2\x80\xA6")) ctx.view.show_new_project = true;
  Item("Open\xE2\x80\xA6", Action::kOpenProject, ctx);
  if (ImGui::BeginMenu("Recent", !ctx.state.recent.empty())) {
    for (const auto& f : ctx.state.recent)
      if (ImGui::MenuItem(f.filename().string().c_str(), nullptr)) {
        ctx.commands.Emplace<OpenProjectCommand>(f);
      } else if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s", f.string().c_str());
      }
    ImGui::EndMenu();
  }
  ImGui::Separator();
  Item("Save", Action::kSave, ctx);
  Item("Save As\xE2\x80\xA6", Action::kSaveAs, ctx);
  ImGui::Separator();
  if (ImGui::MenuItem("Import detections\xE2\x80\xA6", nullptr, false, ctx.state.HasProject()))
    ctx.view.show_import = true;
  if (ImGui::MenuItem("Export results\xE2\x80\xA6", nullptr, false, ctx.state.HasProject()))
    ctx.view.show_export = true;
  ImGui::Separator();
  Item("Quit", Action::kQuit, ctx);
  ImGui::EndMenu();
}

void EditMenu(PanelContext& ctx) {
  if (!ImGui::BeginMenu("Edit")) return;
  const Command* u = ctx.state.history.NextUndo();
  const Command* r = ctx.state.history.NextRedo();
  const std::string undo = u ? "Undo " + u->Name() : std::string("Undo");
  const std::string redo = r ? "Redo " + r->Name() : std::string("Redo");
  Item(undo.c_str(), Action::kUndo, ctx);
  Item(redo.c_str(), Action::kRedo, ctx);
  ImGui::Separator();
  ImGui::MenuItem("History", ShortcutKeys(Action::kToggleHistory), &ctx.view.show_history);
  ImGui::EndMenu();
}

void ViewMenu(PanelContext& ctx) {
  if (!ImGui::BeginMenu("View")) return;
  if (ImGui::MenuItem("Player", ShortcutKeys(Action::kShowPlayerTab), ctx.view.tab == CentralTab::kPlayer,
                      Enabled(Action::kShowPlayerTab, ctx.state)))
    Trigger(Action::kShowPlayerTab, ctx);
  if (ImGui::MenuItem("Project", ShortcutKeys(Action::kShowProjectTab),
                      ctx.view.tab == CentralTab::kProject))
    Trigger(Action::kShowProjectTab, ctx);
  if (ImGui::MenuItem("3D view", ShortcutKeys(Action::kShow3DTab), ctx.view.tab == CentralTab::k3D))
    Trigger(Action::kShow3DTab, ctx);
  ImGui::Separator();
  ImGui::MenuItem("Floor grid", nullptr, &ctx.view.show_grid);
  ImGui::MenuItem("Camera labels", nullptr, &ctx.view.show_camera_labels);
  ImGui::MenuItem("Ground-truth skeletons (3D)", ShortcutKeys(Action::kToggleGroundTruth),
                  &ctx.view.show_ground_truth, ctx.state.tracking.ground_truth != nullptr);
  ImGui::MenuItem("Ground-truth joints (Player)", nullptr, &ctx.view.player.overlays.ground_truth,
                  ctx.state.tracking.ground_truth != nullptr);
  ImGui::MenuItem("Status bar", nullptr, &ctx.view.show_status_bar);
  ImGui::MenuItem("Edit history", ShortcutKeys(Action::kToggleHistory), &ctx.view.show_history);
  ImGui::MenuItem("Inspector", nullptr, &ctx.view.show_inspector);
  ImGui::EndMenu();
}

void ToolsMenu(PanelContext& ctx) {
  if (!ImGui::BeginMenu("Tools")) return;
  Item("Fit skeletons", Action::kFitSkeletons, ctx);
  ImGui::MenuItem("Re-fit after edits", nullptr, &ctx.view.auto_refit);
  ImGui::Separator();
  ImGui::MenuItem("Move joints (Player)", ShortcutKeys(Action::kToggleMoveJoints), &ctx.view.player.move_joints);
  ImGui::Separator();
  Item("Previous automatic repair", Action::kPrevRepair, ctx);
  Item("Next automatic repair", Action::kNextRepair, ctx);
  ImGui::EndMenu();
}

void HelpMenu(PanelContext& ctx) {
  if (!ImGui::BeginMenu("Help")) return;
  ImGui::MenuItem("Shortcuts", ShortcutKeys(Action::kHelp), &ctx.view.show_help);
  ImGui::Separator();
  ImGui::TextDisabled("panopose %s", PANOPOSE_VERSION);
  ImGui::EndMenu();
}

}  // namespace

void MainMenuPanel::Draw(PanelContext& ctx) {
  if (!ImGui::BeginMainMenuBar()) return;
  FileMenu(ctx);
  EditMenu(ctx);
  ViewMenu(ctx);
  ToolsMenu(ctx);
  HelpMenu(ctx);
  ImGui::EndMainMenuBar();
}

}  // namespace panopose::ui
