// The built-in detector on the COCO fixtures: PCK@0.2 with ground-truth boxes as
// proposals (must be >= 0.70) and with the Darknet person detector's proposals.
// Needs ../shared/data and the converted models (scripts/fetch_models.sh).
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/paths.h"
#include "engine/detect/model_files.h"
#include "engine/detect/pck.h"
#include "engine/detect/person_detector.h"
#include "engine/io/import_coco.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

#define PANOPOSE_REQUIRE_MODEL(var, variant)                                                    \
  const std::filesystem::path var = BlazePoseModelPath(CacheDir(), variant);                    \
  if (!std::filesystem::exists(var))                                                            \
  GTEST_SKIP() << "converted BlazePose model " << var << " is absent: run scripts/fetch_models.sh"

struct Fixture {
  std::vector<cv::Mat> images;
  std::vector<std::vector<PckPerson>> people;  // per image
  std::vector<std::vector<PixelBox>> boxes;    // ground-truth boxes, parallel to people
};

Fixture LoadCoco(const std::filesystem::path& data) {
  Fixture f;
  const CocoDataset d = ImportCocoFile(data / "coco/test_coco.json", {});
  for (const auto& img : d.images) {
    f.images.push_back(cv::imread((data / "coco" / img.file_name).string()));
    f.people.emplace_back();
    f.boxes.emplace_back();
    for (const auto& inst : img.instances) {
      const Pose2D* pose = inst.is_segment ? (img.detections.segments[inst.index].pose ? &*img.detections.segments[inst.index].pose : nullptr)
                                           : &img.detections.poses[inst.index];
      if (!pose) continue;
      f.people.back().push_back({*pose, inst.bbox});
      f.boxes.back().push_back({inst.bbox[0], inst.bbox[1], inst.bbox[2], inst.bbox[3], 1.0});
    }
  }
  return f;
}

TEST(RealDetectCoco, PckWithGroundTruthBoxes) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  PANOPOSE_REQUIRE_MODEL(model, BlazePoseVariant::kFull);
  const Fixture f = LoadCoco(data);
  PersonDetector det(model, {});
  std::vector<PckPerson> truth;
  std::vector<std::optional<Pose2D>> preds;
  for (size_t i = 0; i < f.images.size(); ++i) {
    ASSERT_FALSE(f.images[i].empty());
    for (size_t k = 0; k < f.people[i].size(); ++k) {
      const auto found = det.DetectPerspective(f.images[i], {f.boxes[i][k]});
      truth.push_back(f.people[i][k]);
      preds.push_back(found.empty() ? std::nullopt : std::optional<Pose2D>(found[0].pose));
    }
  }
  const PckResult box = PckMatched(truth, preds, 0.2, PckReference::kBoxSize);
  const PckResult torso = PckMatched(truth, preds, 0.2, PckReference::kTorso);
  std::cout << "PCK@0.2 with ground-truth boxes: " << box.Value() << " (bbox size), " << torso.Value()
            << " (torso); people " << box.people << ", found " << box.matched << ", joints " << box.counted << "\n";
  EXPECT_EQ(box.people, 12);
  EXPECT_GE(box.Value(), 0.70);
}

TEST(RealDetectCoco, PckWithDarknetProposals) {
  PANOPOSE_REQUIRE_SHARED_DATA(data);
  PANOPOSE_REQUIRE_MODEL(model, BlazePoseVariant::kFull);
  const Fixture f = LoadCoco(data);
  PersonDetector det(model, {});
  DarknetOptions dopt;
  dopt.cfg = (data / "models/yolo-fastest-1.1-body/yolo-fastest-1.1_body.cfg").string();
  dopt.weights = (data / "models/yolo-fastest-1.1-body/yolo-fastest-1.1_body.weights").string();
  DarknetPersonDetector yolo(dopt);
  std::vector<PckPerson> truth;
  std::vector<Pose2D> preds;
  int proposals = 0, found = 0;
  PckResult total;
  for (size_t i = 0; i < f.images.size(); ++i) {
    const auto boxes = yolo.Detect(f.images[i]);
    proposals += static_cast<int>(boxes.size());
    std::vector<Pose2D> image_preds;
    for (const auto& p : det.DetectPerspective(f.images[i], boxes)) image_preds.push_back(p.pose);
    found += static_cast<int>(image_preds.size());
    const PckResult r = PckUnmatched(f.people[i], image_preds, 0.2, PckReference::kBoxSize);
    total.correct += r.correct, total.counted += r.counted, total.people += r.people, total.matched += r.matched;
  }
  std::cout << "PCK@0.2 with Yolo-Fastest proposals: " << total.Value() << "; proposals " << proposals
            << ", people found " << found << ", matched " << total.matched << " of " << total.people << "\n";
  EXPECT_GT(total.Value(), 0.4);
}

TEST(RealDetectCoco, MissingModelSaysHowToGetIt) {
  try {
    PersonDetector det("/nonexistent/pose_landmark_full.onnx", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scripts/fetch_models.sh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panopose
