#include "ui/panels.h"

namespace panopose::ui {

void HistoryPanel::Draw(PanelContext& ctx) {
  if (!ctx.view.show_history) return;
  const Layout& l = ctx.layout;
  ImGui::SetNextWindowPos(ImVec2(l.central_pos.x + l.central_size.x - 16.f, l.central_pos.y + 48.f),
                          ImGuiCond_Appearing, ImVec2(1.f, 0.f));
  ImGui::SetNextWindowSize(ImVec2(340, 260), ImGuiCond_Appearing);
  if (ImGui::Begin("Edit history", &ctx.view.show_history, ImGuiWindowFlags_NoCollapse)) {
    const CommandStack& h = ctx.state.history;
    if (h.size() == 0) ImGui::TextDisabled("No edits yet.");
    for (size_t i = 0; i < h.size(); ++i) {
      const bool applied = i < h.position();
      if (!applied) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::Text("%2zu  %s%s", i + 1, h.at(i).Name().c_str(), applied ? "" : "  (undone)");
      if (!applied) ImGui::PopStyleColor();
    }
  }
  ImGui::End();
}

}  // namespace panopose::ui
