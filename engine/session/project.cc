#include "engine/session/project.h"

#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace panopose {
namespace fs = std::filesystem;
namespace {

constexpr const char* kSchemaName = "panopose.project";

struct FormatName {
  DetectionFormat format;
  const char* name;
};
constexpr FormatName kFormats[] = {{DetectionFormat::kOpenPoseJson, "openpose_json"},
                                   {DetectionFormat::kCocoJson, "coco_json"},
                                   {DetectionFormat::kInstancePng, "instance_png"},
                                   {DetectionFormat::kSynth, "synth"}};

fs::path Rebase(const fs::path& p, const fs::path& from_dir, const fs::path& to_dir) {
  if (p.empty() || p.is_absolute()) return p;
  const fs::path abs = (from_dir / p).lexically_normal();
  return abs.lexically_proximate(to_dir);
}

fs::path DirOf(const fs::path& file) {
  const fs::path abs = fs::absolute(file);
  return abs.parent_path();
}

void CheckCamera(const Project& p, const JsonCursor& c, const std::string& name) {
  if (p.rig.Find(name) < 0) {
    std::string names;
    for (const auto& cam : p.rig.cameras) names += (names.empty() ? "" : ", ") + cam.name;
    c.Fail("no camera named \"" + name + "\" in the rig (cameras: " + names + ")");
  }
}

}  // namespace

const char* ToString(DetectionFormat f) {
  for (const auto& k : kFormats)
    if (k.format == f) return k.name;
  return "?";
}

fs::path Project::Resolve(const fs::path& p) const {
  if (p.empty() || p.is_absolute()) return p;
  const fs::path base = file.empty() ? fs::current_path() : DirOf(file);
  return (base / p).lexically_normal();
}

const VideoSource* Project::VideoFor(const std::string& camera) const {
  for (const auto& v : videos)
    if (v.camera == camera) return &v;
  return nullptr;
}

Json ProjectToJson(const Project& p) {
  Json j;
  j["schema"] = kSchemaName;
  j["version"] = Project::kSchemaVersion;
  j["name"] = p.name;
  if (!p.rig_file.empty()) j["rig"] = p.rig_file.generic_string();
  else j["rig"] = RigToJson(p.rig);
  j["fps"] = p.fps;
  j["frame_count"] = p.frame_count;
  j["videos"] = Json::array();
  for (const auto& v : p.videos)
    j["videos"].push_back({{"camera", v.camera},
                           {"path", v.path.generic_string()},
                           {"time_offset_frames", v.time_offset_frames}});
  j["detections"] = Json::array();
  for (const auto& d : p.detections)
    j["detections"].push_back(
        {{"camera", d.camera}, {"format", ToString(d.format)}, {"path", d.path.generic_string()}});
  if (!p.ground_truth.empty()) j["ground_truth"] = p.ground_truth.generic_string();
  j["settings"] = SettingsToJson(p.settings);
  j["edits"] = Json::array();
  for (const auto& e : p.edits) j["edits"].push_back(EditToJson(e));
  j["results"] = {{"tracks", p.results.tracks.generic_string()},
                  {"skeletons", p.results.skeletons.generic_string()}};
  return j;
}

Project ProjectFromJson(const JsonCursor& root, const fs::path& file) {
  root.RequireObject();
  const std::string schema = root["schema"].AsString();
  if (schema != kSchemaName)
    root["schema"].Fail("not a panopose project (schema \"" + schema + "\", expected \"" +
                        kSchemaName + "\")");
  const int version = root["version"].AsInt();
  if (version > Project::kSchemaVersion)
    root["version"].Fail("written by a newer panopose (schema version " + std::to_string(version) +
                         "; this build reads up to " + std::to_string(Project::kSchemaVersion) +
                         "): upgrade panopose to open it");
  if (version < 1) root["version"].Fail("invalid schema version " + std::to_string(version));
  root.CheckKnownKeys({"schema", "version", "name", "rig", "fps", "frame_count", "videos",
                       "detections", "ground_truth", "settings", "edits", "results"});

  Project p;
  p.file = file;
  p.name = root.GetString("name", "untitled");
  const JsonCursor rig = root["rig"];
  if (rig.raw().is_string()) {
    p.rig_file = rig.AsString();
    const fs::path rig_path = p.Resolve(p.rig_file);
    if (!fs::exists(rig_path)) rig.Fail("rig file " + rig_path.string() + " does not exist");
    p.rig = LoadRig(rig_path);
  } else {
    p.rig = RigFromJson(rig);
  }
  p.fps = root.GetDouble("fps", 30.0);
  if (!(p.fps > 0)) root["fps"].Fail("must be positive");
  p.frame_count = root.GetInt("frame_count", 0);
  if (p.frame_count < 0) root["frame_count"].Fail("must not be negative");

  if (root.Has("videos")) {
    const JsonCursor vids = root["videos"];
    for (size_t i = 0; i < vids.Size(); ++i) {
      const JsonCursor v = vids.At(i);
      v.CheckKnownKeys({"camera", "path", "time_offset_frames"});
      VideoSource s;
      s.camera = v["camera"].AsString();
      CheckCamera(p, v["camera"], s.camera);
      if (p.VideoFor(s.camera)) v["camera"].Fail("camera \"" + s.camera + "\" has two videos");
      s.path = v["path"].AsString();
      if (s.path.empty()) v["path"].Fail("must not be empty");
      s.time_offset_frames = v.GetInt("time_offset_frames", 0);
      p.videos.push_back(s);
    }
  }
  if (root.Has("detections")) {
    const JsonCursor dets = root["detections"];
    for (size_t i = 0; i < dets.Size(); ++i) {
      const JsonCursor d = dets.At(i);
      d.CheckKnownKeys({"camera", "format", "path"});
      DetectionSource s;
      s.camera = d["camera"].AsString();
      CheckCamera(p, d["camera"], s.camera);
      const std::string fmt = d["format"].AsString();
      bool ok = false;
      for (const auto& k : kFormats)
        if (fmt == k.name) {
          s.format = k.format;
          ok = true;
        }
      if (!ok)
        d["format"].Fail("unknown detection format \"" + fmt +
                         "\" (expected openpose_json, coco_json, instance_png or synth)");
      s.path = d["path"].AsString();
      p.detections.push_back(s);
    }
  }
  p.ground_truth = root.GetString("ground_truth", "");
  if (root.Has("settings")) p.settings = SettingsFromJson(root["settings"]);
  if (root.Has("edits")) {
    const JsonCursor edits = root["edits"];
    for (size_t i = 0; i < edits.Size(); ++i) {
      Edit e = EditFromJson(edits.At(i));
      if (!e.camera.empty()) CheckCamera(p, edits.At(i)["camera"], e.camera);
      p.edits.push_back(e);
    }
  }
  if (root.Has("results")) {
    const JsonCursor r = root["results"];
    r.CheckKnownKeys({"tracks", "skeletons"});
    p.results.tracks = r.GetString("tracks", "");
    p.results.skeletons = r.GetString("skeletons", "");
  }
  return p;
}

Project LoadProject(const fs::path& file) {
  const Json j = ReadJsonFile(file);
  return ProjectFromJson(JsonCursor(j, file.string()), file);
}

void SaveProject(Project* p, const fs::path& file) {
  if (!p->file.empty()) {
    const fs::path from = DirOf(p->file), to = DirOf(file);
    if (from != to) {
      p->rig_file = Rebase(p->rig_file, from, to);
      for (auto& v : p->videos) v.path = Rebase(v.path, from, to);
      for (auto& d : p->detections) d.path = Rebase(d.path, from, to);
      p->ground_truth = Rebase(p->ground_truth, from, to);
      p->results.tracks = Rebase(p->results.tracks, from, to);
      p->results.skeletons = Rebase(p->results.skeletons, from, to);
    }
  }
  WriteFileAtomic(file, ProjectToJson(*p).dump(2) + "\n");
  p->file = file;
}

std::string DescribeProject(const Project& p) {
  std::ostringstream os;
  auto exists = [&](const fs::path& rel) {
    return rel.empty() ? std::string("") : fs::exists(p.Resolve(rel)) ? "" : "  [MISSING]";
  };
  os << "project   " << p.name << "  (" << p.file.string() << ", schema v" << Project::kSchemaVersion
     << ")\n";
  os << "frames    " << (p.frame_count > 0 ? std::to_string(p.frame_count) : "from videos")
     << " at " << p.fps << " fps\n";
  os << "rig       " << p.rig.cameras.size() << " cameras"
     << (p.rig_file.empty() ? " (inline)" : " (" + p.rig_file.string() + ")") << "\n";
  for (const auto& c : p.rig.cameras) {
    os << "  " << c.name << ": " << ToString(c.model->kind()) << " " << c.model->width() << "x"
       << c.model->height() << ", " << ToString(c.role) << ", at (" << c.position.x() << ", "
       << c.position.y() << ", " << c.position.z() << ") m\n";
  }
  const auto in = p.rig.InputCameras();
  if (in.size() >= 2) os << "baseline  " << p.rig.Baseline(in[0], in[1]) << " m (first input pair)\n";
  os << "videos    " << p.videos.size() << "\n";
  for (const auto& v : p.videos)
    os << "  " << v.camera << ": " << v.path.string() << " (offset " << v.time_offset_frames
       << " frames)" << exists(v.path) << "\n";
  os << "detections " << p.detections.size() << "\n";
  for (const auto& d : p.detections)
    os << "  " << d.camera << ": " << ToString(d.format) << " " << d.path.string() << exists(d.path)
       << "\n";
  if (!p.ground_truth.empty())
    os << "ground truth " << p.ground_truth.string() << exists(p.ground_truth) << "\n";
  os << "edits     " << p.edits.size() << "\n";
  return os.str();
}

}  // namespace panopose
