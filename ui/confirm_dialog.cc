#include "ui/app_commands.h"
#include "ui/panels.h"

namespace panopose::ui {

void ConfirmPanel::Draw(PanelContext& ctx) {
  const auto& confirm = ctx.state.confirm;
  constexpr const char* kId = "Confirm###confirm";
  if (confirm && !ImGui::IsPopupOpen(kId)) ImGui::OpenPopup(kId);
  const ImVec2 c(ctx.layout.display_size.x * 0.5f, ctx.layout.display_size.y * 0.5f);
  ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(kId, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (!confirm) {  // answered (or dismissed by a command) last frame
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  ImGui::TextColored(ImVec4(0.40f, 0.70f, 1.00f, 1.f), "%s", confirm->title.c_str());
  ImGui::Separator();
  ImGui::TextUnformatted(confirm->text.c_str());
  ImGui::Spacing();
  const bool can_save = confirm->offer_save && ctx.state.project && !ctx.state.project->file.empty();
  if (can_save && ImGui::Button("Save first", ImVec2(110, 0))) {
    ctx.commands.Emplace<SaveProjectCommand>();
    ctx.commands.Emplace<DismissConfirmCommand>();
  }
  if (can_save) ImGui::SameLine();
  if (ImGui::Button(confirm->accept_label.c_str(), ImVec2(110, 0))) ctx.commands.Push(confirm->on_discard());
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(110, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
    ctx.commands.Emplace<DismissConfirmCommand>();
  ImGui::EndPopup();
}

}  // namespace panopose::ui
