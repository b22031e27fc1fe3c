// Camera models: the mapping between image pixels and unit bearing vectors in the
// camera's own frame. Pixel convention (OpenCV's): the centre of pixel (i, j) is at
// (x, y) = (i, j); the image spans [-0.5, w - 0.5) x [-0.5, h - 0.5].
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/core/json_file.h"

namespace panopose {

enum class CameraModelKind { kEquirect, kPinhole };

std::string ToString(CameraModelKind kind);

class CameraModel {
 public:
  virtual ~CameraModel() = default;

  virtual CameraModelKind kind() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;

  // Unit bearing (model frame) of a sub-pixel position; nullopt outside the image.
  virtual std::optional<Eigen::Vector3d> PixelToBearing(const Eigen::Vector2d& px) const = 0;
  // Pixel of a point or direction given in the model frame; nullopt when it cannot
  // be imaged (behind a pinhole camera, or the exact centre of a 360 camera).
  virtual std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const = 0;

  // observed - predicted, with the horizontal wrap of 360 images applied (the
  // shortest way round the seam). Pinhole: the plain difference.
  virtual Eigen::Vector2d PixelDifference(const Eigen::Vector2d& observed,
                                          const Eigen::Vector2d& predicted) const {
    return observed - predicted;
  }
  // Whether horizontal pixel positions wrap (a 360 image).
  virtual bool wraps_horizontally() const { return false; }
  // Whether the point lies within the image rectangle.
  bool InImage(const Eigen::Vector2d& px) const {
    return px.x() >= -0.5 && px.x() < width() - 0.5 && px.y() >= -0.5 && px.y() <= height() - 0.5;
  }

  virtual std::unique_ptr<CameraModel> Clone() const = 0;
  // Writes the model's own members ("model", "width", "height", intrinsics).
  virtual void ToJson(Json* out) const = 0;
};

// Reads a model from a rig camera entry: "model" selects the kind, the rest are
// its parameters. Errors name the file and member.
std::unique_ptr<CameraModel> CameraModelFromJson(const JsonCursor& cam);

}  // namespace panopose
