// `panopose track` and `panopose eval` end to end on a small synthetic-bed project
// (video, instance-PNG segments, ground-truth masks written to disk).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/json_file.h"
#include "engine/io/import_instance_png.h"
#include "engine/io/video_writer.h"
#include "engine/session/project.h"
#include "engine/track/synthetic_bed.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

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

  // Bad input: an unknown variant and a missing ground-truth directory are clear errors.
  EXPECT_NE(test::RunPanopose("track " + (tmp / "p.panopose.json").string() + " --variant nope", &out), 0);
  EXPECT_THAT(out, HasSubstr("unknown tracker variant"));
  EXPECT_NE(test::RunPanopose("eval " + (tmp / "p.panopose.json").string() + " --gt " + (tmp / "nowhere").string(), &out), 0);
  EXPECT_THAT(out, HasSubstr("no mask directory"));
}

}  // namespace
}  // namespace panopose
