// Ray-cast rendering of synthetic equirect frames.
//
// The static surroundings (room or outdoor ground, furniture, occluders) are
// rendered ONCE per camera with supersampling into colour + depth; each frame then
// only ray-casts the pixels inside each person's angular bounding box against that
// person's primitives (ellipsoids and capsules), z-tested against the cached
// background depth and the people drawn before. Depth is the distance along the
// unit pixel ray, in metres. Columns wrap at the seam.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/camera/rig.h"
#include "engine/synth/body.h"
#include "engine/synth/scene_spec.h"

namespace panopose::synth {

// One rigid body part of a person.
struct Primitive {
  enum class Kind { kCapsule, kEllipsoid } kind = Kind::kCapsule;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // capsule end / ellipsoid centre
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // capsule other end
  double radius = 0.05;                         // capsule radius, metres
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // ellipsoid: columns forward, left, up
  Eigen::Vector3d semi = Eigen::Vector3d::Ones();      // ellipsoid semi-axes, metres
  Colour colour;
  // Optional second colour where split_normal . p > split_offset (e.g. the top
  // colour on the upper part of the pelvis).
  bool split = false;
  Eigen::Vector3d split_normal = Eigen::Vector3d::UnitZ();
  double split_offset = 0.0;
  Colour colour2;
  bool head = false;  // hair on the crown and back, eyes at `eyes`
  Colour hair;
  Eigen::Vector3d eyes[2];
  // Bounding sphere.
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();
  double bound_radius = 0.0;
};

struct PersonGeometry {
  std::vector<Primitive> parts;
  Eigen::Vector3d floor_centre = Eigen::Vector3d::Zero();  // under the pelvis, z = 0
};

PersonGeometry BuildPersonGeometry(const BodyPose& pose, const BodyShape& shape,
                                   const PersonSpec& look);

// Nearest hit of a world ray with a person (t in metres along a unit direction);
// returns false when the ray misses. `part` receives the part index.
bool IntersectPerson(const PersonGeometry& person, const Eigen::Vector3d& origin,
                     const Eigen::Vector3d& dir, double* t, Eigen::Vector3d* normal, int* part);

// The static scene, built once from a spec.
struct StaticBox {
  Eigen::Vector3d centre;  // of the box volume
  Eigen::Vector3d half;    // half extents in its own frame
  double yaw = 0.0;        // radians
  Colour colour;
  int texture = 0;         // 0 plain, 1 crate, 2 fabric, 3 building
};
struct StaticScene {
  SurroundingsSpec surroundings;
  std::vector<StaticBox> boxes;
  cv::Mat panorama;  // CV_8UC3, empty when none
  uint64_t seed = 1;
};
// Throws Error naming the spec when a required panorama cannot be read.
StaticScene BuildStaticScene(const SceneSpec& spec);

struct BackgroundImage {
  cv::Mat colour;  // CV_8UC3 BGR
  cv::Mat depth;   // CV_32FC1 metres along the ray (1e9 for the sky)
  cv::Mat floor;   // CV_8UC1, 1 where the centre ray hits the floor (for contact shadows)
};
// `samples`: supersampling per axis (1..4). Uses all cores.
BackgroundImage RenderBackground(const StaticScene& scene, const RigCamera& camera, int samples);

// Per-column / per-row ray tables of an equirect camera.
struct CameraRays {
  int width = 0, height = 0;
  std::vector<double> cos_az, sin_az, cos_el, sin_el;  // pixel centres, eq. 1-2
  Eigen::Matrix3d world_from_model = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d Direction(int col, int row) const {
    const Eigen::Vector3d b(cos_el[row] * cos_az[col], -cos_el[row] * sin_az[col], sin_el[row]);
    return world_from_model * b;
  }
};
CameraRays MakeCameraRays(const RigCamera& camera);

struct FrameBuffers {
  cv::Mat colour;  // CV_8UC3 BGR
  cv::Mat depth;   // CV_32FC1 metres
  cv::Mat ids;     // CV_8UC1: 0 background, person index + 1
};

// Pixel window of a person in a camera: rows [row0, row1], columns [col0, col1]
// in unwrapped column numbers (may run past either edge; take them modulo width).
struct PixelWindow {
  int row0 = 0, row1 = -1, col0 = 0, col1 = -1;
  bool empty() const { return row1 < row0 || col1 < col0; }
};
PixelWindow PersonWindow(const PersonGeometry& person, const CameraRays& rays, bool with_shadow);

// Copies the background and draws the people (index order = id order).
// `parallel`: split rows over the cores (false when the caller already runs
// cameras in parallel).
void RenderFrame(const BackgroundImage& background, const CameraRays& rays,
                 const std::vector<PersonGeometry>& people, bool parallel, FrameBuffers* out);

}  // namespace panopose::synth
