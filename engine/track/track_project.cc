#include "engine/track/track_project.h"

#include <array>
#include <cstdio>
#include <exception>
#include <memory>
#include <thread>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/video/video_reader.h"

namespace panopose {

TrackerOptions TrackerOptionsFromProject(const Project& project) {
  TrackerOptions o;
  o.appearance = project.settings.appearance;
  o.match = project.settings.match;
  o.track = project.settings.track;
  o.fps = project.fps > 0 ? project.fps : 30.0;
  return o;
}

SequenceFeatures ComputeProjectFeatures(const Project& project, const ProjectSegments& segments,
                                        std::vector<std::string>* warnings) {
  SequenceFeatures f;
  const int n_frames = segments.frame_count();
  // One camera's video decoded and its segments' colour models computed; the two
  // cameras are independent, so camera 1 runs on a second thread (results and
  // warnings are the same as one after the other, in camera order).
  std::array<std::vector<std::string>, 2> notes;
  auto one_camera = [&](int c) {
    const int ci = project.rig.Find(segments.cameras[c]);
    const VideoSource* vs = project.VideoFor(segments.cameras[c]);
    std::unique_ptr<VideoReader> reader;
    if (vs) {
      reader = std::make_unique<VideoReader>(project.Resolve(vs->path));
    } else {
      notes[c].push_back("camera '" + segments.cameras[c] + "' has no video: tracking uses geometry only");
    }
    int undecodable = 0;
    f.cam[c].resize(n_frames);
    cv::Mat frame;
    for (int n = 0; n < n_frames; ++n) {
      cv::Mat3b image;
      if (reader) {
        const int src = n + vs->time_offset_frames;
        if (src >= 0 && reader->Read(src, &frame) && frame.type() == CV_8UC3 &&
            frame.cols == project.rig.cameras[ci].model->width() &&
            frame.rows == project.rig.cameras[ci].model->height())
          image = frame;
        else
          ++undecodable;
      }
      f.cam[c][n] = ComputeFrameFeatures(image, segments.detections[c].frames[n], project.settings.appearance);
    }
    if (undecodable > 0)
      notes[c].push_back("camera '" + segments.cameras[c] + "': " + std::to_string(undecodable) +
                         " video frame(s) could not be read at the rig's image size; those frames use geometry only");
  };
  std::exception_ptr second_error;
  std::thread second([&] {
    try {
      one_camera(1);
    } catch (...) {
      second_error = std::current_exception();
    }
  });
  try {
    one_camera(0);
  } catch (...) {
    second.join();
    throw;
  }
  second.join();
  if (second_error) std::rethrow_exception(second_error);
  f.image_width = project.rig.cameras[project.rig.Find(segments.cameras[1])].model->width();
  for (const auto& v : notes) warnings->insert(warnings->end(), v.begin(), v.end());
  return f;
}

const char* RepairKindName(TrackRepair::Kind kind) {
  switch (kind) {
    case TrackRepair::Kind::kSwap: return "swap";
    case TrackRepair::Kind::kTransfer: return "transfer";
    case TrackRepair::Kind::kMerge: return "merge";
  }
  return "?";
}

Json TracksToJson(const std::array<std::string, 2>& cameras, const TrackResult& result) {
  Json j;
  j["schema"] = "panopose.tracks";
  j["version"] = 1;
  j["cameras"] = {cameras[0], cameras[1]};
  j["frame_count"] = result.frames.size();
  Json frames = Json::array();
  for (size_t n = 0; n < result.frames.size(); ++n) {
    const TrackFrame& f = result.frames[n];
    Json fj;
    fj["frame"] = n;
    fj["segments"] = {{cameras[0], f.segment_person[0]}, {cameras[1], f.segment_person[1]}};
    Json people = Json::array();
    for (const TrackedPerson& p : f.people) {
      Json pj = {{"id", p.id}, {"segments", {p.segment[0], p.segment[1]}}};
      pj["floor"] = p.floor_valid ? Json{p.floor.x(), p.floor.y()} : Json(nullptr);
      people.push_back(pj);
    }
    fj["people"] = people;
    if (!f.repairs.empty()) {
      Json repairs = Json::array();
      for (const TrackRepair& r : f.repairs)
        repairs.push_back({{"kind", RepairKindName(r.kind)},
                           {"camera", r.camera >= 0 && r.camera < 2 ? Json(cameras[r.camera]) : Json(nullptr)},
                           {"ids", {r.a, r.b}}});
      fj["repairs"] = repairs;
    }
    frames.push_back(fj);
  }
  j["frames"] = frames;
  return j;
}

TracksFile TracksFromJson(const JsonCursor& root) {
  TracksFile t;
  root.RequireObject();
  if (root["schema"].AsString() != "panopose.tracks") root["schema"].Fail("not a panopose tracks file");
  const JsonCursor cams = root["cameras"];
  if (cams.Size() != 2) cams.Fail("expected two camera names");
  t.cameras = {cams.At(0).AsString(), cams.At(1).AsString()};
  const JsonCursor frames = root["frames"];
  for (size_t n = 0; n < frames.Size(); ++n) {
    const JsonCursor fj = frames.At(n);
    if (fj["frame"].AsInt() != static_cast<int>(n)) fj["frame"].Fail("frames must be listed in order from 0");
    TrackFrame f;
    for (int c = 0; c < 2; ++c) {
      const JsonCursor s = fj["segments"][t.cameras[c]];
      for (size_t k = 0; k < s.Size(); ++k) f.segment_person[c].push_back(s.At(k).AsInt());
    }
    const JsonCursor people = fj["people"];
    for (size_t k = 0; k < people.Size(); ++k) {
      const JsonCursor pj = people.At(k);
      TrackedPerson p;
      p.id = pj["id"].AsInt();
      p.segment = {pj["segments"].At(0).AsInt(), pj["segments"].At(1).AsInt()};
      if (pj.Has("floor") && !pj["floor"].raw().is_null()) {
        const auto xy = pj["floor"].AsFixed<2>();
        p.floor = {xy[0], xy[1]};
        p.floor_valid = true;
      }
      f.people.push_back(p);
    }
    if (fj.Has("repairs")) {
      const JsonCursor rs = fj["repairs"];
      for (size_t k = 0; k < rs.Size(); ++k) {
        const JsonCursor rj = rs.At(k);
        TrackRepair r;
        const std::string kind = rj["kind"].AsString();
        if (kind == RepairKindName(TrackRepair::Kind::kSwap)) r.kind = TrackRepair::Kind::kSwap;
        else if (kind == RepairKindName(TrackRepair::Kind::kTransfer)) r.kind = TrackRepair::Kind::kTransfer;
        else if (kind == RepairKindName(TrackRepair::Kind::kMerge)) r.kind = TrackRepair::Kind::kMerge;
        else rj["kind"].Fail("expected \"swap\", \"transfer\" or \"merge\"");
        if (r.kind == TrackRepair::Kind::kMerge) {
          // Both cameras: the camera is null.
          if (rj.Has("camera") && !rj["camera"].raw().is_null()) rj["camera"].Fail("a merge names no camera (null)");
          r.camera = -1;
        } else {
          const std::string cam = rj["camera"].AsString();
          if (cam == t.cameras[0]) r.camera = 0;
          else if (cam == t.cameras[1]) r.camera = 1;
          else rj["camera"].Fail("not one of the file's cameras");
        }
        const JsonCursor ids = rj["ids"];
        if (ids.Size() != 2) ids.Fail("expected two ids");
        r.a = ids.At(0).AsInt();
        r.b = ids.At(1).AsInt();
        f.repairs.push_back(r);
      }
    }
    t.result.frames.push_back(std::move(f));
  }
  return t;
}

void WriteTracks(const std::filesystem::path& file, const std::array<std::string, 2>& cameras,
                 const TrackResult& result) {
  WriteFileAtomic(file, TracksToJson(cameras, result).dump(1) + "\n");
}

TracksFile ReadTracks(const std::filesystem::path& file) {
  const Json doc = ReadJsonFile(file);
  return TracksFromJson(JsonCursor(doc, file.string()));
}

std::string TracksToMotCsv(const CameraDetections& det, const TrackResult& result, int camera) {
  std::ostringstream os;
  char line[160];
  for (size_t n = 0; n < result.frames.size() && n < det.frames.size(); ++n) {
    const auto& ids = result.frames[n].segment_person[camera];
    for (size_t s = 0; s < ids.size() && s < det.frames[n].segments.size(); ++s) {
      if (ids[s] < 0) continue;
      const Segment& seg = det.frames[n].segments[s];
      if (seg.mask.empty()) continue;
      std::snprintf(line, sizeof line, "%zu,%d,%d,%d,%d,%d,%.3f,-1,-1,-1\n", n + 1, ids[s], seg.mask.x0,
                    seg.mask.y0, seg.mask.crop.cols, seg.mask.crop.rows, seg.score);
      os << line;
    }
  }
  return os.str();
}

}  // namespace panopose
