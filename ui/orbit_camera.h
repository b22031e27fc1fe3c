// The 3D view's turntable camera (Polyscope-style): it orbits a target point, with
// world +Z up, pitch clamped short of the poles and distance clamped above zero so it
// never zooms through the target. Pure math, no GL: unit-tested headless.
#pragma once

#include <Eigen/Core>

#include "ui/app_state.h"

namespace panopose::ui {

constexpr double kMaxPitchDeg = 89.0;
constexpr double kMinDistanceM = 0.2, kMaxDistanceM = 500.0;

// Eye position in world metres.
Eigen::Vector3d OrbitEye(const OrbitView& v);
// world → camera (OpenGL convention: looking down -Z, +Y up), re-derived from the
// yaw/pitch/target every call so no drift accumulates.
Eigen::Matrix4d OrbitViewMatrix(const OrbitView& v);
// Perspective, vertical field of view in degrees, depth range [near, far] metres.
Eigen::Matrix4d PerspectiveMatrix(double fov_y_deg, double aspect, double near_m, double far_m);

// Mouse interaction; dx, dy in pixels of drag, `steps` in wheel notches.
void OrbitRotate(OrbitView* v, double dx, double dy);  // 0.3 degrees per pixel
void OrbitPan(OrbitView* v, double dx, double dy, double viewport_height_px);
void OrbitZoom(OrbitView* v, double steps);  // 10 % closer per notch

// Projects a world point into a viewport of `size` pixels (origin top-left); false
// when behind the camera.
bool ProjectToViewport(const Eigen::Matrix4d& clip_from_world, const Eigen::Vector3d& p,
                       const Eigen::Vector2d& size, Eigen::Vector2d* pixel);

}  // namespace panopose::ui
