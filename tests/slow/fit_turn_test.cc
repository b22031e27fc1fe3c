// The turn hypothesis (FitOptions::turn_check, docs/fitting.md "Turn hypothesis"),
// end to end on the synth outdoor-4 preset (default seed, 90 frames, openpose-like
// noise, ground-truth association as `panopose fit`): person 1, about 9-10 m from
// the cameras, is fitted facing ~50 degrees away from the truth for the whole clip
// without it (the temporal terms hold the first frames' wrong facing); with it, the
// frames whose naive shoulders disagree are solved again from the turned skeleton.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/eval/pose_metrics.h"
#include "engine/fit/fit_inputs.h"
#include "engine/fit/skeleton_fitter.h"
#include "engine/session/project.h"
#include "engine/synth/presets.h"
#include "engine/synth/synth.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

// A `panopose synth` preset, `frames` frames (90 unless given) without videos or
// masks, written under `dir` and loaded as `panopose fit` loads it (ground-truth
// association).
struct SynthFitBed {
  Project project;
  GroundTruth gt;
  LoadedObservations obs;
};
SynthFitBed MakeSynthFitBed(const std::string& preset, int seed, const std::filesystem::path& dir,
                            int frames = 90) {
  Json j = synth::PresetJson(preset);
  synth::SpecOverrides o;
  o.frames = frames;
  o.seed = seed;
  synth::ApplyOverrides(o, &j);
  const synth::SceneSpec spec = synth::SceneSpecFromJson(JsonCursor(j, "preset " + preset), {});
  synth::SynthOptions so;
  so.write_videos = false;
  so.write_masks = false;
  const synth::SynthSummary s = synth::GenerateScene(spec, j, dir, so);
  SynthFitBed b;
  b.project = LoadProject(s.project_file);
  b.gt = LoadGroundTruth(b.project);
  b.obs = LoadProjectObservations(b.project, &b.gt);
  return b;
}

TEST(FitTurnHypothesis, Outdoor4FarPersonFacesTheRightWay) {
  test::TempDir dir;
  const SynthFitBed bed = MakeSynthFitBed("outdoor-4", -1, dir.path());
  const Project& project = bed.project;
  const GroundTruth& gt = bed.gt;
  const LoadedObservations& obs = bed.obs;
  ASSERT_GE(obs.people.size(), 2u);
  const PersonObservations& person = obs.people[1];
  ASSERT_EQ(person.person_id, 1);

  auto mpjpe = [&](bool turn, int* turned) {
    FitOptions opt = FitOptions::FromSettings(project.settings);
    opt.turn_check = turn;
    opt.bidirectional = false;  // the hypothesis alone (the backward pass meets turns too)
    const PersonFit fit = FitPerson(project.rig, person, opt);
    *turned = 0;
    for (const FitFrame& f : fit.frames) *turned += f.turned;
    return ComputePoseErrors(FittedPoses(fit), gt.joints3d[1]).mpjpe_mm;
  };
  int turned_off = 0, turned_on = 0;
  const double off = mpjpe(false, &turned_off), on = mpjpe(true, &turned_on);
  // Measured (Dec 22 2026): off 80.4 mm, on 50.4 mm (naive 109.7 mm); Dec 24 2026, with
  // the facing term and the face bundle's own covariance: off 84.4 mm, on 48.5 mm.
  EXPECT_EQ(turned_off, 0);
  EXPECT_GE(turned_on, 1);
  EXPECT_LT(on, 0.8 * off) << on << " vs " << off;
  EXPECT_LT(on, 65) << on;
  std::printf("outdoor-4 person 1: turn hypothesis off %.1f mm, on %.1f mm (%d frames turned)\n", off, on, turned_on);
}

// Facing (FitOptions::facing_weight, docs/fitting.md "Facing"), end to end on the
// synth seminar-room preset, seed 2 (90 frames, openpose-like noise, FitPeople as
// `panopose fit`): person 0 is seen by one camera only (behind the panel from the
// other), fitted from that camera and the floor. From one camera the near and the
// far shoulder look alike, and without the facing term its upper body is turned by
// 180 degrees under the head for most of the clip. The synthetic people's noses are
// 11-14 cm in front of their shoulder lines in every frame.
TEST(FitFacing, AOneCameraPersonKeepsItsShouldersUnderItsHead) {
  test::TempDir dir;
  const SynthFitBed bed = MakeSynthFitBed("seminar-room", 2, dir.path());
  const Project& project = bed.project;
  const GroundTruth& gt = bed.gt;
  const LoadedObservations& obs = bed.obs;
  ASSERT_GE(obs.people.size(), 2u);

  struct Result {
    double mpjpe = 0;   // person 0
    int behind = 0;     // person 0's frames whose fitted nose is behind its shoulder line
    int behind_all = 0; // the same over everyone
    bool monocular = false;
  };
  auto fit = [&](double weight) {
    FitOptions opt = FitOptions::FromSettings(project.settings);
    opt.facing_weight = weight;
    const std::vector<PersonFit> fits = FitPeople(project.rig, obs.people, opt, 2);
    Result r;
    for (const PersonFit& f : fits) {
      int behind = 0;
      for (const FitFrame& fr : f.frames) {
        const Pose3D& p = fr.pose;
        if (fr.status == FitStatus::kMissing || !p.valid[kNose] || !p.valid[kRShoulder] || !p.valid[kLShoulder])
          continue;
        const Eigen::Vector3d left = p.joints[kLShoulder] - p.joints[kRShoulder];
        const Eigen::Vector3d front(left.y(), -left.x(), 0.0);
        behind += (p.joints[kNose] - p.joints[kNeck]).dot(front) < 0;
      }
      r.behind_all += behind;
      if (f.person_id == 0) {
        r.behind = behind;
        r.monocular = f.summary.monocular;
        r.mpjpe = ComputePoseErrors(FittedPoses(f), gt.joints3d[0]).mpjpe_mm;
      }
    }
    return r;
  };
  const Result off = fit(0.0), on = fit(FitOptions().facing_weight);
  // Measured (Dec 24 2026): person 0 off 289.8 mm with 65 frames behind, on 219.8 mm
  // with 0; everyone 73 -> 4 frames behind.
  EXPECT_GT(FitOptions().facing_weight, 0);
  EXPECT_TRUE(off.monocular && on.monocular);
  EXPECT_GE(off.behind, 30);
  EXPECT_LE(on.behind, 2);
  EXPECT_LT(on.behind_all, 0.2 * off.behind_all);
  EXPECT_LT(on.mpjpe, 0.85 * off.mpjpe) << on.mpjpe << " vs " << off.mpjpe;
  std::printf("seminar-room seed 2 person 0 (one camera): facing off %.1f mm (%d frames behind), on %.1f mm (%d); "
              "everyone %d -> %d frames behind\n",
              off.mpjpe, off.behind, on.mpjpe, on.behind, off.behind_all, on.behind_all);
}

// The hip-side term (FitOptions::hip_side_weight, docs/fitting.md "Hip side") on
// the synth seminar-room preset, seed 2 (90 frames, openpose-like noise, ground-truth
// association): person 4 spends long stretches seen by one camera, whose rays let
// the fit carry one hip across to the other side (the skeleton has no pelvis; each
// hip hangs from the neck on its own bone). The synthetic hips are 17-19 cm apart
// along the shoulder line in every frame.
TEST(FitHipSide, APersonOneCameraSeesKeepsItsHipsOnTheirSides) {
  test::TempDir dir;
  const SynthFitBed bed = MakeSynthFitBed("seminar-room", 2, dir.path());
  ASSERT_GE(bed.obs.people.size(), 5u);
  struct Result {
    double mpjpe = 0;    // person 4
    int crossed = 0;     // person 4's frames with the left hip right of the right hip
    int crossed_all = 0; // the same over everyone
  };
  auto fit = [&](double weight) {
    FitOptions opt = FitOptions::FromSettings(bed.project.settings);
    opt.hip_side_weight = weight;
    const std::vector<PersonFit> fits = FitPeople(bed.project.rig, bed.obs.people, opt, 2);
    Result r;
    for (const PersonFit& f : fits) {
      int crossed = 0;
      for (const FitFrame& fr : f.frames) {
        const Pose3D& p = fr.pose;
        if (fr.status == FitStatus::kMissing || !p.valid[kRHip] || !p.valid[kLHip] || !p.valid[kRShoulder] ||
            !p.valid[kLShoulder])
          continue;
        crossed += (p.joints[kLHip] - p.joints[kRHip]).dot(p.joints[kLShoulder] - p.joints[kRShoulder]) < 0;
      }
      r.crossed_all += crossed;
      if (f.person_id == 4) {
        r.crossed = crossed;
        r.mpjpe = ComputePoseErrors(FittedPoses(f), bed.gt.joints3d[4]).mpjpe_mm;
      }
    }
    return r;
  };
  const Result off = fit(0.0), on = fit(FitOptions().hip_side_weight);
  // Measured (Dec 25 2026): person 4 off 155.3 mm with 35 frames crossed, on 148.3 mm
  // with 0; everyone 37 -> 1.
  EXPECT_GT(FitOptions().hip_side_weight, 0);
  EXPECT_GE(off.crossed, 20);
  EXPECT_LE(on.crossed, 1);
  EXPECT_LT(on.crossed_all, 0.2 * off.crossed_all);
  EXPECT_LT(on.mpjpe, off.mpjpe) << on.mpjpe << " vs " << off.mpjpe;
  std::printf("seminar-room seed 2 person 4: hip side off %.1f mm (%d frames crossed), on %.1f mm (%d); "
              "everyone %d -> %d frames crossed\n",
              off.mpjpe, off.crossed, on.mpjpe, on.crossed, off.crossed_all, on.crossed_all);
}

// Legs one camera sees (FitOptions::leg_floor_margin_m, docs/fitting.md "Legs one
// camera sees"): the synth occluded-crate preset, seed 2, 300 frames (ground-truth
// association). The crate hides the legs from camera b for long stretches, and each
// pass of the bidirectional fit swings a leg out along camera a's rays, nearly
// straight, with the foot 0.2-0.5 m off the floor; the synthetic feet never rise more
// than 0.07 m. Where the passes meet, each such leg takes the pass whose ankle is
// nearer the person's floor.
TEST(FitLegFloor, TheCratesOneCameraLegsTakeThePassWhoseFootIsNearerTheFloor) {
  test::TempDir dir;
  const SynthFitBed bed = MakeSynthFitBed("occluded-crate", 2, dir.path(), 300);
  ASSERT_EQ(bed.obs.people.size(), 1u);
  struct Result {
    double mpjpe = 0;
    int far = 0;   // ankles more than 0.3 m from the truth
    int high = 0;  // ankles more than 0.15 m above the truth
  };
  auto fit = [&](double margin) {
    FitOptions opt = FitOptions::FromSettings(bed.project.settings);
    opt.leg_floor_margin_m = margin;
    const std::vector<PersonFit> fits = FitPeople(bed.project.rig, bed.obs.people, opt, 2);
    Result r;
    const PersonFit& f = fits.at(0);
    const auto& truth = bed.gt.joints3d.at(f.person_id);
    for (size_t n = 0; n < f.frames.size() && n < truth.size(); ++n) {
      const FitFrame& fr = f.frames[n];
      if (fr.status == FitStatus::kMissing) continue;
      for (int a : {kRAnkle, kLAnkle}) {
        if (!fr.pose.valid[a] || !truth[n].valid[a]) continue;
        r.far += (fr.pose.joints[a] - truth[n].joints[a]).norm() > 0.3;
        r.high += fr.pose.joints[a].z() - truth[n].joints[a].z() > 0.15;
      }
    }
    r.mpjpe = ComputePoseErrors(FittedPoses(f), truth).mpjpe_mm;
    return r;
  };
  const Result off = fit(0.0), on = fit(FitOptions().leg_floor_margin_m);
  // Measured (Dec 25 2026): off 76.7 mm, 96 ankles > 0.3 m off, 54 > 0.15 m too high;
  // on 62.8 mm, 15 and 2.
  EXPECT_GT(FitOptions().leg_floor_margin_m, 0);
  EXPECT_GE(off.high, 30);
  EXPECT_LE(on.high, 0.2 * off.high);
  EXPECT_LE(on.far, 0.3 * off.far);
  EXPECT_LT(on.mpjpe, 0.9 * off.mpjpe) << on.mpjpe << " vs " << off.mpjpe;
  std::printf("occluded-crate seed 2, 300 frames: leg floor choice off %.1f mm (%d ankles > 0.3 m off, %d > 0.15 m "
              "high), on %.1f mm (%d, %d)\n",
              off.mpjpe, off.far, off.high, on.mpjpe, on.far, on.high);
}

}  // namespace
}  // namespace panopose
