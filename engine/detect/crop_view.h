// Square model-input crops of a source image, and the maps between crop pixels and
// source pixels (pixel centres at integers in both).
//
// AffineCrop: an axis-aligned square of a perspective image, scaled to the model
// input (the usual top-down crop). GnomonicCrop: a perspective (gnomonic) view of an
// equirect image centred on a bearing, so people near the seam or far from the
// equator are rendered undistorted and in one piece; joints found in it map back to
// equirect pixels through their bearings.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "engine/camera/equirect_camera.h"
#include "engine/data/wrapped_mask.h"

namespace panopose {

class CropView {
 public:
  virtual ~CropView() = default;
  int size() const { return size_; }
  // The crop as a size x size image of the same type as `image`.
  virtual cv::Mat Render(const cv::Mat& image) const = 0;
  // Crop pixel -> source image pixel (nullopt when it has none).
  virtual std::optional<Eigen::Vector2d> ToSource(const Eigen::Vector2d& crop_px) const = 0;
  // Source pixel -> crop pixel (nullopt when behind the view); may lie outside the crop.
  virtual std::optional<Eigen::Vector2d> FromSource(const Eigen::Vector2d& source_px) const = 0;
  // A crop-space mask (CV_32F probability or CV_8U, any size: scaled to the crop)
  // mapped to the source image, thresholded at `threshold`.
  virtual WrappedMask MaskToSource(const cv::Mat& crop_mask, double threshold) const = 0;

 protected:
  explicit CropView(int size) : size_(size) {}
  int size_;
};

class AffineCrop final : public CropView {
 public:
  // The square of side `side_px` centred at `centre` (source pixels), scaled to size.
  AffineCrop(const Eigen::Vector2d& centre, double side_px, int size, int source_width,
             int source_height);
  cv::Mat Render(const cv::Mat& image) const override;
  std::optional<Eigen::Vector2d> ToSource(const Eigen::Vector2d& crop_px) const override;
  std::optional<Eigen::Vector2d> FromSource(const Eigen::Vector2d& source_px) const override;
  WrappedMask MaskToSource(const cv::Mat& crop_mask, double threshold) const override;

 private:
  Eigen::Vector2d centre_;
  double scale_;  // crop pixels per source pixel
  int source_width_, source_height_;
};

class GnomonicCrop final : public CropView {
 public:
  // A view looking along (azimuth, elevation) (radians, the equirect model frame),
  // with `half_fov` (radians) from the centre to the middle of each crop edge; its
  // up direction is the world's up (so standing people stay upright).
  GnomonicCrop(const EquirectCamera& camera, double azimuth, double elevation, double half_fov,
               int size);
  cv::Mat Render(const cv::Mat& image) const override;
  std::optional<Eigen::Vector2d> ToSource(const Eigen::Vector2d& crop_px) const override;
  std::optional<Eigen::Vector2d> FromSource(const Eigen::Vector2d& source_px) const override;
  WrappedMask MaskToSource(const cv::Mat& crop_mask, double threshold) const override;

  // Bearing (model frame) of a crop pixel, and crop pixel of a bearing (nullopt
  // behind the view).
  Eigen::Vector3d CropToBearing(const Eigen::Vector2d& crop_px) const;
  std::optional<Eigen::Vector2d> BearingToCrop(const Eigen::Vector3d& bearing) const;
  double focal_px() const { return focal_; }
  double azimuth() const { return azimuth_; }  // as constructed

 private:
  EquirectCamera camera_;
  double azimuth_;
  Eigen::Vector3d forward_, right_, up_;
  double focal_;
  double centre_;  // (size - 1) / 2
  mutable cv::Mat map_x_, map_y_;  // built on first Render
};

}  // namespace panopose
