// Person proposals from a background model of a static 360 camera (the cameras of
// a rig do not move). The background is the per-pixel median of frames sampled
// across the whole clip, so people who walk through do not survive in it; each
// frame's foreground (colour distance to the background above a threshold) is
// cleaned up morphologically, split into connected components with the left and
// right edges joined (a person on the seam is one blob), and every blob tall
// enough becomes an angular box. People who stand still through the whole clip
// are part of the background: combine with a neural detector.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "engine/data/wrapped_mask.h"
#include "engine/detect/proposals.h"

namespace panopose {

struct BackgroundProposerOptions {
  int work_width = 480;             // frames are downscaled to this width
  double threshold = 30.0;          // colour distance (max over B, G, R) for foreground
  double min_area_fraction = 4e-4;  // of the image, per blob
  double min_height_deg = 8.0;      // a blob must span at least this elevation
  int open_px = 1, close_px = 4;    // morphology radii at the working size
  double pad_fraction = 0.08;       // proposals grow by this share of their size
  // People stand on the floor below the lens: a blob whose lowest point is above
  // this elevation (ceilings, flicker, reflections) is not a person.
  double max_bottom_elevation_deg = -5.0;
};

class BackgroundProposer {
 public:
  // `samples`: BGR equirect frames spread through the clip (>= 3; ~25 is plenty).
  BackgroundProposer(const std::vector<cv::Mat>& samples, const BackgroundProposerOptions& options = {});
  std::vector<AngularBox> Process(const cv::Mat& frame);
  // The last foreground mask at the working size (0/255), and the background.
  const cv::Mat1b& foreground() const { return foreground_; }
  const cv::Mat& background() const { return background_; }

 private:
  cv::Mat Prepare(const cv::Mat& frame) const;
  BackgroundProposerOptions options_;
  cv::Mat background_;  // CV_8UC3 at the working size
  cv::Mat1b foreground_;
};

// Connected components of a full equirect mask (non-zero = foreground) with the
// left and right edges joined; one WrappedMask each.
std::vector<WrappedMask> WrappedComponents(const cv::Mat1b& mask);

}  // namespace panopose
