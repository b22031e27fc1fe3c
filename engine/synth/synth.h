// `panopose synth`: renders a scene spec into a directory of videos, ground truth,
// simulated detections and a project file (layout: docs/synth.md).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/camera/rig.h"
#include "engine/core/json_file.h"
#include "engine/synth/scene_spec.h"

namespace panopose::synth {

// fraction in [0, 1]; called from the calling thread only.
using ProgressCallback = std::function<void(double fraction, const std::string& stage)>;

struct SynthOptions {
  bool write_videos = true;
  bool write_frames = false;      // PNG frames per camera as well
  bool write_masks = true;        // ground-truth instance masks (PNG)
  bool write_detections = true;   // OpenPose JSON + COCO segments
  bool write_project = true;      // <out>/scene.panopose.json
  int background_samples = 0;     // supersampling per axis; 0: 2 up to 2048 px wide, else 1
  bool parallel = true;           // cameras on their own threads
  bool include_evaluation_camera = true;  // render the spec's evaluation camera too
  ProgressCallback progress;
};

struct SynthSummary {
  std::filesystem::path project_file;
  int frames = 0, cameras = 0, people = 0;
  double seconds_total = 0, seconds_background = 0, seconds_frames = 0;
};

// The rig a scene is rendered with: MakeStereo360Rig at the spec's size.
Rig MakeSceneRig(const SceneSpec& spec, bool include_evaluation_camera = true);

// Writes everything under out_dir (created; existing files are overwritten).
// `spec_json` is written as <out>/scene.json for provenance. Throws Error.
SynthSummary GenerateScene(const SceneSpec& spec, const Json& spec_json,
                           const std::filesystem::path& out_dir, const SynthOptions& options = {});

}  // namespace panopose::synth

namespace panopose::synth {

// Renders one frame of one camera (no files): for previews and the contact sheet.
cv::Mat RenderPreviewFrame(const SceneSpec& spec, int camera, int frame, int background_samples = 0);

// A grid of preview frames (columns x rows tiles, each tile_width wide, with the
// preset name written on it), e.g. docs/images/synth_contact_sheet.*.
cv::Mat RenderContactSheet(const std::vector<std::pair<std::string, SceneSpec>>& scenes, int frame,
                           int tile_width, int columns);

}  // namespace panopose::synth
