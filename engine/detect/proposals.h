// Person proposals: where in an image to look for a person before running the
// landmark model. On equirect images a proposal is an angular box (it may cross
// the seam); on perspective images a pixel box.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "engine/camera/equirect_camera.h"

namespace panopose {

class GnomonicCrop;

// An axis-aligned pixel box [x, x + w) x [y, y + h) (pixel edges, not centres).
struct PixelBox {
  double x = 0, y = 0, w = 0, h = 0;
  double score = 1.0;
  Eigen::Vector2d Centre() const { return {x + 0.5 * w - 0.5, y + 0.5 * h - 0.5}; }
};

// An angular box on the sphere of an equirect camera (radians): azimuth centre and
// half-width (so it may cross the seam), elevation of its top and bottom edges.
struct AngularBox {
  double azimuth = 0, half_width = 0;
  double elevation_top = 0, elevation_bottom = 0;
  double score = 1.0;
  std::string source;  // "darknet", "background", "segment", "gt"
};

// A pixel box of an equirect image (x may lie outside [0, w): it wraps) as an
// angular box.
AngularBox AngularBoxFromPixels(const EquirectCamera& camera, const PixelBox& box);
// The angular box as equirect pixels: x in [0, w), w may run past the right edge.
PixelBox PixelsFromAngularBox(const EquirectCamera& camera, const AngularBox& box);
// Intersection over union of two angular boxes, in (azimuth x elevation) space,
// the short way round the seam.
double AngularIou(const AngularBox& a, const AngularBox& b);
// Greedy non-maximum suppression (highest score first).
std::vector<AngularBox> SuppressOverlaps(std::vector<AngularBox> boxes, double max_iou);
std::vector<PixelBox> SuppressOverlaps(std::vector<PixelBox> boxes, double max_iou);
double PixelIou(const PixelBox& a, const PixelBox& b);

// ---------------------------------------------------------------------------
// A person detector for perspective images (run on gnomonic views of equirect ones).
class BoxDetector {
 public:
  virtual ~BoxDetector() = default;
  // Person boxes in pixels of a perspective image (BGR).
  virtual std::vector<PixelBox> Detect(const cv::Mat& image) = 0;
  virtual const char* name() const = 0;  // the proposals' source
};

// A Darknet (YOLO) person detector through cv::dnn, e.g. Yolo-Fastest 1.1 body.
struct DarknetOptions {
  std::string cfg, weights;  // files
  int input_size = 320;      // network input (square)
  int person_class = 0;      // class index of "person" in the model's names
  double min_score = 0.35;   // objectness x class probability
  double nms_iou = 0.45;
};

class DarknetPersonDetector final : public BoxDetector {
 public:
  // Throws Error naming the missing file, or the file OpenCV cannot read.
  explicit DarknetPersonDetector(const DarknetOptions& options);
  std::vector<PixelBox> Detect(const cv::Mat& image) override;
  const char* name() const override { return "darknet"; }

 private:
  DarknetOptions options_;
  cv::dnn::Net net_;
  std::vector<std::string> outputs_;
};

// Runs a perspective detector on gnomonic views around the horizon of an equirect
// image and maps the boxes back to angular boxes (merged across views).
struct EquirectViewsOptions {
  int views = 6;                 // evenly spaced in azimuth
  double half_fov_deg = 50.0;    // of each view (so neighbours overlap)
  double elevation_deg = -10.0;  // centre of each view (people stand below the lens)
  int view_size = 416;           // pixels
  double merge_iou = 0.4;
};
std::vector<AngularBox> DetectInEquirectViews(BoxDetector& detector, const cv::Mat& equirect,
                                              const EquirectViewsOptions& options);

// A box found in a gnomonic view as an angular box on the equirect sphere (source
// left empty); none when the box is cut by the view's left or right edge and narrower
// than half the view (the neighbouring view sees it whole).
std::optional<AngularBox> AngularBoxInView(const GnomonicCrop& view, const PixelBox& box);

}  // namespace panopose
