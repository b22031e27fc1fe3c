#include "engine/synth/presets.h"

#include <cstdlib>

#include "engine/core/error.h"

namespace panopose::synth {
namespace {

struct Preset {
  const char* name;
  const char* description;
  bool shared;
  const char* json;
};

// Studio room shared by the first three presets (the paper's studio scenes).
constexpr const char* kStudioRoom = R"("surroundings": {"kind": "room", "room": {"rect": [-6, 6, -5, 7], "height_m": 3.4},
     "floor": "wood", "floor_colour": "#9a7a58", "wall_colour": "#c9c4ba",
     "furniture": [
       {"centre": [-5.3, 5.8], "size": [1.2, 0.6, 0.9], "colour": "#5a6470", "texture": "plain"},
       {"centre": [5.2, -4.2], "size": [1.0, 1.0, 0.8], "colour": "#7a5a3a", "texture": "crate"},
       {"centre": [5.5, 4.0], "size": [0.6, 2.0, 1.8], "colour": "#6b6f5f", "texture": "plain"},
       {"centre": [-5.4, -3.5], "size": [0.9, 1.8, 0.45], "colour": "#704040", "texture": "fabric"}]})";

const Preset kPresets[] = {
    {"occluded-crate", "1 person walking behind a stack of crates; 3.6 m baseline", false,
     R"({
  "name": "occluded-crate", "seed": 11, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.6, "height_m": 1.4, "evaluation": {"position": [0, 6.2, 1.4], "yaw_deg": -90}},
  {studio_room},
  "occluders": [
    {"centre": [-0.35, 2.2], "size": [0.7, 0.6, 0.6], "colour": "#a07844", "texture": "crate"},
    {"centre": [0.38, 2.2], "size": [0.7, 0.6, 0.6], "colour": "#94703e", "texture": "crate", "yaw_deg": 4},
    {"centre": [-0.3, 2.2], "size": [0.7, 0.6, 0.6], "base_z": 0.6, "colour": "#a58050", "texture": "crate", "yaw_deg": -3},
    {"centre": [0.35, 2.25], "size": [0.6, 0.55, 0.55], "base_z": 0.6, "colour": "#8c6a3c", "texture": "crate"},
    {"centre": [0.0, 2.2], "size": [0.6, 0.55, 0.5], "base_z": 1.2, "colour": "#9a7646", "texture": "crate", "yaw_deg": 8}],
  "people": [
    {"name": "walker", "height_m": 1.78, "colours": {"top": "#2f5fa8", "bottom": "#2a2a35", "hair": "#3a2616"},
     "motion": {"kind": "line", "from": [-3.2, 3.4], "to": [3.2, 3.4], "speed_mps": 1.1}}],
  "detector_noise": "openpose-like"
})"},
    {"double-square-8", "3 people: two walking figure-of-eights, one standing in the background", false,
     R"({
  "name": "double-square-8", "seed": 12, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.6, "height_m": 1.4, "evaluation": {"position": [0, 6.2, 1.4], "yaw_deg": -90}},
  {studio_room},
  "people": [
    {"name": "eight_left", "height_m": 1.72, "colours": {"top": "#b8322c", "bottom": "#27304a", "hair": "#1c140c"},
     "motion": {"kind": "figure8", "centre": [-1.5, 3.0], "half_size": [1.3, 0.9], "rotation_deg": 90, "speed_mps": 1.0}},
    {"name": "eight_right", "height_m": 1.83, "colours": {"top": "#e0c040", "bottom": "#3b3b3b", "hair": "#6a4a2a"},
     "motion": {"kind": "figure8", "centre": [1.6, 3.2], "half_size": [1.3, 0.9], "rotation_deg": 90, "speed_mps": 1.15, "start_s": 2.0}},
    {"name": "background", "height_m": 1.65, "colours": {"top": "#3e8a4e", "bottom": "#6b5a48", "hair": "#2a1a10"},
     "long_sleeves": false,
     "motion": {"kind": "stand", "position": [0.4, 6.0], "heading_deg": -90}}],
  "detector_noise": "openpose-like"
})"},
    {"random-walk", "4 people walking randomly all round the cameras (crossing the seam)", false,
     R"({
  "name": "random-walk", "seed": 13, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.6, "height_m": 1.4, "evaluation": {"position": [-4.5, 2.0, 1.4], "yaw_deg": 0}},
  {studio_room},
  "people": [
    {"name": "red", "height_m": 1.76, "colours": {"top": "#c23a30", "bottom": "#2b2b33"},
     "motion": {"kind": "random_walk", "bounds": [-4, 4, 1.2, 5.5], "speed_mps": 1.2}},
    {"name": "blue", "height_m": 1.68, "colours": {"top": "#3050b0", "bottom": "#555049", "hair": "#7a5230"},
     "motion": {"kind": "random_walk", "bounds": [-4, 4, 1.2, 5.5], "speed_mps": 1.05, "start_s": 3}},
    {"name": "white", "height_m": 1.85, "colours": {"top": "#e8e8e4", "bottom": "#1f2a44", "skin": "#8a5a3c", "hair": "#101010"},
     "motion": {"kind": "random_walk", "bounds": [-4.5, 4.5, -4.2, -1.3], "speed_mps": 1.25}},
    {"name": "green", "height_m": 1.62, "colours": {"top": "#3c7a3c", "bottom": "#8a7a60", "hair": "#a07040"},
     "long_sleeves": false,
     "motion": {"kind": "random_walk", "bounds": [-4.5, 4.5, -4.2, -1.3], "speed_mps": 1.0, "start_s": 5}}],
  "detector_noise": "openpose-like"
})"},
    {"seminar-room", "5 people in a furnished seminar room, 2.4 m baseline, double occlusions", false,
     R"({
  "name": "seminar-room", "seed": 14, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 2.4, "height_m": 1.3, "evaluation": {"position": [3.8, 4.5, 1.3], "yaw_deg": 180}},
  "surroundings": {"kind": "room", "room": {"rect": [-5, 5, -3.5, 7], "height_m": 2.8},
    "floor": "carpet", "floor_colour": "#5c6470", "wall_colour": "#d8d4c8",
    "furniture": [
      {"centre": [-3.2, -2.6], "size": [1.6, 0.8, 0.74], "colour": "#b09070", "texture": "plain"},
      {"centre": [3.2, -2.6], "size": [1.6, 0.8, 0.74], "colour": "#b09070", "texture": "plain"},
      {"centre": [-3.6, 6.2], "size": [1.8, 0.6, 0.9], "colour": "#6a4a34", "texture": "plain"},
      {"centre": [4.4, 1.0], "size": [0.8, 1.6, 0.74], "colour": "#b09070", "texture": "plain"},
      {"centre": [0, 6.8], "size": [2.4, 0.1, 1.2], "base_z": 0.9, "colour": "#f4f4f0", "texture": "plain"}]},
  "occluders": [
    {"centre": [0, 3.0], "size": [2.0, 0.25, 2.1], "colour": "#7a8a9a", "texture": "fabric"},
    {"centre": [-3.0, 2.4], "size": [0.45, 0.45, 2.8], "colour": "#c8c4b8", "texture": "plain"}],
  "people": [
    {"name": "hidden", "height_m": 1.74, "colours": {"top": "#884422", "bottom": "#222222"},
     "motion": {"kind": "line", "from": [-2.2, 4.3], "to": [2.2, 4.3], "speed_mps": 0.8}},
    {"name": "p1", "height_m": 1.69, "colours": {"top": "#4a6a9a", "bottom": "#2c2c2c", "hair": "#4a3020"},
     "motion": {"kind": "random_walk", "bounds": [-4, 4, 0.8, 2.4], "speed_mps": 1.0}},
    {"name": "p2", "height_m": 1.8, "colours": {"top": "#9a9a9a", "bottom": "#3a3a50"},
     "motion": {"kind": "random_walk", "bounds": [-4.2, 4.2, -2.0, -0.9], "speed_mps": 1.1, "start_s": 4}},
    {"name": "p3", "height_m": 1.6, "colours": {"top": "#a04060", "bottom": "#303040", "hair": "#201008"},
     "long_sleeves": false,
     "motion": {"kind": "random_walk", "bounds": [-4.3, 4.3, 3.6, 6.0], "speed_mps": 0.9, "start_s": 2}},
    {"name": "p4", "height_m": 1.77, "colours": {"top": "#4a8a6a", "bottom": "#4a4a4a", "hair": "#705030"},
     "motion": {"kind": "line", "from": [-4.2, 1.0], "to": [-4.2, 5.8], "speed_mps": 1.2, "start_s": 1}}],
  "detector_noise": "openpose-like"
})"},
    {"outdoor-2", "2 people walking parallel to the cameras, far away, similar dark coats; 3.5 m baseline", false,
     R"({
  "name": "outdoor-2", "seed": 15, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.5, "height_m": 1.5, "evaluation": {"position": [0, -2.5, 1.5], "yaw_deg": 90}},
  "surroundings": {"kind": "outdoor", "floor": "paving", "floor_colour": "#9a948a", "room": {"rect": [-200, 200, -200, 200]}},
  "people": [
    {"name": "coat1", "height_m": 1.78, "colours": {"top": "#24262c", "bottom": "#1c1c20"},
     "motion": {"kind": "line", "from": [-9, 7.5], "to": [9, 7.5], "speed_mps": 1.3}},
    {"name": "coat2", "height_m": 1.7, "colours": {"top": "#2a2a30", "bottom": "#222226", "hair": "#3a2a1a"},
     "motion": {"kind": "line", "from": [9, 10.5], "to": [-9, 10.5], "speed_mps": 1.2, "start_s": 3}}],
  "detector_noise": "openpose-like"
})"},
    {"outdoor-4", "4 people walking parallel to the cameras, far away, similar dark coats; 3.5 m baseline", false,
     R"({
  "name": "outdoor-4", "seed": 16, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.5, "height_m": 1.5, "evaluation": {"position": [0, -2.5, 1.5], "yaw_deg": 90}},
  "surroundings": {"kind": "outdoor", "floor": "asphalt", "floor_colour": "#6e6e70", "room": {"rect": [-200, 200, -200, 200]}},
  "people": [
    {"name": "coat1", "height_m": 1.78, "colours": {"top": "#24262c", "bottom": "#1c1c20"},
     "motion": {"kind": "line", "from": [-9, 6.5], "to": [9, 6.5], "speed_mps": 1.3}},
    {"name": "coat2", "height_m": 1.7, "colours": {"top": "#2a2a30", "bottom": "#222226"},
     "motion": {"kind": "line", "from": [9, 8.5], "to": [-9, 8.5], "speed_mps": 1.2, "start_s": 3}},
    {"name": "coat3", "height_m": 1.82, "colours": {"top": "#2e2a28", "bottom": "#202020", "hair": "#5a4030"},
     "motion": {"kind": "line", "from": [-10, 10.5], "to": [10, 10.5], "speed_mps": 1.4, "start_s": 6}},
    {"name": "coat4", "height_m": 1.65, "colours": {"top": "#1e2430", "bottom": "#26262a"},
     "motion": {"kind": "line", "from": [10, 12.5], "to": [-10, 12.5], "speed_mps": 1.1, "start_s": 1}}],
  "detector_noise": "openpose-like"
})"},
    {"outdoor-6", "6 people walking parallel to the cameras, far away, similar dark coats; 3.5 m baseline", false,
     R"({
  "name": "outdoor-6", "seed": 17, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.5, "height_m": 1.5, "evaluation": {"position": [0, -2.5, 1.5], "yaw_deg": 90}},
  "surroundings": {"kind": "outdoor", "floor": "grass", "floor_colour": "#5a7a3a", "room": {"rect": [-200, 200, -200, 200]}},
  "people": [
    {"name": "coat1", "height_m": 1.78, "colours": {"top": "#24262c", "bottom": "#1c1c20"},
     "motion": {"kind": "line", "from": [-9, 6.0], "to": [9, 6.0], "speed_mps": 1.3}},
    {"name": "coat2", "height_m": 1.7, "colours": {"top": "#2a2a30", "bottom": "#222226"},
     "motion": {"kind": "line", "from": [9, 7.5], "to": [-9, 7.5], "speed_mps": 1.2, "start_s": 3}},
    {"name": "coat3", "height_m": 1.82, "colours": {"top": "#2e2a28", "bottom": "#202020", "hair": "#5a4030"},
     "motion": {"kind": "line", "from": [-10, 9.0], "to": [10, 9.0], "speed_mps": 1.4, "start_s": 6}},
    {"name": "coat4", "height_m": 1.65, "colours": {"top": "#1e2430", "bottom": "#26262a"},
     "motion": {"kind": "line", "from": [10, 10.5], "to": [-10, 10.5], "speed_mps": 1.1, "start_s": 1}},
    {"name": "coat5", "height_m": 1.74, "colours": {"top": "#302822", "bottom": "#1a1a1e"},
     "motion": {"kind": "line", "from": [-10, 12.0], "to": [10, 12.0], "speed_mps": 1.25, "start_s": 9}},
    {"name": "coat6", "height_m": 1.69, "colours": {"top": "#262a2a", "bottom": "#2a2622", "hair": "#6a5040"},
     "motion": {"kind": "line", "from": [10, 13.5], "to": [-10, 13.5], "speed_mps": 1.0, "start_s": 4}}],
  "detector_noise": "openpose-like"
})"},
    {"cmu-bvh", "3 people driven by the real CMU clips 131_01..03 (needs ../shared/data)", true,
     R"({
  "name": "cmu-bvh", "seed": 18, "frames": 300, "fps": 30, "resolution": [1920, 960],
  "rig": {"baseline_m": 3.6, "height_m": 1.4, "evaluation": {"position": [0, 6.2, 1.4], "yaw_deg": -90}},
  {studio_room},
  "people": [
    {"name": "walk_131_01", "height_m": 1.7, "colours": {"top": "#8a3a8a", "bottom": "#2a2a30"},
     "motion": {"kind": "bvh", "file": "{shared_data}/mocap/131_01.bvh", "offset": [-1.5, 2.2], "heading_deg": 0}},
    {"name": "walk_131_02", "height_m": 1.7, "colours": {"top": "#d07030", "bottom": "#303048", "hair": "#5a3a20"},
     "motion": {"kind": "bvh", "file": "{shared_data}/mocap/131_02.bvh", "offset": [2.5, 5.0], "heading_deg": 180, "start_s": 1.0}},
    {"name": "hop_131_03", "height_m": 1.7, "colours": {"top": "#30a0a0", "bottom": "#403a30"},
     "motion": {"kind": "bvh", "file": "{shared_data}/mocap/131_03.bvh", "offset": [0.5, -2.8], "heading_deg": 90}}],
  "detector_noise": "openpose-like"
})"},
};

}  // namespace

std::vector<PresetInfo> ListPresets() {
  std::vector<PresetInfo> out;
  for (const Preset& p : kPresets) out.push_back({p.name, p.description, p.shared});
  return out;
}

Json PresetJson(const std::string& name, const std::filesystem::path& shared_data_dir) {
  for (const Preset& p : kPresets) {
    if (name != p.name) continue;
    std::string text = p.json;
    const std::string room_key = "{studio_room}";
    for (size_t pos; (pos = text.find(room_key)) != std::string::npos;)
      text.replace(pos, room_key.size(), kStudioRoom);
    const std::string key = "{shared_data}";
    const std::string dir = shared_data_dir.empty() ? "../shared/data" : shared_data_dir.generic_string();
    for (size_t pos; (pos = text.find(key)) != std::string::npos;) text.replace(pos, key.size(), dir);
    return ParseJsonText(text, "preset " + name);
  }
  std::string known;
  for (const Preset& p : kPresets) known += std::string(known.empty() ? "" : ", ") + p.name;
  throw Error("unknown preset \"" + name + "\" (known: " + known + ")");
}

void ApplyOverrides(const SpecOverrides& o, Json* spec) {
  if (o.width > 0) (*spec)["resolution"] = {o.width, o.width / 2};
  if (o.frames > 0) (*spec)["frames"] = o.frames;
  if (o.seed >= 0) (*spec)["seed"] = o.seed;
  if (!o.detector_noise.empty()) (*spec)["detector_noise"] = o.detector_noise;
}

std::filesystem::path FindSharedDataDir() {
  namespace fs = std::filesystem;
  if (const char* e = std::getenv("PANOPOSE_SHARED_DATA"); e && *e && fs::is_directory(e)) return e;
  std::vector<fs::path> starts;
  std::error_code ec;
  starts.push_back(fs::current_path(ec));
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  for (fs::path d : starts) {
    for (int up = 0; up < 5 && !d.empty(); ++up, d = d.parent_path()) {
      const fs::path cand = d / ".." / "shared" / "data";
      if (fs::is_directory(cand / "mocap")) return fs::weakly_canonical(cand);
      if (d == d.parent_path()) break;
    }
  }
  return {};
}

}  // namespace panopose::synth
