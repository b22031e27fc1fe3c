// The synthetic scene specification (docs/formats-scene.md): rig, image size,
// timing, surroundings, static occluders, people and their motions, detector noise.
// Units: metres, seconds, degrees in the file; world +Z up, floor z = 0 (rig.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/json_file.h"

namespace panopose::synth {

// Linear-ish display colour, components in [0, 1]. Files: "#rrggbb" or [r, g, b] 0..255.
struct Colour {
  double r = 0.5, g = 0.5, b = 0.5;
};

struct RigSpec {
  double baseline_m = 3.6;  // distance between the two input cameras
  double height_m = 1.4;    // camera centre above the floor
  // Evaluation-only third camera: world position (metres) and yaw (degrees, 0 = +X).
  std::optional<Eigen::Vector3d> evaluation_position;
  double evaluation_yaw_deg = 90.0;
};

// An axis box on the floor, optionally turned about +Z.
struct BoxSpec {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // floor position of its centre
  Eigen::Vector3d size = Eigen::Vector3d(0.6, 0.4, 0.4);  // x, y, z extent (metres)
  double base_z = 0.0;     // bottom face height (stacking)
  double yaw_deg = 0.0;    // rotation about +Z
  Colour colour{0.55, 0.4, 0.25};
  std::string texture = "crate";  // "crate" (planks), "plain", "fabric"
};

struct SurroundingsSpec {
  std::string kind = "room";  // "room" | "outdoor"
  // room: floor rectangle [x0, x1] x [y0, y1] and ceiling height.
  Eigen::Vector4d room_rect = Eigen::Vector4d(-6, 6, -5, 7);  // x0, x1, y0, y1
  double room_height_m = 3.0;
  std::string floor = "tiles";   // "tiles" | "wood" | "carpet" | "paving" | "grass" | "asphalt"
  Colour floor_colour{0.62, 0.6, 0.56};
  Colour wall_colour{0.78, 0.76, 0.7};
  std::vector<BoxSpec> furniture;
  // Optional equirect panorama seen beyond the floor (outdoor) or instead of the
  // walls (room): path relative to the spec file, yaw offset in degrees.
  std::filesystem::path panorama;
  double panorama_yaw_deg = 0.0;
  bool panorama_required = false;  // false: silently fall back to the procedural sky
};

struct MotionSpec {
  std::string kind = "stand";  // "stand" | "line" | "figure8" | "random_walk" | "bvh"
  double speed_mps = 1.2;      // walking speed (line, figure8, random_walk)
  double start_s = 0.0;        // time offset along the path / clip (seconds)
  // stand: position + heading (degrees, 0 = facing +X, counter-clockwise).
  Eigen::Vector2d position = Eigen::Vector2d(0, 3);
  double heading_deg = 0.0;
  // line: walk from -> to, turn, walk back (looping).
  Eigen::Vector2d from = Eigen::Vector2d(-2, 3), to = Eigen::Vector2d(2, 3);
  // figure8: centre, half-extent along x and y, rotation (degrees).
  Eigen::Vector2d centre = Eigen::Vector2d(0, 3);
  Eigen::Vector2d half_size = Eigen::Vector2d(1.5, 1.0);
  double rotation_deg = 0.0;
  // random_walk: bounds [x0, x1] x [y0, y1]; seeded waypoints (seed mixes the scene seed).
  Eigen::Vector4d bounds = Eigen::Vector4d(-3, 3, 1, 5);
  uint64_t seed = 0;
  // bvh: clip file (relative to the spec file), floor offset of the clip's first
  // root position, heading rotation (degrees), looping, units -> metres.
  std::filesystem::path bvh_file;
  bool loop = true;
  double bvh_scale = 0.0254 / 0.45;  // CMU: 1 unit = 1/0.45 inch
  bool bvh_required = true;
};

struct PersonSpec {
  std::string name;
  double height_m = 1.75;
  // Multipliers on the default anthropometric proportions.
  double arm_ratio = 1.0, leg_ratio = 1.0, shoulder_ratio = 1.0, hip_ratio = 1.0, girth = 1.0;
  Colour top{0.2, 0.35, 0.7}, bottom{0.15, 0.15, 0.2}, skin{0.85, 0.66, 0.52},
      hair{0.2, 0.13, 0.08}, shoes{0.08, 0.08, 0.08};
  bool long_sleeves = true;
  MotionSpec motion;
};

struct SceneSpec {
  std::string name = "scene";
  std::filesystem::path source;  // the file it came from ("" for presets), for messages
  std::filesystem::path base_dir;  // relative paths resolve here
  RigSpec rig;
  int width = 1920, height = 960;
  double fps = 30.0;
  int frames = 300;
  uint64_t seed = 1;
  SurroundingsSpec surroundings;
  std::vector<BoxSpec> occluders;
  std::vector<PersonSpec> people;
  std::string detector_noise = "openpose-like";  // "clean" | "openpose-like" | "hard"
};

// Parses a spec; errors name the source and the JSON pointer of the bad field.
SceneSpec SceneSpecFromJson(const JsonCursor& root, const std::filesystem::path& base_dir);
SceneSpec LoadSceneSpec(const std::filesystem::path& file);

}  // namespace panopose::synth
