#include "ui/project_files.h"

#include <algorithm>
#include <system_error>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/export/skeleton_export.h"
#include "engine/io/import_coco.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/import_openpose.h"
#include "engine/track/track_project.h"
#include "engine/video/video_reader.h"
#include "ui/app_commands.h"
#include "ui/app_state.h"
#include "ui/autosave.h"

namespace panopose::ui {
namespace fs = std::filesystem;

Project ProjectFromForm(const NewProjectForm& f) {
  if (f.project_file.empty()) throw Error("New project: choose where to save the project file");
  if (f.video_a.empty() || f.video_b.empty())
    throw Error("New project: choose a video for each camera");
  const VideoInfo a = VideoReader(f.video_a).info();  // throws naming the file
  const VideoInfo b = VideoReader(f.video_b).info();
  Project p;
  p.name = f.name.empty() ? fs::path(f.project_file).stem().string() : f.name;
  if (!f.rig_file.empty()) {
    p.rig = LoadRig(f.rig_file);  // throws naming the file
    if (p.rig.InputCameras().size() < 2)
      throw Error(f.rig_file + ": the rig needs two input cameras");
  } else {
    if (!(f.baseline_m > 0) || !(f.height_m > 0))
      throw Error("New project: baseline and camera height must be positive");
    Stereo360RigOptions o;
    o.baseline_m = f.baseline_m;
    o.height_m = f.height_m;
    o.width = a.width;
    o.height = a.height;
    p.rig = MakeStereo360Rig(o);
  }
  const std::vector<int> inputs = p.rig.InputCameras();
  const fs::path dir = fs::absolute(f.project_file).parent_path();
  auto rel = [&](const std::string& v) {
    return fs::absolute(v).lexically_normal().lexically_proximate(dir);
  };
  p.videos.push_back({p.rig.cameras[inputs[0]].name, rel(f.video_a), 0});
  p.videos.push_back({p.rig.cameras[inputs[1]].name, rel(f.video_b), 0});
  p.fps = a.fps > 0 ? a.fps : 30.0;
  p.frame_count = std::min(a.frame_count, b.frame_count);
  return p;
}

void CreateProjectCommand::Do(AppState& s) {
  if (!force_ && s.Dirty()) {
    s.confirm =
        PendingConfirm{"\"" + s.project->name +
                           "\" has unsaved changes.\nStart a new project anyway and lose them?",
                       [f = form_] { return std::make_unique<CreateProjectCommand>(f, true); }};
    return;
  }
  Project p = ProjectFromForm(form_);
  const fs::path file = fs::absolute(form_.project_file);
  p.file = file;  // video paths are relative to its folder already
  SaveProject(&p, file);
  AdoptOpenedProject(s, LoadProject(file), file);  // exactly what the CLI will read
  s.status = {
      "Created " + file.string() + " (" + std::to_string(s.project->frame_count) + " frames)",
      false};
}

std::string CheckDetectionSource(const Project& project, const DetectionSource& src) {
  const int ci = project.rig.Find(src.camera);
  if (ci < 0) throw Error("Import detections: camera '" + src.camera + "' is not in the rig");
  const fs::path path = project.Resolve(src.path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": does not exist");
  CameraDetections d;
  const auto& model = project.rig.cameras[ci].model;
  switch (src.format) {
    case DetectionFormat::kOpenPoseJson: {
      OpenPoseImportOptions o;
      if (model) o.image_width = model->width(), o.image_height = model->height();
      d = ImportOpenPose(path, src.camera, o);
      break;
    }
    case DetectionFormat::kCocoJson: {
      CocoImportOptions o;
      o.wrap_horizontal = true;
      if (model) o.image_width = model->width(), o.image_height = model->height();
      d = CocoToCameraDetections(ImportCocoFile(path, o), src.camera);
      break;
    }
    case DetectionFormat::kInstancePng: {
      InstancePngOptions o;
      d = ImportInstancePngs(path, src.camera, o);
      break;
    }
    case DetectionFormat::kSynth:
      throw Error(path.string() + ": synth detections are written by panopose synth, not imported");
  }
  int segments = 0, skeletons = 0, frames = 0;
  for (const auto& f : d.frames) {
    frames += !f.segments.empty() || !f.poses.empty();
    segments += static_cast<int>(f.segments.size());
    for (const auto& sg : f.segments) skeletons += sg.pose.has_value();
    skeletons += static_cast<int>(f.poses.size());
  }
  if (frames == 0) throw Error(path.string() + ": no detections in it");
  return std::to_string(frames) + " frames, " + std::to_string(segments) + " segments, " +
         std::to_string(skeletons) + " skeletons";
}

std::string AddDetectionSourceCommand::Name() const {
  return std::string("Import ") + ToString(source_.format) + " detections for " + source_.camera;
}

void AddDetectionSourceCommand::Do(AppState& s) {
  if (!s.project) throw Error("no project open");
  if (s.project->rig.Find(source_.camera) < 0)
    throw Error("Import detections: camera '" + source_.camera + "' is not in the rig");
  for (const auto& d : s.project->detections)
    if (d == source_)
      throw Error(source_.path.string() + ": already a detection source of " + source_.camera);
  s.project->detections.push_back(source_);
  s.status = {"Imported " + source_.path.string() + " for " + source_.camera + ": " + summary_,
              false};
}

void AddDetectionSourceCommand::Undo(AppState& s) {
  auto& d = s.project->detections;
  for (auto it = d.rbegin(); it != d.rend(); ++it)
    if (*it == source_) {
      d.erase(std::next(it).base());
      break;
    }
}

std::vector<fs::path> ExportResults(const Project& project, const ProjectSegments* segments,
                                    const TrackResult* tracks, const FitResults* fits,
                                    const fs::path& dir, const ExportSelection& what) {
  if (dir.empty()) throw Error("Export results: choose a folder");
  if ((what.tracks_json || what.tracks_mot) && (!segments || !tracks))
    throw Error("Export results: there are no tracks yet (the project needs detections)");
  if (what.skeletons && (!fits || fits->people.empty()))
    throw Error(
        "Export results: there are no fitted skeletons yet (Tools \xE2\x80\xBA Fit skeletons)");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  std::vector<fs::path> out;
  if (what.tracks_json) {
    WriteTracks(dir / "tracks.json", segments->cameras, *tracks);
    out.push_back(dir / "tracks.json");
  }
  if (what.tracks_mot)
    for (int c = 0; c < 2; ++c) {
      const fs::path f = dir / (segments->cameras[c] + ".mot.txt");
      WriteFileAtomic(f, TracksToMotCsv(segments->detections[c], *tracks, c));
      out.push_back(f);
    }
  if (what.skeletons) {
    ExportOptions eo;
    eo.fps = project.fps;
    for (const PersonFit& p : fits->people)
      for (const fs::path& f : ExportPerson(p, dir, eo)) out.push_back(f);
  }
  return out;
}

int SubmitImportDetections(TaskRunner& tasks, const Project& project, const DetectionSource& src) {
  return tasks.Submit("Importing detections", [project, src](TaskContext& t) -> CommandPtr {
    t.SetProgress(0.1f, src.path.string());
    const std::string summary = CheckDetectionSource(project, src);
    return std::make_unique<AddDetectionSourceCommand>(src, summary);
  });
}

int SubmitExportResults(TaskRunner& tasks, const AppState& s, const fs::path& dir,
                        const ExportSelection& what) {
  const TrackingData& t = s.tracking;
  const fs::path target = s.project->Resolve(dir);
  return tasks.Submit(
      "Exporting results",
      [project = *s.project, segs = t.segments, tracks = t.result, fits = t.fits, target,
       what](TaskContext& tc) -> CommandPtr {
        tc.SetProgress(0.1f, target.string());
        const auto files =
            ExportResults(project, segs.get(), tracks.get(), fits.get(), target, what);
        return std::make_unique<SetStatusCommand>(
            "Exported " + std::to_string(files.size()) + " files to " + target.string(), false);
      });
}

}  // namespace panopose::ui
