#include <cstring>

#include "ui/actions.h"
#include "ui/panels.h"

namespace panopose::ui {

void HelpPanel::Draw(PanelContext& ctx) {
  if (!ctx.view.show_help) return;
  const ImVec2 c(ctx.layout.display_size.x * 0.5f, ctx.layout.display_size.y * 0.5f);
  ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(580, 0), ImGuiCond_Appearing);
  if (ImGui::Begin("Help \xE2\x80\x94 shortcuts", &ctx.view.show_help,
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH |
                                  ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("shortcuts", 2, flags)) {
      ImGui::TableSetupColumn("Keys", ImGuiTableColumnFlags_WidthFixed, 190.f);
      ImGui::TableSetupColumn("Action");
      const char* group = "";
      for (const Shortcut& s : Shortcuts()) {
        if (std::strcmp(group, s.group) != 0) {
          group = s.group;
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextColored(ImGui::GetStyleColorVec4(ImGuiCol_CheckMark), "%s", group);
        }
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(s.keys);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(s.description);
      }
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(ImGui::GetStyleColorVec4(ImGuiCol_CheckMark), "Mouse");
      for (const MouseGesture& g : MouseGestures()) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(g.gesture);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(g.description);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace panopose::ui
