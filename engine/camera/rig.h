// An N-camera rig: each camera has a model, a world pose and a role.
//
// World axes: right-handed, metres, +Z up, the floor is z = 0. X and Y span the
// floor; by convention the stereo pair sits on the X axis facing +Y.
// Each camera's "body" frame is +X forward, +Y left, +Z up. A pose given as
// yaw/pitch/roll (degrees) rotates the body: yaw about world +Z (counter-clockwise
// seen from above, 0 = facing world +X), then pitch (positive tilts forward up),
// then roll about forward (positive lifts the left side). The equirect model frame
// is the body frame; the pinhole model frame is OpenCV's (right, down, forward).
// A pose may instead be given OpenCV-style as "cam_from_world": {"R", "t"}.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/camera/camera_model.h"
#include "engine/core/json_file.h"

namespace panopose {

enum class CameraRole {
  kInput,       // used for tracking and fitting
  kEvaluation,  // only scores the fit (the paper's third camera)
};
std::string ToString(CameraRole role);

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit length
  double weight = 1.0;
};

struct RigCamera {
  std::string name;
  CameraRole role = CameraRole::kInput;
  std::shared_ptr<const CameraModel> model;
  Eigen::Matrix3d world_from_model = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // camera centre, world, metres
  // Set when the pose was given as yaw/pitch/roll (kept so files round-trip).
  std::optional<Eigen::Vector3d> yaw_pitch_roll_deg;

  Eigen::Vector3d WorldToModel(const Eigen::Vector3d& p_world) const {
    return world_from_model.transpose() * (p_world - position);
  }
  std::optional<Eigen::Vector2d> ProjectWorld(const Eigen::Vector3d& p_world) const {
    return model->Project(WorldToModel(p_world));
  }
  // World ray through a pixel; nullopt outside the image.
  std::optional<Ray> PixelRay(const Eigen::Vector2d& px) const;
  // World direction of an azimuth in an equirect camera's image (elevation 0).
  Eigen::Vector3d AzimuthToWorldDirection(double theta) const;
};

// The rotation world_from_model for a yaw/pitch/roll body pose (radians).
Eigen::Matrix3d WorldFromModelYawPitchRoll(CameraModelKind kind, double yaw, double pitch,
                                           double roll);

struct Rig {
  std::vector<RigCamera> cameras;

  int Find(const std::string& name) const;  // -1 when absent
  std::vector<int> InputCameras() const;
  std::vector<int> EvaluationCameras() const;
  double Baseline(int a, int b) const;
  // Throws Error (prefixed with `source`) when the rig is unusable: fewer than two
  // input cameras, duplicate names, a non-rotation matrix, non-finite values.
  void Validate(const std::string& source) const;
};

Rig RigFromJson(const JsonCursor& node);
Json RigToJson(const Rig& rig);
Rig LoadRig(const std::filesystem::path& file);
void SaveRig(const Rig& rig, const std::filesystem::path& file);

struct Stereo360RigOptions {
  double baseline_m = 3.6;
  double height_m = 1.4;
  int width = 1920, height = 960;
  // Optional evaluation camera: position in world (metres) and yaw (degrees).
  std::optional<Eigen::Vector3d> evaluation_position;
  double evaluation_yaw_deg = 90.0;
};
// Two equirect input cameras at (-b/2, 0, h) and (b/2, 0, h), both facing +Y.
Rig MakeStereo360Rig(const Stereo360RigOptions& options);

}  // namespace panopose
