// A `panopose synth` preset cut to a few frames, generated into a temporary directory
// and loaded for tracking (segments and features), for the end-to-end tracker tests.
#pragma once

#include <string>
#include <vector>

#include "engine/eval/track_ground_truth.h"
#include "engine/eval/track_metrics.h"
#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "engine/track/track_project.h"
#include "engine/track/track_variants.h"
#include "engine/track/tracker.h"
#include "tests/test_util.h"

namespace panopose::test {

class SynthTrackingScene {
 public:
  // `seed`: the preset's own when -1 (as `panopose synth --seed`); `width`: the
  // preset's (1920) when 0 (as `--width`); `videos`: false renders none (as
  // `--no-videos`), so the tracker has geometry only, no colour.
  SynthTrackingScene(const std::string& preset, int frames, int seed = -1, int width = 0, bool videos = true) {
    Json j = synth::PresetJson(preset);
    synth::SpecOverrides o;
    o.frames = frames;
    o.seed = seed;
    o.width = width;
    synth::ApplyOverrides(o, &j);
    const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset " + preset), {});
    synth::SynthOptions so;
    so.write_videos = videos;
    const synth::SynthSummary s = synth::GenerateScene(spec, j, dir_.path(), so);
    project_ = LoadProject(s.project_file);
    segs_ = LoadProjectSegments(project_);
    std::vector<std::string> warnings;
    features_ = ComputeProjectFeatures(project_, segs_, &warnings);
  }

  // The tracker with `variant` (track_variants.h) on the scene; `reid_on`: whether
  // re-identification's calibration switched it on.
  // `variant`: one name, or several joined by '+' (e.g. "no-consolidation+no-backward-fill").
  TrackResult Run(const std::string& variant, bool* reid_on = nullptr) const {
    TrackerOptions options = TrackerOptionsFromProject(project_);
    for (size_t a = 0;;) {
      const size_t b = variant.find('+', a);
      ApplyTrackerVariant(variant.substr(a, b == std::string::npos ? std::string::npos : b - a), &options);
      if (b == std::string::npos) break;
      a = b + 1;
    }
    const Rig& rig = project_.rig;
    Tracker tracker(rig.cameras[rig.Find(segs_.cameras[0])], rig.cameras[rig.Find(segs_.cameras[1])], &features_,
                    options);
    TrackResult result = tracker.Run(project_.edits);
    if (reid_on) *reid_on = tracker.reid_calibration().informative;
    return result;
  }

  // The evaluation's input for `result`: per camera and frame, each segment's
  // ground-truth person (IoU of at least `min_iou` with the person's mask) and track.
  TrackEvalInput Labels(const TrackResult& result, double min_iou = 0.5) const {
    TrackGroundTruthOptions o;
    o.min_iou = min_iou;
    return BuildTrackEvalInput(project_.Resolve(project_.ground_truth), segs_, result,
                               project_.settings.track.jump_min_frames, o);
  }

  TrackEvalReport Evaluate(const TrackResult& result) const {
    return EvaluateTracking(BuildTrackEvalInput(project_.Resolve(project_.ground_truth), segs_, result,
                                                project_.settings.track.jump_min_frames));
  }

 private:
  TempDir dir_;
  Project project_;
  ProjectSegments segs_;
  SequenceFeatures features_;
};

}  // namespace panopose::test
