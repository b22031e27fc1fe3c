#include "engine/io/segments_project.h"

#include <algorithm>

#include "engine/core/error.h"
#include "engine/io/import_coco.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/import_keypoints.h"
#include "engine/io/import_openpose.h"

namespace panopose {
namespace {

// COCO images -> project frames: the "frame" number in the file name when every
// image has a distinct one, else the image id when ids are distinct and
// non-negative, else file order.
CameraDetections CocoByFrame(const CocoDataset& data, const std::string& camera, std::vector<std::string>* warnings) {
  std::vector<int> frames;
  bool names_ok = true, ids_ok = true;
  for (const CocoImage& im : data.images) {
    const int f = im.file_name.empty() ? -1 : FrameNumberInName(im.file_name);
    names_ok = names_ok && f >= 0;
    ids_ok = ids_ok && im.id >= 0 && im.id < (1 << 24);
    frames.push_back(f);
  }
  auto distinct = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return std::adjacent_find(v.begin(), v.end()) == v.end();
  };
  if (!(names_ok && distinct(frames))) {
    std::vector<int> ids;
    for (const CocoImage& im : data.images) ids.push_back(static_cast<int>(im.id));
    if (ids_ok && distinct(ids)) frames = ids;
    else {
      frames.clear();
      for (size_t k = 0; k < data.images.size(); ++k) frames.push_back(static_cast<int>(k));
    }
  }
  CameraDetections cd;
  cd.camera = camera;
  int max_frame = -1;
  for (int f : frames) max_frame = std::max(max_frame, f);
  cd.frames.resize(max_frame + 1);
  for (size_t k = 0; k < data.images.size(); ++k) cd.frames[frames[k]] = data.images[k].detections;
  const int missing = static_cast<int>(cd.frames.size() - data.images.size());
  if (missing > 0)
    warnings->push_back("camera '" + camera + "': " + std::to_string(missing) +
                        " frame(s) have no entry in the segment file; treated as nobody detected");
  return cd;
}

void MergeInto(CameraDetections* dst, const CameraDetections& src, bool segments, bool poses) {
  if (dst->frames.size() < src.frames.size()) dst->frames.resize(src.frames.size());
  for (size_t n = 0; n < src.frames.size(); ++n) {
    if (segments)
      dst->frames[n].segments.insert(dst->frames[n].segments.end(), src.frames[n].segments.begin(),
                                     src.frames[n].segments.end());
    if (poses)
      dst->frames[n].poses.insert(dst->frames[n].poses.end(), src.frames[n].poses.begin(), src.frames[n].poses.end());
  }
}

}  // namespace

void EqualiseFrameCounts(std::array<CameraDetections, 2>* cams, int frame_count, std::vector<std::string>* warnings) {
  for (CameraDetections& cd : *cams) {
    const int have = static_cast<int>(cd.frames.size());
    if (have < frame_count)
      warnings->push_back("camera '" + cd.camera + "' has detections for " + std::to_string(have) + " of " +
                          std::to_string(frame_count) + " frames; the rest are treated as nobody detected");
    else if (have > frame_count)
      warnings->push_back("camera '" + cd.camera + "' has detections for " + std::to_string(have) +
                          " frames; only the project's " + std::to_string(frame_count) + " are used");
    cd.frames.resize(frame_count);
  }
}

ProjectSegments LoadProjectSegments(const Project& project, const ProjectSegmentsOptions& options) {
  const std::vector<int> inputs = project.rig.InputCameras();
  if (inputs.size() < 2) throw Error("project '" + project.name + "': tracking needs two input cameras");
  ProjectSegments out;
  if (inputs.size() > 2)
    out.warnings.push_back("the rig has " + std::to_string(inputs.size()) +
                           " input cameras; tracking uses the first two");
  for (int c = 0; c < 2; ++c) {
    const RigCamera& cam = project.rig.cameras[inputs[c]];
    out.cameras[c] = cam.name;
    CameraDetections& cd = out.detections[c];
    cd.camera = cam.name;
    const int w = cam.model->width(), h = cam.model->height();
    bool have_segments = false, have_source = false;
    CameraDetections poses;
    poses.camera = cam.name;
    for (const DetectionSource& src : project.detections) {
      if (src.camera != cam.name) continue;
      const auto path = project.Resolve(src.path);
      switch (src.format) {
        case DetectionFormat::kCocoJson: {
          CocoImportOptions o;
          o.wrap_horizontal = cam.model->wraps_horizontally();
          o.image_width = w;
          o.image_height = h;
          MergeInto(&cd, CocoByFrame(ImportCocoFile(path, o), cam.name, &out.warnings), true, false);
          have_segments = have_source = true;
          break;
        }
        case DetectionFormat::kInstancePng: {
          InstancePngOptions o;
          o.wrap_horizontal = cam.model->wraps_horizontally();
          o.image_width = w;
          o.image_height = h;
          MergeInto(&cd, ImportInstancePngs(path, cam.name, o), true, false);
          have_segments = have_source = true;
          break;
        }
        case DetectionFormat::kOpenPoseJson: {
          OpenPoseImportOptions o;
          o.image_width = w;
          o.image_height = h;
          MergeInto(&poses, ImportOpenPose(path, cam.name, o), false, true);
          have_source = true;
          break;
        }
        case DetectionFormat::kSynth:
          throw Error("camera '" + cam.name + "': detections of format 'synth' are not files; run "
                      "'panopose synth' to write COCO segments and OpenPose JSON");
      }
    }
    if (!have_source) throw Error("camera '" + cam.name + "' has no detections in project '" + project.name + "'");
    MergeInto(&cd, poses, false, true);
    if (!have_segments) {
      // Only 2D joints: body-shaped segments from the skeletons.
      int made = 0;
      for (FrameDetections& fd : cd.frames) {
        for (const Pose2D& p : fd.poses) {
          auto m = SegmentFromPose(p, w, h, options.skeleton);
          if (!m) continue;
          Segment s;
          s.mask = *m;
          s.score = p.score;
          s.pose = p;
          fd.segments.push_back(s);
          ++made;
        }
        fd.poses.clear();
      }
      out.warnings.push_back("camera '" + cam.name + "' has no segments; " + std::to_string(made) +
                             " were built from OpenPose skeletons");
    }
    int empty = 0;
    for (const auto& fd : cd.frames)
      for (const auto& s : fd.segments) empty += s.mask.empty() || s.mask.Area() == 0;
    if (empty > 0)
      out.warnings.push_back("camera '" + cam.name + "': " + std::to_string(empty) +
                             " empty mask(s) are kept but never tracked");
  }
  int frames = project.frame_count;
  if (frames <= 0)
    frames = static_cast<int>(std::max(out.detections[0].frames.size(), out.detections[1].frames.size()));
  EqualiseFrameCounts(&out.detections, frames, &out.warnings);
  return out;
}

}  // namespace panopose
