#include <cmath>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/sync_estimate.h"
#include "ui/panels.h"

namespace panopose::ui {
namespace fs = std::filesystem;
namespace {

const ImVec4 kAccent(0.40f, 0.70f, 1.00f, 1.f);
const ImVec4 kWarn(1.f, 0.62f, 0.30f, 1.f);

void Heading(const char* text) {
  ImGui::Spacing();
  ImGui::TextColored(kAccent, "%s", text);
  ImGui::Separator();
}

void CamerasTable(const Project& p) {
  const ImGuiTableFlags f = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                            ImGuiTableFlags_BordersOuter | ImGuiTableFlags_SizingStretchProp;
  if (!ImGui::BeginTable("cameras", 5, f)) return;
  ImGui::TableSetupColumn("Camera");
  ImGui::TableSetupColumn("Role");
  ImGui::TableSetupColumn("Model");
  ImGui::TableSetupColumn("Position x, y, z (m)");
  ImGui::TableSetupColumn("Yaw, pitch, roll (\xC2\xB0)");
  ImGui::TableHeadersRow();
  for (const RigCamera& c : p.rig.cameras) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(c.name.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(ToString(c.role).c_str());
    ImGui::TableNextColumn();
    if (c.model)
      ImGui::Text("%s %d\xC3\x97%d", ToString(c.model->kind()).c_str(), c.model->width(),
                  c.model->height());
    ImGui::TableNextColumn();
    ImGui::Text("%.2f, %.2f, %.2f", c.position.x(), c.position.y(), c.position.z());
    ImGui::TableNextColumn();
    if (c.yaw_pitch_roll_deg)
      ImGui::Text("%.1f, %.1f, %.1f", c.yaw_pitch_roll_deg->x(), c.yaw_pitch_roll_deg->y(),
                  c.yaw_pitch_roll_deg->z());
    else
      ImGui::TextDisabled("(rotation matrix)");
  }
  ImGui::EndTable();
}

void VideosTable(const Project& p, PanelContext& ctx) {
  if (p.videos.empty()) {
    ImGui::TextDisabled("No videos yet.");
    return;
  }
  const ImGuiTableFlags f = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                            ImGuiTableFlags_BordersOuter | ImGuiTableFlags_SizingStretchProp;
  if (!ImGui::BeginTable("videos", 4, f)) return;
  ImGui::TableSetupColumn("Camera", ImGuiTableColumnFlags_WidthFixed, 110.f);
  ImGui::TableSetupColumn("File", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("Status", ImGuiTableColumnFlags_WidthFixed, 80.f);
  ImGui::TableSetupColumn("Sync offset (frames)", ImGuiTableColumnFlags_WidthFixed, 170.f);
  ImGui::TableHeadersRow();
  for (const VideoSource& v : p.videos) {
    ImGui::PushID(v.camera.c_str());
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(v.camera.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(v.path.generic_string().c_str());
    ImGui::TableNextColumn();
    std::error_code ec;
    if (fs::exists(p.Resolve(v.path), ec)) ImGui::TextUnformatted("found");
    else ImGui::TextColored(kWarn, "missing");
    ImGui::TableNextColumn();
    int offset = v.time_offset_frames;
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputInt("##offset", &offset) && offset != v.time_offset_frames)
      ctx.commands.Emplace<SetVideoOffsetCommand>(v.camera, offset);
    ImGui::PopID();
  }
  ImGui::EndTable();
  if (p.videos.size() >= 2) {
    bool running = false;
    for (const TaskInfo& t : ctx.tasks.Snapshot()) running = running || t.name == "Estimating sync";
    ImGui::BeginDisabled(running);
    if (ImGui::Button(running ? "Estimating sync\xE2\x80\xA6###syncest" : "Estimate sync from motion###syncest"))
      SubmitSyncEstimate(ctx.tasks, ctx.state);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::TextDisabled("cross-correlates the videos' frame differences; proposes %s's offset",
                        p.videos[1].camera.c_str());
  }
}

}  // namespace

void CentralPanel::DrawEmptyPage(PanelContext& ctx) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const char* line1 = "No project";
  const char* line2 = "File \xE2\x80\xBA Open, or run with a project file:  panopose PROJECT.json";
  const float block_h = ImGui::GetTextLineHeightWithSpacing() * 4 + ImGui::GetFrameHeight();
  ImGui::SetCursorPosY(ImGui::GetCursorPosY() + std::max(0.f, (avail.y - block_h) * 0.42f));
  auto centred = [&](const char* t, const ImVec4* color) {
    ImGui::SetCursorPosX((avail.x - ImGui::CalcTextSize(t).x) * 0.5f);
    if (color) ImGui::TextColored(*color, "%s", t);
    else ImGui::TextDisabled("%s", t);
  };
  ImGui::SetWindowFontScale(1.6f);
  centred(line1, &kAccent);
  ImGui::SetWindowFontScale(1.f);
  ImGui::Spacing();
  centred(line2, nullptr);
  ImGui::Spacing();
  ImGui::Spacing();
  const float bw = 150.f, gap = ImGui::GetStyle().ItemSpacing.x;
  ImGui::SetCursorPosX((avail.x - 2 * bw - gap) * 0.5f);
  if (ImGui::Button("New project", ImVec2(bw, 0))) Trigger(Action::kNewProject, ctx);
  ImGui::SameLine();
  if (ImGui::Button("Open\xE2\x80\xA6", ImVec2(bw, 0))) Trigger(Action::kOpenProject, ctx);
  if (!ctx.state.recent.empty()) {
    ImGui::Spacing();
    centred("Recent", nullptr);
    for (const auto& f : ctx.state.recent) {
      const std::string s = f.string();
      ImGui::SetCursorPosX((avail.x - ImGui::CalcTextSize(s.c_str()).x) * 0.5f);
      if (ImGui::Selectable(s.c_str(), false, 0, ImGui::CalcTextSize(s.c_str())))
        ctx.commands.Emplace<OpenProjectCommand>(f);
    }
  }
}

void CentralPanel::DrawProjectPage(PanelContext& ctx) {
  const Project& p = *ctx.state.project;
  // Name: edited locally, committed as one undoable command when the field is left.
  if (!editing_name_) name_edit_ = p.name;
  ImGui::AlignTextToFramePadding();
  ImGui::TextColored(kAccent, "Project");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(320);
  ImGui::InputText("##name", &name_edit_);
  editing_name_ = ImGui::IsItemActive();
  if (ImGui::IsItemDeactivatedAfterEdit() && !name_edit_.empty() && name_edit_ != p.name)
    ctx.commands.Emplace<RenameProjectCommand>(name_edit_);
  ImGui::SameLine();
  if (p.file.empty()) ImGui::TextColored(kWarn, "not saved yet");
  else ImGui::TextDisabled("%s", p.file.string().c_str());

  Heading("Summary");
  const int n_in = static_cast<int>(p.rig.InputCameras().size());
  const int n_eval = static_cast<int>(p.rig.EvaluationCameras().size());
  ImGui::Text("Cameras   %d input, %d evaluation", n_in, n_eval);
  if (n_in >= 2) {
    const auto in = p.rig.InputCameras();
    ImGui::SameLine();
    ImGui::TextDisabled("   (baseline %s\xE2\x80\x93%s %.2f m)", p.rig.cameras[in[0]].name.c_str(),
                        p.rig.cameras[in[1]].name.c_str(), p.rig.Baseline(in[0], in[1]));
  }
  ImGui::Text("Videos    %d", static_cast<int>(p.videos.size()));
  if (p.frame_count > 0)
    ImGui::Text("Frames    %d at %.2f fps (%.1f s)", p.frame_count, p.fps, p.frame_count / p.fps);
  else
    ImGui::Text("Frames    unknown (read from the videos) at %.2f fps", p.fps);
  ImGui::Text("Detections %d source(s)    Edits %d", static_cast<int>(p.detections.size()),
              static_cast<int>(p.edits.size()));

  Heading("Rig");
  CamerasTable(p);
  Heading("Videos");
  VideosTable(p, ctx);
}

void CentralPanel::Draw(PanelContext& ctx) {
  const Layout& l = ctx.layout;
  ImGui::SetNextWindowPos(l.central_pos);
  ImGui::SetNextWindowSize(l.central_size);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  const bool visible = ImGui::Begin("##central", nullptr, flags);
  ImGui::PopStyleVar(2);
  if (visible && ImGui::BeginTabBar("central_tabs")) {
    auto tab_flags = [&](CentralTab t) {
      return (ctx.view.tab_changed && ctx.view.tab == t) ? ImGuiTabItemFlags_SetSelected : 0;
    };
    if (ctx.state.HasProject() &&
        ImGui::BeginTabItem("Player", nullptr, tab_flags(CentralTab::kPlayer))) {
      if (!ctx.view.tab_changed) ctx.view.tab = CentralTab::kPlayer;
      player_.Draw(ctx);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Project", nullptr, tab_flags(CentralTab::kProject))) {
      if (!ctx.view.tab_changed) ctx.view.tab = CentralTab::kProject;
      ImGui::BeginChild("project_page", ImVec2(0, 0), false);
      if (ctx.state.HasProject()) DrawProjectPage(ctx);
      else DrawEmptyPage(ctx);
      ImGui::EndChild();
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("3D view", nullptr, tab_flags(CentralTab::k3D))) {
      if (!ctx.view.tab_changed) ctx.view.tab = CentralTab::k3D;
      view3d_.Draw(ctx);
      ImGui::EndTabItem();
    }
    ctx.view.tab_changed = false;
    ImGui::EndTabBar();
  }
  ImGui::End();
}

}  // namespace panopose::ui
