#include "engine/synth/synth.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/camera/equirect_camera.h"
#include "engine/core/error.h"
#include "engine/io/coco_rle.h"
#include "engine/io/openpose_json.h"
#include "engine/session/project.h"
#include "engine/synth/ground_truth.h"
#include "engine/synth/motion.h"
#include "tests/engine/synth/synth_test_util.h"
#include "tests/test_util.h"

namespace panopose::synth {
namespace {
namespace fs = std::filesystem;

class SmallScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new panopose::test::TempDir();
    json_ = new Json(test::SmallSceneJson(512, 8));
    GenerateScene(test::Parse(*json_), *json_, dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete json_;
  }
  static fs::path Out() { return dir_->path(); }
  static panopose::test::TempDir* dir_;
  static Json* json_;
};
panopose::test::TempDir* SmallScene::dir_ = nullptr;
Json* SmallScene::json_ = nullptr;

TEST_F(SmallScene, WritesTheDocumentedLayout) {
  for (const char* p : {"scene.json", "scene.panopose.json", "videos/cam_a.mp4", "videos/cam_b.mp4",
                        "videos/cam_eval.mp4", "ground_truth/joints3d.json", "ground_truth/people.json",
                        "ground_truth/cam_a/joints2d.json", "ground_truth/cam_a/masks/000007.png",
                        "detections/cam_b/segments.json",
                        "detections/cam_b/openpose/cam_b_000000000007_keypoints.json"})
    EXPECT_TRUE(fs::exists(Out() / p)) << p;
  const Project proj = LoadProject(Out() / "scene.panopose.json");
  EXPECT_EQ(proj.rig.cameras.size(), 3u);
  EXPECT_EQ(proj.frame_count, 8);
  EXPECT_EQ(proj.videos.size(), 3u);
  EXPECT_EQ(proj.ground_truth, fs::path("ground_truth"));
  for (const auto& v : proj.videos) EXPECT_TRUE(fs::exists(proj.Resolve(v.path))) << v.path;
  for (const auto& d : proj.detections) EXPECT_TRUE(fs::exists(proj.Resolve(d.path))) << d.path;
  cv::VideoCapture cap((Out() / "videos/cam_a.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  cv::Mat frame;
  ASSERT_TRUE(cap.read(frame));
  EXPECT_EQ(frame.cols, 512);
  EXPECT_EQ(frame.rows, 256);
}

TEST_F(SmallScene, ProjectingGroundTruth3DGivesGroundTruth2D) {
  const Project proj = LoadProject(Out() / "scene.panopose.json");
  const Json j3 = ReadJsonFile(Out() / "ground_truth/joints3d.json");
  int checked = 0;
  for (const RigCamera& cam : proj.rig.cameras) {
    const Json j2 = ReadJsonFile(Out() / "ground_truth" / cam.name / "joints2d.json");
    ASSERT_EQ(j2["frames"].size(), j3["frames"].size());
    for (size_t f = 0; f < j3["frames"].size(); ++f) {
      for (size_t p = 0; p < j3["frames"][f]["people"].size(); ++p) {
        const Json& joints3 = j3["frames"][f]["people"][p]["joints"];
        const Json& joints2 = j2["frames"][f]["people"][p]["joints"];
        for (int k = 0; k < kNumJoints; ++k) {
          const Eigen::Vector3d X(joints3[k][0], joints3[k][1], joints3[k][2]);
          const auto px = cam.ProjectWorld(X);
          ASSERT_TRUE(px);
          const Eigen::Vector2d gt(joints2[k][0].get<double>(), joints2[k][1].get<double>());
          const Eigen::Vector2d d = cam.model->PixelDifference(*px, gt);
          EXPECT_LT(d.norm(), 0.01) << cam.name << " frame " << f << " person " << p << " joint " << k;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 8 * 3 * kNumJoints);
}

TEST_F(SmallScene, EveryVisibleJointLiesInItsPersonsMask) {
  int visible = 0, hidden = 0;
  for (const char* cam : {"cam_a", "cam_b", "cam_eval"}) {
    const Json j2 = ReadJsonFile(Out() / "ground_truth" / cam / "joints2d.json");
    for (const Json& fr : j2["frames"]) {
      char name[16];
      std::snprintf(name, sizeof(name), "%06d.png", fr["frame"].get<int>());
      const cv::Mat mask = cv::imread((Out() / "ground_truth" / cam / "masks" / name).string(),
                                      cv::IMREAD_UNCHANGED);
      ASSERT_EQ(mask.type(), CV_8UC1);
      for (const Json& p : fr["people"]) {
        const int id = p["id"];
        for (const Json& jt : p["joints"]) {
          if (jt[2].get<int>() != 2) {
            ++hidden;
            continue;
          }
          int col, row;
          PixelIndex(jt[0], jt[1], mask.cols, mask.rows, &col, &row);
          EXPECT_EQ(mask.at<uint8_t>(row, col), id + 1) << cam << " frame " << fr["frame"];
          ++visible;
        }
      }
    }
  }
  EXPECT_GT(visible, 200);  // not vacuous
  EXPECT_GT(hidden, 50);    // the crate and self-occlusion hide some
}

TEST_F(SmallScene, PersonBehindTheCrateIsMostlyHiddenFromTheInputCameras) {
  const Json j2 = ReadJsonFile(Out() / "ground_truth/cam_a/joints2d.json");
  const Json& joints = j2["frames"][0]["people"][2]["joints"];
  int visible_legs = 0;
  for (int k : {kRKnee, kRAnkle, kLKnee, kLAnkle}) visible_legs += joints[k][2].get<int>() == 2;
  EXPECT_EQ(visible_legs, 0);
  EXPECT_EQ(joints[kNose][2].get<int>(), 2);  // the head shows above the crate
}

TEST_F(SmallScene, SeamCrossingPersonHasOneWrappedMask) {
  const cv::Mat mask = cv::imread((Out() / "ground_truth/cam_a/masks/000000.png").string(),
                                  cv::IMREAD_UNCHANGED);
  const cv::Mat person = mask == 2;  // id 1 + 1
  const int w = mask.cols;
  ASSERT_GT(cv::countNonZero(person.col(0)), 0);
  ASSERT_GT(cv::countNonZero(person.col(w - 1)), 0);
  const int total = cv::countNonZero(person);
  cv::Mat labels, stats, centroids;
  // Unwrapped, the seam cuts it: no component holds most of it ...
  const int n = cv::connectedComponentsWithStats(person, labels, stats, centroids, 8);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  EXPECT_LT(largest, 0.8 * total);
  // ... rolled by half a turn it is one piece (up to a stray pixel of a thin limb).
  cv::Mat rolled;
  cv::hconcat(person.colRange(w / 2, w), person.colRange(0, w / 2), rolled);
  const int m = cv::connectedComponentsWithStats(rolled, labels, stats, centroids, 8);
  largest = 0;
  for (int i = 1; i < m; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  EXPECT_GE(largest, 0.97 * total);
  // The ground-truth box wraps (x0 > x1) and covers both edges.
  const Json j2 = ReadJsonFile(Out() / "ground_truth/cam_a/joints2d.json");
  const Json& box = j2["frames"][0]["people"][1]["bbox"];
  EXPECT_GT(box[0].get<int>(), box[2].get<int>());
  // The segment stays one COCO annotation.
  const Json seg = ReadJsonFile(Out() / "detections/cam_a/segments.json");
  int found = 0;
  for (const Json& a : seg["annotations"])
    if (a["image_id"] == 0 && a["panopose_gt_ids"] == Json::array({1})) {
      ++found;
      EXPECT_GT(a["bbox"][0].get<int>() + a["bbox"][2].get<int>(), w);  // wraps
    }
  EXPECT_EQ(found, 1);
}

TEST_F(SmallScene, CleanSegmentsDecodeToTheGroundTruthMasks) {
  const Json seg = ReadJsonFile(Out() / "detections/cam_b/segments.json");
  int checked = 0;
  for (const Json& a : seg["annotations"]) {
    const int frame = a["image_id"];
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", frame);
    const cv::Mat mask = cv::imread((Out() / "ground_truth/cam_b/masks" / name).string(),
                                    cv::IMREAD_UNCHANGED);
    ASSERT_EQ(a["panopose_gt_ids"].size(), 1u);  // clean: no merging
    const int id = a["panopose_gt_ids"][0];
    const cv::Mat decoded = DecodeRle(RleFromJson(JsonCursor(a["segmentation"], "seg")));
    const cv::Mat expect = (mask == id + 1) / 255;
    EXPECT_EQ(cv::countNonZero(decoded != expect), 0) << "frame " << frame << " id " << id;
    EXPECT_EQ(a["area"].get<int>(), cv::countNonZero(expect));
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST_F(SmallScene, CleanOpenPoseOutputMatchesVisibleGroundTruth) {
  const Json j2 = ReadJsonFile(Out() / "ground_truth/cam_a/joints2d.json");
  for (int f = 0; f < 8; ++f) {
    const auto people = ReadOpenPoseFrame(Out() / "detections/cam_a/openpose" /
                                          OpenPoseFileName("cam_a", f));
    ASSERT_FALSE(people.empty());
    for (const OpenPosePerson& p : people) {
      // Find the GT person with the same nose / neck.
      bool matched = false;
      for (const Json& g : j2["frames"][f]["people"]) {
        int same = 0, kept = 0;
        for (int k = 0; k < kNumJoints; ++k) {
          if (p.body[k].confidence == 0) continue;
          ++kept;
          same += std::fabs(p.body[k].x - g["joints"][k][0].get<double>()) < 2e-3 &&
                  std::fabs(p.body[k].y - g["joints"][k][1].get<double>()) < 2e-3 &&
                  g["joints"][k][2].get<int>() >= 1;
        }
        if (kept > 0 && same == kept) matched = true;
      }
      EXPECT_TRUE(matched) << "frame " << f;
    }
  }
}

TEST(Synth, SameSeedGivesByteIdenticalOutputs) {
  panopose::test::TempDir a, b, c;
  Json j = test::SmallSceneJson(128, 4, "hard");
  GenerateScene(test::Parse(j), j, a.path());
  GenerateScene(test::Parse(j), j, b.path());
  const auto ta = test::ReadTree(a.path()), tb = test::ReadTree(b.path());
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_GT(ta.size(), 30u);
  for (const auto& [name, bytes] : ta) {
    auto it = tb.find(name);
    ASSERT_NE(it, tb.end()) << name;
    EXPECT_TRUE(bytes == it->second) << name << " differs between two runs";
  }
  // A different seed changes the noisy detections.
  j["seed"] = 6;
  GenerateScene(test::Parse(j), j, c.path());
  const auto tc = test::ReadTree(c.path());
  int differ = 0;
  for (const auto& [name, bytes] : ta)
    if (name.find("openpose") != std::string::npos && tc.count(name) && tc.at(name) != bytes) ++differ;
  EXPECT_GT(differ, 0);
}

TEST(Synth, NoisyDetectionsDifferFromGroundTruthButStayClose) {
  panopose::test::TempDir dir;
  Json j = test::SmallSceneJson(512, 6, "openpose-like");
  SynthOptions opt;
  opt.write_videos = false;
  GenerateScene(test::Parse(j), j, dir.path(), opt);
  const Json j2 = ReadJsonFile(dir / "ground_truth/cam_b/joints2d.json");
  double sum = 0;
  int n = 0;
  for (int f = 0; f < 6; ++f) {
    const auto people =
        ReadOpenPoseFrame(dir / "detections/cam_b/openpose" / OpenPoseFileName("cam_b", f));
    for (const OpenPosePerson& p : people) {
      // Nearest GT neck.
      double best = 1e9;
      for (const Json& g : j2["frames"][f]["people"]) {
        if (p.body[kNeck].confidence == 0) continue;
        best = std::min(best, std::hypot(p.body[kNeck].x - g["joints"][kNeck][0].get<double>(),
                                         p.body[kNeck].y - g["joints"][kNeck][1].get<double>()));
      }
      if (best < 1e8) sum += best, ++n;
    }
  }
  ASSERT_GT(n, 5);
  EXPECT_GT(sum / n, 0.01);  // noise was added
  EXPECT_LT(sum / n, 10.0);  // ... of a few pixels at 512 px
}

TEST(SceneSpec, ErrorsNameTheFileAndTheField) {
  panopose::test::TempDir dir;
  const auto expect_error = [&](const std::string& text, const std::string& pointer) {
    const fs::path file = dir / "bad.json";
    panopose::test::WriteText(file, text);
    try {
      LoadSceneSpec(file);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file.string()), std::string::npos) << m;
      EXPECT_NE(m.find(pointer), std::string::npos) << m;
    }
  };
  expect_error(R"({"people": [{"motion": {"kind": "fly"}}]})", "/people/0/motion/kind");
  expect_error(R"({"people": [{"hieght_m": 1.8, "motion": {"kind": "stand"}}]})", "hieght_m");
  expect_error(R"({"resolution": [300, 100]})", "/resolution");
  expect_error(R"({"people": [{"colours": {"top": "#12345"}, "motion": {"kind": "stand"}}]})",
               "/people/0/colours/top");
  expect_error(R"({"occluders": [{"centre": [0, 1], "size": [1, -1, 1]}]})", "/occluders/0/size");
  expect_error(R"({"detector_noise": "perfect"})", "/detector_noise");
  // A missing BVH clip is reported when the motion is computed, naming the field.
  panopose::test::WriteText(dir / "clip.json",
                            R"({"frames": 2, "people": [{"motion": {"kind": "bvh", "file": "missing.bvh"}}]})");
  try {
    ComputeSceneMotion(LoadSceneSpec(dir / "clip.json"));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/people/0/motion/file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("clip.json"), std::string::npos) << e.what();
  }
}

TEST(SynthCli, ListsPresetsAndReportsSpecErrors) {
  std::string out;
  ASSERT_EQ(panopose::test::RunPanopose("synth --list-presets", &out), 0) << out;
  for (const char* p : {"occluded-crate", "double-square-8", "random-walk", "seminar-room",
                        "outdoor-2", "outdoor-4", "outdoor-6", "cmu-bvh"})
    EXPECT_NE(out.find(p), std::string::npos) << p;
  panopose::test::TempDir dir;
  panopose::test::WriteText(dir / "s.json", R"({"fps": -3})");
  EXPECT_EQ(panopose::test::RunPanopose("synth " + (dir / "s.json").string() + " --out " +
                                            (dir / "o").string(),
                                        &out),
            1);
  EXPECT_NE(out.find("s.json"), std::string::npos) << out;
  EXPECT_NE(out.find("/fps"), std::string::npos) << out;
}

// A directory named like the preset (e.g. an earlier --out of that preset) in the
// working directory is not a scene file: --preset always names a preset.
TEST(SynthCli, PresetBesideADirectoryOfThatName) {
  panopose::test::TempDir dir;
  std::filesystem::create_directories(dir / "random-walk");
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  std::string out;
  const int rc = panopose::test::RunPanopose(
      "synth --preset random-walk --frames 2 --width 64 --no-videos --out " + (dir / "o").string(), &out);
  std::filesystem::current_path(cwd);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "o/scene.panopose.json")) << out;
}

}  // namespace
}  // namespace panopose::synth
