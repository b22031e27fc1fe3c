// Mask R-CNN through cv::dnn's TensorFlow importer (the paper's segmenter): a frozen
// graph (frozen_inference_graph.pb of the TF object-detection zoo, e.g.
// mask_rcnn_inception_v2_coco) with the text graph OpenCV's
// samples/dnn/tf_text_graph_mask_rcnn.py writes for it, or any TF graph with the same
// two outputs:
//  - "detection_out_final": rows of 7 floats (image id, class, score, left, top,
//    right, bottom), box corners normalised to [0, 1] of the input image (any shape
//    whose element count is a multiple of 7, e.g. 1 x 1 x N x 7);
//  - "detection_masks": N x C x h x w mask probabilities, row i for detection i, one
//    plane per class, covering the detection's box (15 x 15 in the zoo's models).
// Input: the image resized to input_size x input_size, RGB, pixels 0..255 (the zoo's
// graphs normalise inside). Class ids are 0-based in the COCO-90 label map, so
// person = 0.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "engine/data/wrapped_mask.h"
#include "engine/detect/dnn_models.h"
#include "engine/detect/proposals.h"

namespace panopose {

struct MaskRcnnOptions {
  std::filesystem::path graph;  // frozen .pb
  std::filesystem::path pbtxt;  // OpenCV's text graph for it ("" = none)
  DnnInput input{800, 1.0, 0.0, true};
  int person_class = 0;
  double min_score = 0.5;
  double mask_threshold = 0.5;  // of the mask probability, per pixel
  double nms_iou = 0.45;
};

// One detection in pixels of the image given to Detect: its box, and its mask's
// probability over the whole image (0 outside the box).
struct MaskedBox {
  PixelBox box;
  cv::Mat1f mask;
};

// The hint of a missing Mask R-CNN file.
std::string MaskRcnnModelHint();

class MaskRcnnDetector final : public BoxDetector {
 public:
  // Throws Error with MaskRcnnModelHint() when a file is missing, naming the file
  // when OpenCV cannot read it.
  explicit MaskRcnnDetector(const MaskRcnnOptions& options);
  std::vector<PixelBox> Detect(const cv::Mat& image) override;
  std::vector<MaskedBox> DetectWithMasks(const cv::Mat& image);
  const char* name() const override { return "maskrcnn"; }
  const MaskRcnnOptions& options() const { return options_; }

 private:
  MaskRcnnOptions options_;
  std::string file_;  // for messages
  cv::dnn::Net net_;
};

// A person found on an equirect image: its angular box and its mask in equirect
// pixels (wrapped at the seam).
struct EquirectMaskedBox {
  AngularBox box;
  WrappedMask mask;
};

// Runs the detector on gnomonic views around the horizon (like DetectInEquirectViews:
// boxes cut by a view's side edge are left to the neighbouring view) and maps each
// mask back to the equirect image; the same person seen by two views is kept once
// (the higher score, by angular-box IoU >= options.merge_iou).
std::vector<EquirectMaskedBox> DetectMasksInEquirectViews(MaskRcnnDetector& detector, const cv::Mat& equirect,
                                                          const EquirectViewsOptions& options);

}  // namespace panopose
