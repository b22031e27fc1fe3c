// Helpers shared by the synth tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "engine/core/json_file.h"
#include "engine/synth/scene_spec.h"

namespace panopose::synth::test {

// A small scene: one walker in front, one person standing across cam_a's seam
// (behind the rig at x = -baseline/2), one standing behind a crate that hides
// its legs from both input cameras.
inline Json SmallSceneJson(int width = 256, int frames = 8, const char* noise = "clean") {
  Json j = ParseJsonText(R"({
    "name": "small", "seed": 5, "fps": 30,
    "rig": {"baseline_m": 3.0, "height_m": 1.4, "evaluation": {"position": [0, 5, 1.4], "yaw_deg": -90}},
    "surroundings": {"kind": "room", "room": {"rect": [-5, 5, -5, 6]}, "floor": "tiles"},
    "occluders": [{"centre": [0.25, 3.1], "size": [1.2, 0.4, 1.1], "texture": "crate"}],
    "people": [
      {"name": "front", "motion": {"kind": "line", "from": [-2, 2.0], "to": [2, 2.0], "speed_mps": 1.2}},
      {"name": "seam", "height_m": 1.7, "motion": {"kind": "stand", "position": [-1.5, -2.2], "heading_deg": 0}},
      {"name": "behind_crate", "motion": {"kind": "stand", "position": [0.25, 3.6], "heading_deg": -90}}]
  })", "small scene");
  j["resolution"] = {width, width / 2};
  j["frames"] = frames;
  j["detector_noise"] = noise;
  return j;
}

inline SceneSpec Parse(const Json& j) { return SceneSpecFromJson(JsonCursor(j, "small.json"), {}); }

inline std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Relative path -> contents of every file under dir.
inline std::map<std::string, std::string> ReadTree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[std::filesystem::relative(e.path(), dir).generic_string()] = ReadBytes(e.path());
  return out;
}

}  // namespace panopose::synth::test
