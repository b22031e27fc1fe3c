#include "engine/io/import_coco.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/io/coco_rle.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

std::vector<double> Keypoints17() {
  std::vector<double> v;
  for (int k = 0; k < 17; ++k) {
    v.push_back(20 + 2 * k);
    v.push_back(10 + 3 * k);
    v.push_back(2);
  }
  v[3 * 9 + 2] = 0;  // left wrist not labelled
  v[3 * 9] = 0, v[3 * 9 + 1] = 0;
  return v;
}

Json Annotations() {
  Json j;
  j["images"] = {{{"id", 7}, {"file_name", "a.jpg"}, {"width", 80}, {"height", 60}},
                 {{"id", 3}, {"file_name", "b.jpg"}, {"width", 80}, {"height", 60}}};
  j["categories"] = {{{"id", 1}, {"name", "person"}}};
  // A 10x10 square polygon in continuous coordinates: covers pixels 10..19.
  j["annotations"] = Json::array();
  j["annotations"].push_back({{"id", 100},
                              {"image_id", 7},
                              {"category_id", 1},
                              {"iscrowd", 0},
                              {"bbox", {10, 10, 10, 10}},
                              {"keypoints", Keypoints17()},
                              {"segmentation", {{10, 10, 20, 10, 20, 20, 10, 20}}}});
  // Uncompressed RLE (column-major): 60*30 zeros, then 60 ones (column 30), rest zeros.
  j["annotations"].push_back({{"id", 101},
                              {"image_id", 3},
                              {"category_id", 1},
                              {"iscrowd", 0},
                              {"segmentation", {{"size", {60, 80}}, {"counts", {60 * 30, 60, 60 * 49}}}}});
  // A crowd region and another category: both skipped.
  j["annotations"].push_back({{"id", 102},
                              {"image_id", 3},
                              {"category_id", 1},
                              {"iscrowd", 1},
                              {"segmentation", {{"size", {60, 80}}, {"counts", {0, 60 * 80}}}}});
  j["annotations"].push_back({{"id", 103},
                              {"image_id", 3},
                              {"category_id", 18},
                              {"segmentation", {{10, 10, 20, 10, 20, 20}}}});
  return j;
}

TEST(ImportCoco, AnnotationsPolygonsKeypointsAndPlainRle) {
  const CocoDataset d = CocoFromJson(JsonCursor(Annotations(), "ann.json"), {});
  EXPECT_FALSE(d.is_results);
  ASSERT_EQ(d.images.size(), 2u);
  const CocoImage& a = d.images[0];
  EXPECT_EQ(a.id, 7);
  ASSERT_EQ(a.detections.segments.size(), 1u);
  const Segment& s = a.detections.segments[0];
  EXPECT_EQ(s.mask.Area(), 100);
  EXPECT_EQ(s.mask.x0, 10);
  EXPECT_EQ(s.mask.y0, 10);
  ASSERT_TRUE(s.pose.has_value());
  const Pose2D& p = *s.pose;
  EXPECT_EQ(p.joints[kNose].px, Eigen::Vector2d(20, 10));
  EXPECT_EQ(p.joints[kRShoulder].px, Eigen::Vector2d(32, 28));  // COCO-17 index 6
  EXPECT_EQ(p.joints[kLShoulder].px, Eigen::Vector2d(30, 25));  // index 5
  EXPECT_EQ(p.joints[kNeck].px, Eigen::Vector2d(31, 26.5));
  EXPECT_FALSE(p.joints[kLWrist].present());
  EXPECT_EQ(p.NumPresent(), 17);
  ASSERT_EQ(a.instances.size(), 1u);
  EXPECT_EQ(a.instances[0].annotation_id, 100);
  EXPECT_TRUE(a.instances[0].is_segment);

  const CocoImage& b = d.images[1];
  ASSERT_EQ(b.detections.segments.size(), 1u);
  EXPECT_EQ(b.detections.segments[0].mask.Area(), 60);
  EXPECT_EQ(b.detections.segments[0].mask.x0, 30);
  EXPECT_EQ(b.detections.segments[0].mask.crop.cols, 1);
}

TEST(ImportCoco, ResultsWithCompressedRleAndScores) {
  cv::Mat1b m(40, 50, uchar(0));
  m(cv::Rect(5, 6, 7, 8)) = 1;
  const CocoRle rle = EncodeRle(m);
  Json r = Json::array();
  Json seg = RleToJson(rle);
  ASSERT_TRUE(seg["counts"].is_string());
  std::vector<double> kp = Keypoints17();
  kp[3 * 0 + 2] = 0.75;  // results: the third value is a score
  r.push_back({{"image_id", 5}, {"category_id", 1}, {"score", 0.9}, {"segmentation", seg}, {"keypoints", kp}});
  r.push_back({{"image_id", 5}, {"category_id", 1}, {"score", 0.1}, {"segmentation", seg}});
  r.push_back({{"image_id", 2}, {"category_id", 1}, {"score", 0.8}, {"keypoints", kp}});
  CocoImportOptions opt;
  opt.min_score = 0.5;
  const CocoDataset d = CocoFromJson(JsonCursor(r, "res.json"), opt);
  EXPECT_TRUE(d.is_results);
  ASSERT_EQ(d.images.size(), 2u);
  EXPECT_EQ(d.images[0].id, 2);
  EXPECT_EQ(d.images[0].detections.segments.size(), 0u);
  ASSERT_EQ(d.images[0].detections.poses.size(), 1u);
  EXPECT_DOUBLE_EQ(d.images[0].detections.poses[0].score, 0.8);
  const CocoImage& i5 = d.images[1];
  EXPECT_EQ(i5.width, 50);
  EXPECT_EQ(i5.height, 40);
  ASSERT_EQ(i5.detections.segments.size(), 1u);
  EXPECT_EQ(i5.detections.segments[0].mask.Area(), 56);
  EXPECT_DOUBLE_EQ(i5.detections.segments[0].pose->joints[kNose].confidence, 0.75);
  const CameraDetections cam = CocoToCameraDetections(d, "cam_b");
  EXPECT_EQ(cam.frames.size(), 2u);
}

TEST(ImportCoco, WrappedMaskAcrossTheSeamIsOneSegment) {
  Json j = Annotations();
  j["annotations"] = Json::array();
  j["annotations"].push_back({{"image_id", 7}, {"category_id", 1}, {"segmentation", {{0, 5, 4, 5, 4, 15, 0, 15}, {76, 5, 80, 5, 80, 15, 76, 15}}}});
  CocoImportOptions opt;
  opt.wrap_horizontal = true;
  const CocoDataset d = CocoFromJson(JsonCursor(j, "ann.json"), opt);
  ASSERT_EQ(d.images[0].detections.segments.size(), 1u);
  const WrappedMask& m = d.images[0].detections.segments[0].mask;
  EXPECT_TRUE(m.wraps());
  EXPECT_EQ(m.x0, 76);
  EXPECT_EQ(m.crop.cols, 8);
}

// Polygons rasterised straight into the crop give exactly the full-size raster's
// FromFullImage: random polygons (concave, several per instance, partly or far
// outside the image, on both edges), wrapped and not.
TEST(ImportCoco, PolygonsIntoTheCropEqualTheFullSizeRaster) {
  cv::RNG rng(5);
  const int h = 40, w = 80;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::vector<double>> polys;
    const int np = rng.uniform(1, 4);
    for (int k = 0; k < np; ++k) {
      std::vector<double> v;
      const double cx = trial % 5 == 0 ? (k % 2 ? 1.0 : w - 1.0) : rng.uniform(-10.0, w + 10.0);
      const double cy = rng.uniform(-5.0, h + 5.0);
      const int n = rng.uniform(3, 9);
      for (int i = 0; i < n; ++i) {
        const double r = rng.uniform(0.5, 15.0), a = 2 * CV_PI * i / n;
        v.push_back(cx + r * std::cos(a));
        v.push_back(cy + r * std::sin(a));
      }
      if (trial % 17 == 0) v[0] = 1e12;  // a wild coordinate: clamped, not undefined
      polys.push_back(v);
    }
    // The full-size raster against a brute-force even-odd test of every pixel centre.
    const cv::Mat1b full = RasterizeCocoPolygons(polys, h, w);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double xc = x + 0.5, yc = y + 0.5;
        bool inside = false;
        for (const auto& v : polys) {
          const size_t n = v.size() / 2;
          int left = 0;  // crossings at or left of the centre
          for (size_t i = 0; i < n; ++i) {
            const double x0 = v[2 * i], y0 = v[2 * i + 1], x1 = v[2 * ((i + 1) % n)], y1 = v[2 * ((i + 1) % n) + 1];
            if ((y0 <= yc) == (y1 <= yc)) continue;
            left += x0 + (yc - y0) * (x1 - x0) / (y1 - y0) <= xc;
          }
          inside = inside || left % 2 == 1;
        }
        ASSERT_EQ(full(y, x) != 0, inside) << "trial " << trial << " pixel " << x << "," << y;
      }
    for (const bool wrap : {false, true}) {
      const WrappedMask want = WrappedMask::FromFullImage(full, wrap);
      const WrappedMask got = RasterizeCocoPolygonsToMask(polys, h, w, wrap);
      ASSERT_EQ(got.empty(), want.empty()) << "trial " << trial;
      ASSERT_EQ(got.image_width, w);
      if (want.empty()) continue;
      ASSERT_EQ(got.x0, want.x0) << "trial " << trial << " wrap " << wrap;
      ASSERT_EQ(got.y0, want.y0);
      ASSERT_EQ(got.crop.size(), want.crop.size());
      ASSERT_EQ(cv::countNonZero(got.crop != want.crop), 0) << "trial " << trial;
      ++compared;
    }
  }
  EXPECT_GT(compared, 250);
}

TEST(ImportCoco, ErrorsNameTheJsonPointer) {
  Json j = Annotations();
  j["annotations"][1]["segmentation"]["counts"] = {5, 5};
  try {
    CocoFromJson(JsonCursor(j, "ann.json"), {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ann.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/annotations/1/segmentation/counts"), std::string::npos) << e.what();
  }
  j = Annotations();
  j["annotations"][0]["keypoints"] = {1, 2, 3};
  try {
    CocoFromJson(JsonCursor(j, "ann.json"), {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/annotations/0/keypoints"), std::string::npos) << e.what();
  }
  j = Annotations();
  j["annotations"][0]["segmentation"] = {{"size", {60, 80}}, {"counts", "@@\x01"}};
  EXPECT_THROW(CocoFromJson(JsonCursor(j, "ann.json"), {}), Error);
}

TEST(ImportCoco, CorruptFileGivesLineAndColumn) {
  test::TempDir dir;
  test::WriteText(dir / "c.json", "{\"images\": [\n  {\"id\": 1,, }]}");
  try {
    ImportCocoFile(dir / "c.json", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.json: line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panopose
