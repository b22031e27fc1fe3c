// `panopose fit` and `panopose eval-pose` end to end on a small synthetic project
// laid out the way `panopose synth` writes one (OpenPose JSON per camera, ground
// truth joints3d.json and <camera>/joints2d.json).
#include <fstream>

#include <gtest/gtest.h>

#include "engine/fit/fit_results_io.h"
#include "engine/fit/synthetic_walker.h"
#include "engine/io/openpose_json.h"
#include "engine/session/project.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

namespace fs = std::filesystem;

void WriteJson(const fs::path& f, const Json& j) {
  fs::create_directories(f.parent_path());
  std::ofstream(f) << j.dump();
}

fs::path MakeProject(const test::TempDir& dir, int frames) {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6.5, 1.4);
  ro.evaluation_yaw_deg = -90;
  const Rig rig = MakeStereo360Rig(ro);
  SyntheticSceneSpec spec;
  spec.frames = frames;
  spec.noise = Noise2DSpec::OpenPoseLike();
  spec.people.push_back(WalkerSpec{});
  WalkerSpec second;
  second.radius_m = 0;
  second.height_m = 1.62;
  spec.people.push_back(second);
  spec.hide_person = 1, spec.hide_from = 10, spec.hide_to = 14;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);

  Project p;
  p.name = "fit-cli";
  p.rig = rig;
  p.frame_count = frames;
  p.ground_truth = "ground_truth";
  p.results.skeletons = "results/skeletons.json";
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const std::string name = rig.cameras[c].name;
    p.detections.push_back({name, DetectionFormat::kOpenPoseJson, fs::path("detections") / name / "openpose"});
    Json gt_frames = Json::array();
    for (int f = 0; f < frames; ++f) {
      // Detections in reverse order, to prove the association does not use order.
      std::vector<OpenPosePerson> people;
      Json gt_people = Json::array();
      for (int i = static_cast<int>(spec.people.size()) - 1; i >= 0; --i) {
        const auto& v = scene.observed[i].frames[f][c];
        if (!v) continue;
        OpenPosePerson op;
        for (int j = 0; j < kNumJoints; ++j)
          if (v->joints[j].present()) op.body[j] = {v->joints[j].px.x(), v->joints[j].px.y(), v->joints[j].confidence};
        people.push_back(op);
      }
      for (size_t i = 0; i < spec.people.size(); ++i) {
        Json joints = Json::array();
        const auto& v = scene.clean[i].frames[f][c];
        for (int j = 0; j < kNumJoints; ++j)
          joints.push_back(v && v->joints[j].present() ? Json::array({v->joints[j].px.x(), v->joints[j].px.y(), 2})
                                                       : Json::array({0, 0, 0}));
        gt_people.push_back({{"id", i}, {"joints", joints}});
      }
      fs::create_directories(dir / "detections" / name / "openpose");
      WriteOpenPoseFrame(dir / "detections" / name / "openpose" / OpenPoseFileName(name, f), people);
      gt_frames.push_back({{"frame", f}, {"people", gt_people}});
    }
    WriteJson(dir / "ground_truth" / name / "joints2d.json", {{"frames", gt_frames}});
  }
  Json frames3 = Json::array();
  for (int f = 0; f < frames; ++f) {
    Json people = Json::array();
    for (size_t i = 0; i < spec.people.size(); ++i) {
      Json joints = Json::array();
      for (const auto& j : scene.gt[i][f].joints) joints.push_back({j.x(), j.y(), j.z()});
      people.push_back({{"id", i}, {"joints", joints}});
    }
    frames3.push_back({{"frame", f}, {"people", people}});
  }
  WriteJson(dir / "ground_truth" / "joints3d.json", {{"schema", "panopose.synth.joints3d"}, {"frames", frames3}});
  const fs::path file = dir / "scene.panopose.json";
  SaveProject(&p, file);
  return file;
}

TEST(FitCli, FitsExportsAndEvaluates) {
  test::TempDir dir;
  const fs::path project = MakeProject(dir, 40);
  std::string out;
  ASSERT_EQ(test::RunPanopose("fit " + project.string() + " --export export", &out), 0) << out;
  EXPECT_NE(out.find("2 people"), std::string::npos) << out;
  const FitResults res = LoadFitResults(dir / "results" / "skeletons.json");
  ASSERT_EQ(res.people.size(), 2u);
  EXPECT_EQ(res.people[1].person_id, 1);
  EXPECT_EQ(res.people[1].summary.coasting, 4);
  EXPECT_EQ(res.people[0].frames.size(), 40u);
  for (const char* f : {"person_0.bvh", "person_0.csv", "person_0.json", "person_0.trc", "person_1.bvh"})
    EXPECT_TRUE(fs::exists(dir / "export" / f)) << f;

  ASSERT_EQ(test::RunPanopose("eval-pose " + project.string(), &out), 0) << out;
  EXPECT_NE(out.find("MPJPE fit"), std::string::npos) << out;
  {
    // The pooled row lies between the people's rows (a joint-weighted mean).
    auto first_number_after = [&](const std::string& row_start) {
      const size_t at = out.find(row_start);
      EXPECT_NE(at, std::string::npos) << row_start << "\n" << out;
      return at == std::string::npos ? -1.0 : std::stod(out.substr(at + row_start.size()));
    };
    const double p0 = first_number_after("| 0 | "), p1 = first_number_after("| 1 | ");
    const double all = first_number_after("| all (pooled) | ");
    EXPECT_GE(all, std::min(p0, p1) - 0.05) << out;
    EXPECT_LE(all, std::max(p0, p1) + 0.05) << out;
  }
  EXPECT_NE(out.find("Table 3 protocol, evaluation camera"), std::string::npos) << out;
}

TEST(FitCli, MissingProjectIsAClearError) {
  std::string out;
  EXPECT_EQ(test::RunPanopose("fit /nonexistent/x.panopose.json", &out), 1);
  EXPECT_NE(out.find("/nonexistent/x.panopose.json"), std::string::npos) << out;
}

}  // namespace
}  // namespace panopose
