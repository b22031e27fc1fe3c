#include <cstdio>

#include "ui/app_commands.h"
#include "ui/panels.h"

namespace panopose::ui {

void StatusBarPanel::Draw(PanelContext& ctx) {
  if (!ctx.view.show_status_bar) return;
  const Layout& l = ctx.layout;
  ImGui::SetNextWindowPos(ImVec2(0, l.display_size.y - l.status_bar_height));
  ImGui::SetNextWindowSize(ImVec2(l.display_size.x, l.status_bar_height));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::GetStyleColorVec4(ImGuiCol_MenuBarBg));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoFocusOnAppearing;
  if (ImGui::Begin("##statusbar", nullptr, flags)) {
    const AppState& s = ctx.state;
    // Left: the last message.
    if (s.status.is_error)
      ImGui::TextColored(ImVec4(1.f, 0.45f, 0.4f, 1.f), "%s", s.status.text.c_str());
    else if (!s.status.text.empty())
      ImGui::TextUnformatted(s.status.text.c_str());
    else
      ImGui::TextDisabled("Ready");

    // Middle: background tasks, each with progress and a cancel button.
    float x = l.display_size.x * 0.45f;
    for (const TaskInfo& t : ctx.tasks.Snapshot()) {
      ImGui::SameLine(x);
      ImGui::PushID(t.id);
      char overlay[64];
      std::snprintf(overlay, sizeof(overlay), "%.0f%%", t.progress * 100.f);
      ImGui::SetNextItemWidth(120);
      ImGui::ProgressBar(t.progress, ImVec2(120, 0), overlay);
      ImGui::SameLine();
      ImGui::Text("%s%s", t.name.c_str(), t.cancelling ? " (cancelling)" : "");
      ImGui::SameLine();
      if (ImGui::SmallButton("Cancel")) ctx.tasks.Cancel(t.id);
      ImGui::PopID();
      x = ImGui::GetItemRectMax().x + 16.f;
    }

    // Right: frame and (outside deterministic mode) frame rate.
    char right[96];
    if (s.HasProject() && s.FrameCount() > 0)
      std::snprintf(right, sizeof(right), "Frame %d of 0\xE2\x80\x93%d", s.frame, s.FrameCount() - 1);
    else if (s.HasProject())
      std::snprintf(right, sizeof(right), "Frame count unknown");
    else
      std::snprintf(right, sizeof(right), "No project");
    char fps[32] = "";
    if (!ctx.view.deterministic)
      std::snprintf(fps, sizeof(fps), "   %.0f fps", ImGui::GetIO().Framerate);
    char text[160];
    std::snprintf(text, sizeof(text), "%s%s%s", s.Dirty() ? "Unsaved changes   " : "", right, fps);
    ImGui::SameLine(l.display_size.x - ImGui::CalcTextSize(text).x - 12.f);
    ImGui::TextUnformatted(text);
  }
  ImGui::End();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar(2);
}

}  // namespace panopose::ui
