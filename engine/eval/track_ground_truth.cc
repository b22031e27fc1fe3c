#include "engine/eval/track_ground_truth.h"

#include "engine/core/error.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/import_keypoints.h"

namespace panopose {

TrackEvalInput BuildTrackEvalInput(const std::filesystem::path& gt_dir, const ProjectSegments& segments,
                                   const TrackResult& tracks, int jump_min_frames,
                                   const TrackGroundTruthOptions& options) {
  TrackEvalInput in;
  in.jump_min_frames = jump_min_frames;
  const int n_frames = segments.frame_count();
  if (static_cast<int>(tracks.frames.size()) != n_frames)
    throw Error("tracks have " + std::to_string(tracks.frames.size()) + " frames but the project's segments " +
                std::to_string(n_frames) + "; re-run 'panopose track'");
  for (int c = 0; c < 2; ++c) {
    const std::string& cam = segments.cameras[c];
    const auto dir = gt_dir / cam / "masks";
    if (!std::filesystem::is_directory(dir))
      throw Error("ground truth: no mask directory " + dir.string() + " for camera '" + cam + "'");
    const FrameFiles files = ListFrameFiles(dir, {".png"}, "ground-truth mask PNG");
    std::vector<char> have(n_frames, 0);
    for (int f : files.frame_numbers)
      if (f >= 0 && f < n_frames) have[f] = 1;
    for (int n = 0; n < n_frames; ++n)
      if (!have[n])
        throw Error("ground truth for camera '" + cam + "' has no mask for frame " + std::to_string(n) + " in " +
                    dir.string());
    InstancePngOptions o;
    o.wrap_horizontal = true;
    std::vector<std::vector<int>> ids;
    const CameraDetections gt = ImportInstancePngs(dir, cam, o, 0, &ids);
    if (static_cast<int>(gt.frames.size()) < n_frames)
      throw Error("ground truth for camera '" + cam + "' covers " + std::to_string(gt.frames.size()) +
                  " frames; the project has " + std::to_string(n_frames));
    in.cameras.push_back(cam);
    in.frames.emplace_back();
    for (int n = 0; n < n_frames; ++n) {
      std::vector<std::pair<int, WrappedMask>> truth;
      TrackEvalFrame f;
      for (size_t k = 0; k < gt.frames[n].segments.size(); ++k) {
        const int person = ids[n][k] - 1;  // pixel = id + 1
        truth.push_back({person, gt.frames[n].segments[k].mask});
        if (gt.frames[n].segments[k].mask.Area() >= options.min_visible_px) f.visible.push_back(person);
      }
      f.segment_gt = LabelSegmentsByIoU(segments.detections[c].frames[n].segments, truth, options.min_iou);
      f.segment_track = tracks.frames[n].segment_person[c];
      if (f.segment_track.size() != f.segment_gt.size())
        throw Error("tracks frame " + std::to_string(n) + " camera '" + cam + "' list " +
                    std::to_string(f.segment_track.size()) + " segments but the project has " +
                    std::to_string(f.segment_gt.size()) + "; re-run 'panopose track'");
      in.frames.back().push_back(std::move(f));
    }
  }
  return in;
}

}  // namespace panopose
