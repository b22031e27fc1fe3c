// File › New project from videos, File › Import detections, File › Export results:
// the engine work (building a project from two videos and a rig, checking a
// detection source with the engine importers, writing the result files) and the
// commands the dialogs emit. Each engine step throws Error naming the file.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/fit/fit_results_io.h"
#include "engine/io/segments_project.h"
#include "engine/session/project.h"
#include "engine/track/tracker.h"
#include "ui/command.h"
#include "ui/task_runner.h"

namespace panopose::ui {

// What the new-project wizard asks for.
struct NewProjectForm {
  std::string name = "untitled";
  std::string video_a, video_b;  // one per input camera
  std::string rig_file;          // empty: a stereo 360 rig from baseline/height
  double baseline_m = 3.6, height_m = 1.4;
  std::string project_file;  // where to save it (required)
};

// A project on the two videos (frame count: the shorter one; fps: the first's) and
// the rig file (its first two input cameras) or MakeStereo360Rig(baseline, height,
// the videos' size). Video paths are relative to the project file's folder; the
// rig is stored inline.
// Throws Error naming the file that is missing or unreadable.
Project ProjectFromForm(const NewProjectForm& form);

// Builds, saves (atomically) and opens the project of the form. Asks first when the
// open project has unsaved changes (unless `force`). Not undoable.
class CreateProjectCommand : public Command {
 public:
  explicit CreateProjectCommand(NewProjectForm form, bool force = false)
      : form_(std::move(form)), force_(force) {}
  std::string Name() const override { return "New project from videos"; }
  void Do(AppState& s) override;
  bool Undoable() const override { return false; }

 private:
  NewProjectForm form_;
  bool force_;
};

// Reads `source` with its engine importer (OpenPose JSON directory, COCO JSON file,
// instance PNG directory) and returns a one-line summary ("40 frames, 160 segments,
// 0 skeletons"). Throws Error naming the file on bad input, or when the camera is
// not in the rig.
std::string CheckDetectionSource(const Project& project, const DetectionSource& source);

// Appends a detection source (undo removes it). Throws Error when the same source is
// already there or its camera is not in the rig. The tracking then reloads.
class AddDetectionSourceCommand : public Command {
 public:
  AddDetectionSourceCommand(DetectionSource source, std::string summary)
      : source_(std::move(source)), summary_(std::move(summary)) {}
  std::string Name() const override;
  void Do(AppState& s) override;
  void Undo(AppState& s) override;

 private:
  DetectionSource source_;
  std::string summary_;
};

struct ExportSelection {
  bool tracks_json = true, tracks_mot = true;  // tracks.json; <camera>.mot.txt
  bool skeletons = true;  // person_<id>.{bvh,csv,json,trc} (the engine's ExportPerson)
};

// Writes the chosen result files into `dir` (created; each file atomic). Throws
// Error when a chosen result is not available (no tracks, no fitted skeletons).
std::vector<std::filesystem::path> ExportResults(const Project& project,
                                                 const ProjectSegments* segments,
                                                 const TrackResult* tracks, const FitResults* fits,
                                                 const std::filesystem::path& dir,
                                                 const ExportSelection& what);

// The dialogs' buttons: background tasks whose results are the commands above
// (an AddDetectionSourceCommand; a status naming what was written). Errors become an
// error status naming the file. Return the task id.
int SubmitImportDetections(TaskRunner& tasks, const Project& project,
                           const DetectionSource& source);
int SubmitExportResults(TaskRunner& tasks, const AppState& state, const std::filesystem::path& dir,
                        const ExportSelection& what);

}  // namespace panopose::ui
