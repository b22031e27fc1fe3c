// `panopose track` and `panopose eval` end to end on a small synthetic-bed project
// (video, instance-PNG segments, ground-truth masks written to disk).
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/json_file.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/video_writer.h"
#include "engine/session/project.h"
#include "engine/track/synthetic_bed.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

// `bench track --trace`: a variant against itself has no differences and the same
// count; against the nearest-centroid baseline the baseline is wrong more often, and
// the rows it prints are frames where a person is marked wrong.
TEST(TrackCli, BenchTraceComparesTwoVariantsPersonByPerson) {
  std::string out;
  ASSERT_EQ(test::RunPanopose("bench track --trace outdoor-4 --frames 80 --variants ours,ours", &out), 0)
      << out;
  EXPECT_THAT(out, HasSubstr("trace of bed preset outdoor-4, seed 1, 80 frames at 1920 columns: A = ours, B = ours"));
  int a = -1, b = -1, total = -1;
  const size_t at = out.find("wrong person-frames:");
  ASSERT_NE(at, std::string::npos) << out;
  ASSERT_EQ(std::sscanf(out.c_str() + at, "wrong person-frames: A (ours) %d, B (ours) %d of %d", &a, &b, &total), 3);
  EXPECT_EQ(a, b);
  EXPECT_EQ(total, 2 * 4 * 80);
  ASSERT_EQ(test::RunPanopose("bench track --trace outdoor-4 --frames 80 "
                              "--variants ours,baseline-nearest-centroid",
                              &out),
            0)
      << out;
  const size_t at2 = out.find("wrong person-frames:");
  ASSERT_NE(at2, std::string::npos) << out;
  ASSERT_EQ(std::sscanf(out.c_str() + at2, "wrong person-frames: A (ours) %d, B (baseline-nearest-centroid) %d", &a, &b),
            2);
  EXPECT_LT(a, b) << out;  // measured 0 vs 238 of 640
  EXPECT_THAT(out, HasSubstr("!"));
  EXPECT_NE(test::RunPanopose("bench track --trace outdoor-4 --variants ours", &out), 0);
  EXPECT_THAT(out, HasSubstr("exactly two --variants"));
  EXPECT_NE(test::RunPanopose("bench track --trace nope --variants ours,ours", &out), 0);
}

TEST(TrackCli, TrackThenEvalOnASyntheticProject) {
  test::TempDir tmp;
  BedScene scene = MakeBedPreset("double-square-8");
  scene.rig.width = 480;
  scene.rig.height = 240;
  scene.frames = 40;
  scene.noise.mask_jitter_px = 1;
  BedRenderOptions ro;
  ro.keep_images = true;
  ro.compute_features = false;
  const BedSequence seq = RenderBed(scene, ro);
  Project p;
  p.name = "bed";
  p.rig = seq.rig;
  p.fps = scene.fps;
  p.frame_count = scene.frames;
  for (int c = 0; c < 2; ++c) {
    const std::string cam = seq.detections[c].camera;
    std::filesystem::create_directories(tmp / "det" / cam);
    std::filesystem::create_directories(tmp / "gt" / cam / "masks");
    {
      VideoFileWriter video(tmp / (cam + ".mp4"), cv::Size(480, 240), scene.fps);
      for (const auto& im : seq.images[c]) video.Write(im);
    }
    for (int f = 0; f < scene.frames; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", f);
      WriteInstancePng(tmp / "det" / cam / name, seq.detections[c].frames[f], 480, 240);
      cv::Mat1b gt(240, 480, uchar(0));
      const auto& segs = seq.detections[c].frames[f].segments;
      for (size_t s = 0; s < segs.size(); ++s)
        if (seq.truth[c][f].segment_person[s] >= 0)
          gt.setTo(uchar(seq.truth[c][f].segment_person[s] + 1), segs[s].mask.ToFullImage());
      cv::imwrite((tmp / "gt" / cam / "masks" / name).string(), gt);
      // A second ground truth whose masks are the detections' grown by 5 px (a
      // coarser annotation): small people's IoU with their detections falls below 0.5.
      std::filesystem::create_directories(tmp / "gt_coarse" / cam / "masks");
      cv::Mat1b coarse;
      cv::dilate(gt, coarse, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(11, 11)));
      cv::imwrite((tmp / "gt_coarse" / cam / "masks" / name).string(), coarse);
    }
    p.videos.push_back({cam, cam + ".mp4", 0});
    p.detections.push_back({cam, DetectionFormat::kInstancePng, "det/" + cam});
  }
  p.ground_truth = "gt";
  p.results.tracks = "results/tracks.json";
  SaveProject(&p, tmp / "p.panopose.json");

  std::string out;
  ASSERT_EQ(test::RunPanopose("track " + (tmp / "p.panopose.json").string(), &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("tracked"));
  EXPECT_THAT(out, HasSubstr("re-identification by colour: "));
  ASSERT_TRUE(std::filesystem::exists(tmp / "results" / "tracks.json"));
  ASSERT_TRUE(std::filesystem::exists(tmp / "results" / (seq.detections[0].camera + ".mot.txt")));
  ASSERT_EQ(test::RunPanopose("eval " + (tmp / "p.panopose.json").string(), &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("combined"));
  const Json report = ReadJsonFile(tmp / "results" / "track_eval.json");
  EXPECT_GE(report["combined"]["accuracy"].get<double>(), 0.9) << out;

  // --min-iou: with the coarse ground truth most segments miss IoU 0.5, so the
  // people's detections count as misses and the tracks' as false positives (MOTA
  // low); a lower threshold labels them again.
  const std::string coarse = "eval " + (tmp / "p.panopose.json").string() + " --gt " + (tmp / "gt_coarse").string();
  ASSERT_EQ(test::RunPanopose(coarse, &out), 0) << out;
  const double strict = ReadJsonFile(tmp / "results" / "track_eval.json")["combined"]["mota"].get<double>();
  ASSERT_EQ(test::RunPanopose(coarse + " --min-iou 0.1", &out), 0) << out;
  const double loose = ReadJsonFile(tmp / "results" / "track_eval.json")["combined"]["mota"].get<double>();
  std::printf("coarse ground truth: MOTA %.3f at IoU 0.5, %.3f at IoU 0.1\n", strict, loose);
  EXPECT_LT(strict, 0.5);
  EXPECT_GE(loose, 0.8);
  EXPECT_NE(test::RunPanopose(coarse + " --min-iou 0", &out), 0);
  EXPECT_THAT(out, HasSubstr("--min-iou"));

  // Bad input: an unknown variant and a missing ground-truth directory are clear errors.
  EXPECT_NE(test::RunPanopose("track " + (tmp / "p.panopose.json").string() + " --variant nope", &out), 0);
  EXPECT_THAT(out, HasSubstr("unknown tracker variant"));
  EXPECT_NE(test::RunPanopose("eval " + (tmp / "p.panopose.json").string() + " --gt " + (tmp / "nowhere").string(), &out), 0);
  EXPECT_THAT(out, HasSubstr("no mask directory"));
}

}  // namespace
}  // namespace panopose
