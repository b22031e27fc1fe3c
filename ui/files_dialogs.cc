// The File menu's dialogs: New project from videos, Import detections, Export
// results. Their fields are presentation state (this panel's); the buttons emit
// commands, or submit a background task whose result is a command.
#include <cstring>

#include "engine/core/error.h"
#include "ui/app_commands.h"
#include "ui/panels.h"
#include "ui/project_files.h"

namespace panopose::ui {
namespace {

// A typed path with a "Browse…" button that opens the file browser to fill it.
void PathField(PanelContext& ctx, int field, const char* label, std::string* value, const char* hint) {
  char buf[1024];
  std::strncpy(buf, value->c_str(), sizeof buf - 1);
  buf[sizeof buf - 1] = 0;
  ImGui::SetNextItemWidth(420);
  if (ImGui::InputTextWithHint(label, hint, buf, sizeof buf)) *value = buf;
  ImGui::SameLine();
  ImGui::PushID(field);
  if (ImGui::SmallButton("Browse\xE2\x80\xA6")) {
    ctx.view.pick_field = field;
    ctx.view.file_browser = FileBrowserMode::kPick;
  }
  ImGui::PopID();
}

const char* kFormatLabels[] = {"OpenPose JSON folder", "COCO JSON file", "Instance PNG folder"};
const DetectionFormat kFormats[] = {DetectionFormat::kOpenPoseJson, DetectionFormat::kCocoJson,
                                    DetectionFormat::kInstancePng};

}  // namespace

struct FilesDialogsPanel::Forms {
  NewProjectForm project;
  int import_camera = 0, import_format = 0;
  std::string import_path;
  std::string export_dir = "export";
  ExportSelection export_what;
};

std::string* FilesDialogsPanel::Field(int field) {
  Forms& f = *forms_;
  switch (field) {
    case kVideoA: return &f.project.video_a;
    case kVideoB: return &f.project.video_b;
    case kRigFile: return &f.project.rig_file;
    case kProjectFile: return &f.project.project_file;
    case kImportPath: return &f.import_path;
    case kExportDir: return &f.export_dir;
    default: return nullptr;
  }
}

const NewProjectForm& FilesDialogsPanel::new_project_form() const { return forms_->project; }

FilesDialogsPanel::FilesDialogsPanel() : forms_(std::make_unique<Forms>()) {}
FilesDialogsPanel::~FilesDialogsPanel() = default;

void FilesDialogsPanel::Draw(PanelContext& ctx) {
  Forms& f = *forms_;
  if (ctx.view.picked) {  // the file browser's choice for one of our fields
    if (std::string* field = Field(ctx.view.pick_field)) *field = *ctx.view.picked;
    ctx.view.picked.reset();
    ctx.view.pick_field = -1;
  }
  const ImVec2 c(ctx.layout.display_size.x * 0.5f, ctx.layout.display_size.y * 0.5f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse;
  if (ctx.view.show_new_project) {
    ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("New project from videos", &ctx.view.show_new_project, flags)) {
      NewProjectForm& p = f.project;
      char name[256];
      std::strncpy(name, p.name.c_str(), sizeof name - 1);
      name[sizeof name - 1] = 0;
      ImGui::SetNextItemWidth(420);
      if (ImGui::InputText("Name", name, sizeof name)) p.name = name;
      PathField(ctx, kVideoA, "Video, camera 1", &p.video_a, "/path/to/left.mp4");
      PathField(ctx, kVideoB, "Video, camera 2", &p.video_b, "/path/to/right.mp4");
      PathField(ctx, kRigFile, "Rig file (optional)", &p.rig_file,
                "empty: a stereo 360 rig from the fields below");
      ImGui::BeginDisabled(!p.rig_file.empty());
      ImGui::SetNextItemWidth(120);
      ImGui::InputDouble("Baseline (m)", &p.baseline_m, 0.1, 1.0, "%.2f");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120);
      ImGui::InputDouble("Camera height (m)", &p.height_m, 0.1, 1.0, "%.2f");
      ImGui::EndDisabled();
      PathField(ctx, kProjectFile, "Project file", &p.project_file, "/path/to/new.panopose.json");
      ImGui::Spacing();
      if (ImGui::Button("Create and open", ImVec2(160, 0))) {
        ctx.commands.Emplace<CreateProjectCommand>(p);
        ctx.view.show_new_project = false;
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(100, 0))) ctx.view.show_new_project = false;
    }
    ImGui::End();
  }
  if (ctx.view.show_import && ctx.state.project) {
    ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Import detections", &ctx.view.show_import, flags)) {
      const Rig& rig = ctx.state.project->rig;
      f.import_camera = std::clamp(f.import_camera, 0, std::max(0, int(rig.cameras.size()) - 1));
      ImGui::SetNextItemWidth(200);
      if (ImGui::BeginCombo("Camera",
                            rig.cameras.empty() ? "" : rig.cameras[f.import_camera].name.c_str())) {
        for (int i = 0; i < int(rig.cameras.size()); ++i)
          if (ImGui::Selectable(rig.cameras[i].name.c_str(), i == f.import_camera))
            f.import_camera = i;
        ImGui::EndCombo();
      }
      ImGui::SetNextItemWidth(200);
      ImGui::Combo("Format", &f.import_format, kFormatLabels, 3);
      PathField(ctx, kImportPath, "Path", &f.import_path, "a folder, or the COCO file");
      if (ImGui::Button("Import", ImVec2(120, 0)) && !rig.cameras.empty()) {
        SubmitImportDetections(
            ctx.tasks, *ctx.state.project,
            {rig.cameras[f.import_camera].name, kFormats[f.import_format], f.import_path});
        ctx.view.show_import = false;
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(100, 0))) ctx.view.show_import = false;
    }
    ImGui::End();
  }
  if (ctx.view.show_export && ctx.state.project) {
    ImGui::SetNextWindowPos(c, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Export results", &ctx.view.show_export, flags)) {
      PathField(ctx, kExportDir, "Folder", &f.export_dir, "relative to the project's folder");
      ImGui::Checkbox("Tracks JSON", &f.export_what.tracks_json);
      ImGui::SameLine();
      ImGui::Checkbox("Tracks MOTChallenge CSV", &f.export_what.tracks_mot);
      ImGui::Checkbox("Skeletons: BVH, TRC, CSV, JSON per person", &f.export_what.skeletons);
      if (ImGui::Button("Export", ImVec2(120, 0))) {
        SubmitExportResults(ctx.tasks, ctx.state, f.export_dir, f.export_what);
        ctx.view.show_export = false;
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(100, 0))) ctx.view.show_export = false;
    }
    ImGui::End();
  }
}

}  // namespace panopose::ui
