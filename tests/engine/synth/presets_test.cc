#include "engine/synth/presets.h"

#include <gtest/gtest.h>

#include "engine/camera/equirect_camera.h"
#include "engine/core/error.h"
#include "engine/synth/ground_truth.h"
#include "engine/synth/motion.h"
#include "engine/synth/render.h"
#include "engine/synth/synth.h"

namespace panopose::synth {
namespace {

SceneSpec Preset(const std::string& name, int width = 0) {
  Json j = PresetJson(name, "/nonexistent");
  SpecOverrides o;
  o.width = width;
  ApplyOverrides(o, &j);
  return SceneSpecFromJson(JsonCursor(j, "preset " + name), {});
}

TEST(Presets, AllParseWithAtLeast300FramesAndAnEvaluationCamera) {
  const auto list = ListPresets();
  ASSERT_EQ(list.size(), 8u);
  for (const PresetInfo& p : list) {
    const SceneSpec s = Preset(p.name);
    EXPECT_GE(s.frames, 300) << p.name;
    EXPECT_TRUE(s.rig.evaluation_position.has_value()) << p.name;
    const Rig rig = MakeSceneRig(s);
    EXPECT_EQ(rig.EvaluationCameras().size(), 1u) << p.name;
    EXPECT_EQ(s.width, 1920) << p.name;
  }
  EXPECT_THROW(PresetJson("nope"), Error);
}

TEST(Presets, MatchThePapersDatasets) {
  struct Expect {
    const char* name;
    size_t people;
    double baseline;
  };
  for (const Expect& e : {Expect{"occluded-crate", 1, 3.6}, Expect{"double-square-8", 3, 3.6},
                          Expect{"random-walk", 4, 3.6}, Expect{"seminar-room", 5, 2.4},
                          Expect{"outdoor-2", 2, 3.5}, Expect{"outdoor-4", 4, 3.5},
                          Expect{"outdoor-6", 6, 3.5}}) {
    const SceneSpec s = Preset(e.name);
    EXPECT_EQ(s.people.size(), e.people) << e.name;
    EXPECT_DOUBLE_EQ(s.rig.baseline_m, e.baseline) << e.name;
  }
  EXPECT_FALSE(Preset("occluded-crate").occluders.empty());
  EXPECT_EQ(Preset("double-square-8").people[0].motion.kind, "figure8");
  EXPECT_EQ(Preset("double-square-8").people[1].motion.kind, "figure8");
}

TEST(Presets, OutdoorPeopleStayInTheFront180DegreesOfBothCameras) {
  for (const char* name : {"outdoor-2", "outdoor-4", "outdoor-6"}) {
    const SceneSpec s = Preset(name, 256);
    const Rig rig = MakeSceneRig(s);
    const auto poses = ComputeSceneMotion(s);
    for (int ci : rig.InputCameras()) {
      const auto* eq = dynamic_cast<const EquirectCamera*>(rig.cameras[ci].model.get());
      for (int f = 0; f < s.frames; f += 5)
        for (const BodyPose& p : poses[f])
          for (const auto& j : p.joints) {
            const auto px = rig.cameras[ci].ProjectWorld(j);
            ASSERT_TRUE(px);
            EXPECT_LT(std::fabs(eq->XToAzimuth(px->x())), DegToRad(90.0)) << name << " frame " << f;
          }
    }
  }
}

TEST(Presets, SeminarRoomHasDoubleOcclusions) {
  const SceneSpec s = Preset("seminar-room", 512);
  const Rig rig = MakeSceneRig(s, false);
  const auto poses = ComputeSceneMotion(s);
  const StaticScene scene = BuildStaticScene(s);
  std::vector<BackgroundImage> bgs;
  std::vector<CameraRays> rays;
  for (const RigCamera& c : rig.cameras) {
    bgs.push_back(RenderBackground(scene, c, 1));
    rays.push_back(MakeCameraRays(c));
  }
  std::vector<double> heights;
  for (const auto& p : s.people) heights.push_back(p.height_m);
  int double_occluded = 0;
  for (int f = 0; f < s.frames; f += 10) {
    std::vector<PersonGeometry> geo;
    for (size_t i = 0; i < s.people.size(); ++i)
      geo.push_back(BuildPersonGeometry(poses[f][i], MakeBodyShape(s.people[i]), s.people[i]));
    std::vector<int> seen(s.people.size(), 0);
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      FrameBuffers fb;
      RenderFrame(bgs[c], rays[c], geo, true, &fb);
      const auto views = ComputeGroundTruthViews(rig.cameras[c], rays[c], fb, poses[f], geo, heights);
      for (const auto& v : views) {
        int vis = 0;
        for (const auto& j : v.joints) vis += j.v == 2;
        if (vis >= 3) seen[v.id] = 1;
      }
    }
    for (int x : seen) double_occluded += x == 0;
  }
  EXPECT_GT(double_occluded, 0) << "nobody was hidden from both cameras";
}

}  // namespace
}  // namespace panopose::synth
