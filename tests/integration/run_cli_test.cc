// `panopose run` end to end on a small `panopose synth` project: detection is
// skipped (the project has detections), tracking and fitting run, every result file
// is written, and the fit uses the tracker's association (person ids are track ids,
// each of which must follow one ground-truth person closely).
#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/eval/pose_metrics.h"
#include "engine/fit/fit_inputs.h"
#include "engine/fit/fit_results_io.h"
#include "engine/session/project.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

namespace fs = std::filesystem;

// A `panopose synth` random-walk project of `frames` frames (no videos) in `dir`;
// its project file, or empty (with a test failure) when synth failed.
fs::path SynthRandomWalk(const fs::path& dir, int frames) {
  std::string out;
  const int rc = test::RunPanopose(
      "synth --preset random-walk --frames " + std::to_string(frames) + " --no-videos --out " + dir.string(), &out);
  EXPECT_EQ(rc, 0) << out;
  if (rc != 0) return {};
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find(".panopose.json") != std::string::npos) return e.path();
  ADD_FAILURE() << "synth wrote no project file in " << dir;
  return {};
}

TEST(RunCli, TracksAndFitsASynthProject) {
  test::TempDir dir;
  std::string out;
  const fs::path project = SynthRandomWalk(dir / "rw", 30);
  ASSERT_FALSE(project.empty());

  ASSERT_EQ(test::RunPanopose("run " + project.string() + " --export export", &out), 0) << out;
  EXPECT_NE(out.find("run [1/3] detect: skipped"), std::string::npos) << out;
  EXPECT_NE(out.find("run [2/3] track"), std::string::npos) << out;
  EXPECT_NE(out.find("run [3/3] fit"), std::string::npos) << out;

  const Project p = LoadProject(project);
  const fs::path tracks = p.Resolve(p.results.tracks.empty() ? fs::path("results/tracks.json") : p.results.tracks);
  const fs::path skel =
      p.Resolve(p.results.skeletons.empty() ? fs::path("results/skeletons.json") : p.results.skeletons);
  EXPECT_TRUE(fs::exists(tracks));
  ASSERT_TRUE(fs::exists(skel));
  const FitResults res = LoadFitResults(skel);
  ASSERT_GE(res.people.size(), 4u);  // four people walk in random-walk (false positives may add tracks)

  // Every ground-truth person is followed by some track whose fit is close to it.
  const GroundTruth gt = LoadGroundTruth(p);
  ASSERT_EQ(gt.joints3d.size(), 4u);
  for (size_t g = 0; g < gt.joints3d.size(); ++g) {
    double best = 1e9;
    int best_id = -1;
    for (const PersonFit& f : res.people) {
      EXPECT_EQ(f.frames.size(), 30u);
      const PoseErrors e = ComputePoseErrors(FittedPoses(f), gt.joints3d[g]);
      if (e.joints >= 18 * 10 && e.mpjpe_mm < best) best = e.mpjpe_mm, best_id = f.person_id;
    }
    EXPECT_LT(best, 250.0) << "ground-truth person " << g << " best track " << best_id;
  }
  EXPECT_TRUE(fs::exists(dir / "rw" / "export" / ("person_" + std::to_string(res.people[0].person_id) + ".bvh")));
}

// `run --set key=value` overrides a fit option as `fit --set` does; a bad one fails
// before anything is tracked or written.
TEST(RunCli, SetOverridesAFitOptionAndABadOneFailsFirst) {
  test::TempDir dir;
  std::string out;
  const fs::path project = SynthRandomWalk(dir / "rw", 20);
  ASSERT_FALSE(project.empty());
  EXPECT_NE(test::RunPanopose("run " + project.string() + " --set no_such_option=1", &out), 0);
  EXPECT_NE(out.find("no_such_option"), std::string::npos) << out;
  EXPECT_NE(test::RunPanopose("run " + project.string() + " --set s=-1", &out), 0);
  EXPECT_NE(out.find("s must be positive"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "rw" / "results" / "tracks.json"));

  ASSERT_EQ(test::RunPanopose("run " + project.string() + " --set single_view_floor_weight=0 --quiet", &out), 0) << out;
  const Project p = LoadProject(project);
  const FitResults res = LoadFitResults(
      p.Resolve(p.results.skeletons.empty() ? fs::path("results/skeletons.json") : p.results.skeletons));
  EXPECT_FALSE(res.people.empty());
  ASSERT_TRUE(res.settings.contains("overrides"));
  EXPECT_EQ(res.settings["overrides"], nlohmann::json::array({"single_view_floor_weight=0"}));
}

TEST(RunCli, ProjectWithoutDetectionsOrDetectorIsAClearError) {
  test::TempDir dir;
  Project p;
  p.name = "empty";
  Stereo360RigOptions ro;
  p.rig = MakeStereo360Rig(ro);
  const fs::path file = dir / "e.panopose.json";
  SaveProject(&p, file);
  std::string out;
  ::setenv("PANOPOSE_CACHE_DIR", (dir / "cache").string().c_str(), 1);  // no models there
  EXPECT_NE(test::RunPanopose("run " + file.string(), &out), 0);
  ::unsetenv("PANOPOSE_CACHE_DIR");
  EXPECT_NE(out.find("no detections"), std::string::npos) << out;
}

// A joint_fix edit in the project (as the GUI's joint drag adds it) moves that
// person's fitted skeleton at that frame towards the fix; other frames far away stay.
TEST(RunCli, TheFitUsesJointFixEdits) {
  test::TempDir dir;
  std::string out;
  const fs::path project = SynthRandomWalk(dir / "rw", 20);
  ASSERT_FALSE(project.empty());
  ASSERT_EQ(test::RunPanopose("run " + project.string() + " --quiet", &out), 0) << out;
  Project p = LoadProject(project);
  const fs::path skel = p.Resolve("results/skeletons.json");
  const FitResults before = LoadFitResults(skel);
  ASSERT_FALSE(before.people.empty());
  // Move the fitted neck of the first person at frame 10, as seen by the first
  // camera, 25 px to the right.
  const PersonFit& pf = before.people[0];
  const RigCamera& cam = p.rig.cameras[p.rig.InputCameras()[0]];
  const auto px = cam.ProjectWorld(pf.frames[10].pose.joints[kNeck]);
  ASSERT_TRUE(px);
  Edit e;
  e.kind = EditKind::kJointFix;
  e.person = pf.person_id;
  e.camera = cam.name;
  e.frame = 10;
  e.joint = kNeck;
  e.position = *px + Eigen::Vector2d(25, 0);
  p.edits.push_back(e);
  SaveProject(&p, project);
  ASSERT_EQ(test::RunPanopose("run " + project.string() + " --quiet", &out), 0) << out;
  const FitResults after = LoadFitResults(skel);
  const PersonFit* fixed = nullptr;
  for (const PersonFit& f : after.people)
    if (f.person_id == pf.person_id) fixed = &f;
  ASSERT_TRUE(fixed);
  const auto px_after = cam.ProjectWorld(fixed->frames[10].pose.joints[kNeck]);
  ASSERT_TRUE(px_after);
  EXPECT_LT(cam.model->PixelDifference(*px_after, e.position).norm(),
            cam.model->PixelDifference(*px, e.position).norm() - 2.0)
      << "the fitted neck did not move towards the fix";
  EXPECT_LT((fixed->frames[0].pose.joints[kNeck] - pf.frames[0].pose.joints[kNeck]).norm(), 0.05);
}

}  // namespace
}  // namespace panopose
