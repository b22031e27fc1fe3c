#include "engine/export/skeleton_export.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/fit/fit_results_io.h"
#include "engine/fit/synthetic_walker.h"
#include "engine/io/bvh.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

PersonFit SmallFit(int hide_to = 0) {
  Stereo360RigOptions ro;
  const Rig rig = MakeStereo360Rig(ro);
  SyntheticSceneSpec spec;
  spec.people.push_back(WalkerSpec{});
  spec.frames = 12;
  spec.hide_person = 0, spec.hide_from = 0, spec.hide_to = hide_to;
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  return FitPerson(rig, scene.observed[0], FitOptions{});
}

TEST(BvhExport, ReimportReproducesFittedJoints) {
  const PersonFit fit = SmallFit(2);  // two missing frames at the start
  ExportOptions o;
  const std::string text = BvhText(fit, o);
  const BvhClip clip = ParseBvh(text, "export.bvh");
  ASSERT_EQ(clip.frame_count, 12);
  EXPECT_NEAR(clip.frame_time_s, 1.0 / 30, 1e-8);
  // Y-up centimetres back to Z-up metres.
  Eigen::Matrix3d c;
  c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  for (int f = 0; f < clip.frame_count; ++f) {
    std::vector<Eigen::Vector3d> pos;
    clip.ForwardKinematics(f, &pos);
    const Pose3D& ref = fit.frames[std::max(f, 2)].pose;  // missing frames repeat the first fit
    for (int j = 0; j < kNumJoints; ++j) {
      const int node = clip.Find(JointName(j));
      ASSERT_GE(node, 0) << JointName(j);
      const Eigen::Vector3d p = c.transpose() * pos[node] / 100.0;
      EXPECT_NEAR((p - ref.joints[j]).norm(), 0, 1e-5) << JointName(j) << " frame " << f;
    }
  }
  // Rest offsets carry the fitted bone lengths.
  const int elbow = clip.Find("RElbow");
  EXPECT_NEAR(clip.joints[elbow].offset.norm() / 100.0, fit.bones.Length(BoneOfJoint(kRElbow)), 1e-6);
}

TEST(CsvJsonTrcExport, HeadersRowsAndMissingFrames) {
  const PersonFit fit = SmallFit(2);
  const std::string csv = JointsCsvText(fit);
  std::istringstream is(csv);
  std::string header, row0, row5;
  std::getline(is, header);
  std::getline(is, row0);
  for (int i = 0; i < 5; ++i) std::getline(is, row5);
  EXPECT_EQ(header.rfind("frame,time_s,status,Nose_x,Nose_y,Nose_z,Neck_x", 0), 0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 3 + 3 * kNumJoints - 1);
  EXPECT_EQ(row0.rfind("0,0.000000,missing,,,", 0), 0u);
  EXPECT_EQ(row5.rfind("5,0.166667,fitted,", 0), 0u);

  const Json j = ParseJsonText(JointsJsonText(fit), "joints.json");
  EXPECT_EQ(j["frames"].size(), 12u);
  EXPECT_TRUE(j["frames"][0]["joints"][0].is_null());
  EXPECT_NEAR(j["frames"][5]["joints"][kNeck][2].get<double>(), fit.frames[5].pose.joints[kNeck].z(), 1e-9);

  const std::string trc = TrcText(fit, "p.trc");
  std::istringstream ts(trc);
  std::string l1, l2, l3, l4, l5, l6, l7;
  std::getline(ts, l1), std::getline(ts, l2), std::getline(ts, l3), std::getline(ts, l4),
      std::getline(ts, l5), std::getline(ts, l6), std::getline(ts, l7);
  EXPECT_EQ(l1, "PathFileType\t4\t(X/Y/Z)\tp.trc");
  EXPECT_EQ(l3, "30.00\t30.00\t12\t18\tm\t30.00\t1\t12");
  EXPECT_EQ(l4.rfind("Frame#\tTime\tNose\t\t\tNeck", 0), 0u);
  EXPECT_EQ(l5.rfind("\t\tX1\tY1\tZ1\tX2", 0), 0u);
  EXPECT_TRUE(l6.empty());
  // Frame 6 (1-based) is fitted: Y-up, so the file's Y is the world Z.
  for (int i = 0; i < 5; ++i) std::getline(ts, l7);
  std::istringstream row(l7);
  std::vector<std::string> cells;
  for (std::string cell; std::getline(row, cell, '\t');) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 2u + 3 * kNumJoints);
  EXPECT_NEAR(std::stod(cells[2 + 3 * kNeck + 1]), fit.frames[5].pose.joints[kNeck].z(), 1e-6);
  EXPECT_NEAR(std::stod(cells[2 + 3 * kNeck + 2]), -fit.frames[5].pose.joints[kNeck].y(), 1e-6);
}

TEST(ExportPerson, WritesFourFiles) {
  test::TempDir dir;
  const auto files = ExportPerson(SmallFit(), dir / "out");
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  EXPECT_EQ(LoadBvh(files[0]).frame_count, 12);
}

TEST(FitResultsIo, RoundTrip) {
  test::TempDir dir;
  FitResults r;
  r.people.push_back(SmallFit(3));
  r.people[0].person_id = 7;
  r.people[0].frames[1].turned = true;
  r.people[0].frames[2].backward = true;
  r.people[0].frames[1].mirrored_groups = 2;
  r.people[0].frames[2].swapped_groups = 1;
  r.people[0].frames[1].floor_legs = 2;
  r.people[0].frames[2].floor_rebase_m = -0.375;
  r.people[0].bones.bones[BoneOfJoint(kLEar)].data_override = true;
  for (auto& st : r.people[0].bones.bones) st.shoulder_span = false;
  r.people[0].bones.bones[BoneOfJoint(kRShoulder)].shoulder_span = true;
  r.people[0].bones.bones[BoneOfJoint(kLEar)].data_m = 0.11;
  r.people[0].bones.bones[BoneOfJoint(kLEar)].data_se_m = 0.004;
  r.people[0].bones.bones[BoneOfJoint(kLEar)].prior_weight = 0.25;
  r.people[0].summary.monocular = true;
  r.people[0].summary.height_scale = 0.93;
  r.people[0].summary.floor_height_m = 0.07;
  r.people.push_back(SmallFit(2));
  r.people[1].summary.floor_height_m = std::nan("");  // no floor height: null in the file, NaN back
  SaveFitResults(r, dir / "res" / "skeletons.json");
  const FitResults back = LoadFitResults(dir / "res" / "skeletons.json");
  ASSERT_EQ(back.people.size(), 2u);
  EXPECT_TRUE(back.people[0].summary.monocular);
  EXPECT_DOUBLE_EQ(back.people[0].summary.height_scale, 0.93);
  EXPECT_DOUBLE_EQ(back.people[0].summary.floor_height_m, 0.07);
  EXPECT_FALSE(back.people[1].summary.monocular);
  EXPECT_DOUBLE_EQ(back.people[1].summary.height_scale, 1.0);
  EXPECT_TRUE(std::isnan(back.people[1].summary.floor_height_m));
  const PersonFit &a = r.people[0], &b = back.people[0];
  EXPECT_EQ(b.person_id, 7);
  ASSERT_EQ(b.frames.size(), a.frames.size());
  ASSERT_EQ(b.naive.size(), a.naive.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    EXPECT_EQ(b.frames[f].status, a.frames[f].status);
    EXPECT_EQ(b.frames[f].turned, a.frames[f].turned);
    EXPECT_EQ(b.frames[f].backward, a.frames[f].backward);
    EXPECT_EQ(b.frames[f].mirrored_groups, a.frames[f].mirrored_groups);
    EXPECT_EQ(b.frames[f].swapped_groups, a.frames[f].swapped_groups);
    EXPECT_EQ(b.frames[f].floor_legs, a.frames[f].floor_legs);
    EXPECT_EQ(b.frames[f].floor_rebase_m, a.frames[f].floor_rebase_m);
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_EQ(b.frames[f].pose.valid[j], a.frames[f].pose.valid[j]);
      if (a.frames[f].pose.valid[j]) {
        EXPECT_NEAR((b.frames[f].pose.joints[j] - a.frames[f].pose.joints[j]).norm(), 0, 1e-12);
      }
      EXPECT_EQ(b.naive[f].valid[j], a.naive[f].valid[j]);
    }
  }
  for (int k = 0; k < kNumBones; ++k) {
    EXPECT_DOUBLE_EQ(b.bones.Length(k), a.bones.Length(k));
    EXPECT_EQ(b.bones.bones[k].data_override, k == BoneOfJoint(kLEar)) << k;
    EXPECT_EQ(b.bones.bones[k].shoulder_span, k == BoneOfJoint(kRShoulder)) << k;
    EXPECT_DOUBLE_EQ(b.bones.bones[k].data_m, a.bones.bones[k].data_m);
    EXPECT_DOUBLE_EQ(b.bones.bones[k].data_se_m, a.bones.bones[k].data_se_m);
    EXPECT_DOUBLE_EQ(b.bones.bones[k].prior_weight, a.bones.bones[k].prior_weight);
  }
  // A bad status names the file and the JSON pointer.
  Json j = FitResultsToJson(r);
  j["people"][0]["frames"][1]["status"] = "flying";
  try {
    FitResultsFromJson(JsonCursor(j, "x.json"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/people/0/frames/1/status"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panopose
