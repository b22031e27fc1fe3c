#include <algorithm>
#include <cstdlib>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/app_commands.h"
#include "ui/panels.h"

namespace panopose::ui {
namespace fs = std::filesystem;

std::vector<FileBrowserPanel::Entry> FileBrowserPanel::List(const fs::path& dir,
                                                            bool projects_only) {
  std::vector<Entry> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    Entry e;
    e.name = it->path().filename().string();
    if (e.name.empty() || e.name[0] == '.') continue;
    std::error_code ec2;
    e.is_dir = it->is_directory(ec2);
    if (!e.is_dir) {
      if (projects_only && it->path().extension() != ".json") continue;
      e.size = it->file_size(ec2);
      if (ec2) e.size = 0;
    }
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) {
    if (a.is_dir != b.is_dir) return a.is_dir;
    return a.name < b.name;
  });
  return out;
}

void FileBrowserPanel::Navigate(const fs::path& dir) {
  std::error_code ec;
  fs::path d = fs::weakly_canonical(dir, ec);
  if (ec || !fs::is_directory(d, ec)) {
    error_ = "Not a folder: " + dir.string();
    return;
  }
  dir_ = d;
  path_buf_ = dir_.string();
  entries_ = List(dir_, projects_only_);
  selected_ = -1;
  error_.clear();
}

void FileBrowserPanel::Open(const PanelContext& ctx) {
  mode_ = ctx.view.file_browser;
  const auto& p = ctx.state.project;
  std::error_code ec;
  fs::path start = (p && !p->file.empty()) ? fs::absolute(p->file, ec).parent_path()
                                           : fs::current_path(ec);
  if (mode_ == FileBrowserMode::kPick) projects_only_ = false;  // videos, rigs, folders
  Navigate(start);
  name_buf_.clear();
  if (mode_ == FileBrowserMode::kSaveAs && p)
    name_buf_ = p->file.empty() ? p->name + ".json" : p->file.filename().string();
}

void FileBrowserPanel::Accept(PanelContext& ctx, const fs::path& file) {
  if (mode_ == FileBrowserMode::kPick) {
    ctx.view.picked = file.string();
  } else if (mode_ == FileBrowserMode::kOpen) {
    ctx.commands.Emplace<OpenProjectCommand>(file);
  } else {
    fs::path f = file;
    if (f.extension().empty()) f += ".json";
    ctx.commands.Emplace<SaveProjectCommand>(f);
  }
  ctx.view.file_browser = FileBrowserMode::kClosed;
}

void FileBrowserPanel::Draw(PanelContext& ctx) {
  if (ctx.view.file_browser == FileBrowserMode::kClosed) {
    mode_ = FileBrowserMode::kClosed;
    return;
  }
  if (mode_ != ctx.view.file_browser) Open(ctx);
  const bool saving = mode_ == FileBrowserMode::kSaveAs;

  const ImVec2 c(ctx.layout.display_size.x * 0.5f, ctx.layout.display_size.y * 0.5f);
  ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(680, 460), ImGuiCond_Appearing);
  bool open = true;
  const bool picking = mode_ == FileBrowserMode::kPick;
  const char* title = saving    ? "Save project as###filebrowser"
                      : picking ? "Choose a file or folder###filebrowser"
                                : "Open project###filebrowser";
  if (ImGui::Begin(title, &open, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
    if (ImGui::Button("Up")) Navigate(dir_.parent_path());
    ImGui::SameLine();
    if (ImGui::Button("Home"))
      if (const char* h = std::getenv("HOME")) Navigate(h);
    ImGui::SameLine();
    if (ImGui::Button("Refresh")) Navigate(dir_);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##path", &path_buf_, ImGuiInputTextFlags_EnterReturnsTrue))
      Navigate(path_buf_);

    const float footer = ImGui::GetFrameHeightWithSpacing() * 2.f + 8.f;
    const ImGuiTableFlags tflags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                   ImGuiTableFlags_BordersOuter | ImGuiTableFlags_SizingStretchProp;
    fs::path chosen, enter;
    if (ImGui::BeginTable("entries", 2, tflags, ImVec2(0, -footer))) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("Name", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableSetupColumn("Size", ImGuiTableColumnFlags_WidthFixed, 90.f);
      ImGui::TableHeadersRow();
      for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
        const Entry& e = entries_[i];
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        const std::string label = (e.is_dir ? "[dir]  " : "       ") + e.name;
        if (ImGui::Selectable(label.c_str(), selected_ == i,
                              ImGuiSelectableFlags_SpanAllColumns |
                                  ImGuiSelectableFlags_AllowDoubleClick)) {
          selected_ = i;
          if (!e.is_dir) name_buf_ = e.name;
          if (ImGui::IsMouseDoubleClicked(0)) (e.is_dir ? enter : chosen) = dir_ / e.name;
        }
        ImGui::TableSetColumnIndex(1);
        if (!e.is_dir) ImGui::TextDisabled("%.1f kB", e.size / 1024.0);
      }
      if (entries_.empty()) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextDisabled(projects_only_ ? "No project files (*.json) here." : "Empty folder.");
      }
      ImGui::EndTable();
    }
    if (!enter.empty()) Navigate(enter);

    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("File name");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    const bool enter_name =
        ImGui::InputText("##name", &name_buf_, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Checkbox("Project files only (*.json)", &projects_only_)) Navigate(dir_);
    if (!error_.empty()) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.f, 0.45f, 0.4f, 1.f), "%s", error_.c_str());
    }
    const float bw = 96.f;
    ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 2 * bw - ImGui::GetStyle().ItemSpacing.x);
    if (picking) {
      ImGui::SameLine();
      if (ImGui::Button("Use this folder")) chosen = dir_;
    }
    const bool ok = ImGui::Button(saving ? "Save" : picking ? "Choose" : "Open", ImVec2(bw, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(bw, 0)) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
      open = false;
    if ((ok || enter_name) && !name_buf_.empty()) {
      const fs::path p = fs::path(name_buf_).is_absolute() ? fs::path(name_buf_) : dir_ / name_buf_;
      std::error_code ec;
      if (fs::is_directory(p, ec)) Navigate(p);
      else chosen = p;
    }
    if (!chosen.empty()) Accept(ctx, chosen);
  }
  ImGui::End();
  if (!open) ctx.view.file_browser = FileBrowserMode::kClosed;
}

}  // namespace panopose::ui
