// joint_fix edits: the override itself, and the fit's input from the tracker's
// association (ObservationsFromTracks) using the fixed position at confidence 1, and
// "delete joint" edits (joint_fix with missing) removing the joint from it.
#include "engine/session/joint_fixes.h"

#include <gtest/gtest.h>

#include "engine/camera/rig.h"
#include "engine/core/error.h"
#include "engine/fit/fit_inputs.h"

namespace panopose {
namespace {

Pose2D SomePose() {
  Pose2D p;
  for (int j = 0; j < kNumJoints; ++j) p.joints[j] = {Eigen::Vector2d(100 + j, 50 + 2 * j), 0.4};
  return p;
}

// Track 5, seen by both cameras of the stereo rig in `nf` frames, each view's segment
// carrying `pose`: the tracker's association that ObservationsFromTracks reads.
struct OneTrack {
  Rig rig;
  ProjectSegments segs;
  TrackResult tracks;
};
OneTrack OneTrackedPerson(int nf, const Pose2D& pose) {
  OneTrack o;
  o.rig = MakeStereo360Rig(Stereo360RigOptions{});
  o.segs.cameras = {o.rig.cameras[0].name, o.rig.cameras[1].name};
  o.tracks.frames.resize(nf);
  for (int c = 0; c < 2; ++c) {
    o.segs.detections[c].camera = o.segs.cameras[c];
    o.segs.detections[c].frames.resize(nf);
    for (int f = 0; f < nf; ++f) {
      Segment s;
      s.pose = pose;
      o.segs.detections[c].frames[f].segments.push_back(s);
      o.tracks.frames[f].segment_person[c] = {5};
    }
  }
  for (int f = 0; f < nf; ++f) {
    TrackedPerson tp;
    tp.id = 5;
    tp.segment = {0, 0};
    o.tracks.frames[f].people.push_back(tp);
  }
  return o;
}

TEST(JointFixes, OverrideMatchingJointWithConfidenceOne) {
  std::vector<Edit> edits;
  edits.push_back(MakeJointFix(3, "cam_a", 7, kNeck, 210.5, 60.25));
  edits.push_back(MakeJointFix(3, "cam_b", 7, kNeck, 1, 1));  // other camera
  edits.push_back(MakeJointFix(4, "cam_a", 7, kNeck, 2, 2));  // other person
  edits.push_back(MakeJointFix(3, "cam_a", 8, kNeck, 3, 3));  // other frame
  Edit seed;
  seed.kind = EditKind::kSeed;
  seed.person = 3, seed.camera = "cam_a", seed.frame = 7, seed.segment = 0;
  edits.push_back(seed);
  Pose2D p = SomePose();
  EXPECT_EQ(ApplyJointFixes(edits, 3, "cam_a", 7, &p), 1);
  EXPECT_EQ(p.joints[kNeck].px, Eigen::Vector2d(210.5, 60.25));
  EXPECT_EQ(p.joints[kNeck].confidence, 1.0);
  EXPECT_EQ(p.joints[kNose].px, SomePose().joints[kNose].px);  // untouched
  EXPECT_EQ(p.joints[kNose].confidence, 0.4);
  EXPECT_TRUE(HasJointFix(edits, 3, "cam_a", 7));
  EXPECT_FALSE(HasJointFix(edits, 3, "cam_a", 9));
  EXPECT_EQ(JointFixEdits(edits).size(), 4u);

  // A later fix of the same joint wins; a missing joint becomes present.
  edits.push_back(MakeJointFix(3, "cam_a", 7, kNeck, 220, 61));
  Pose2D empty;
  EXPECT_EQ(ApplyJointFixes(edits, 3, "cam_a", 7, &empty), 2);
  EXPECT_EQ(empty.joints[kNeck].px, Eigen::Vector2d(220, 61));
  EXPECT_EQ(empty.NumPresent(), 1);
}

TEST(JointFixes, MakeJointFixWrapsAtTheSeam) {
  EXPECT_DOUBLE_EQ(MakeJointFix(0, "c", 0, 1, 1030.0, 5, 1000).position.x(), 30.0);
  EXPECT_DOUBLE_EQ(MakeJointFix(0, "c", 0, 1, -10.0, 5, 1000).position.x(), 990.0);
  EXPECT_DOUBLE_EQ(MakeJointFix(0, "c", 0, 1, -10.0, 5).position.x(), -10.0);  // no width: as given
  const Edit e = MakeJointFix(2, "c", 4, kRWrist, 12, 34, 100);
  EXPECT_EQ(e.kind, EditKind::kJointFix);
  EXPECT_EQ(e.person, 2);
  EXPECT_EQ(e.frame, 4);
  EXPECT_EQ(e.joint, kRWrist);
  // Round trip through the project's JSON.
  const Json j = EditToJson(e);
  EXPECT_EQ(EditFromJson(JsonCursor(j, "edit")), e);
}

TEST(JointFixes, ObservationsFromTracksUseTheFixedJoint) {
  const OneTrack one = OneTrackedPerson(3, SomePose());
  const Rig& rig = one.rig;
  ProjectSegments segs = one.segs;
  const TrackResult& tracks = one.tracks;
  std::vector<Edit> edits = {
      MakeJointFix(5, segs.cameras[1], 1, kLAnkle, 321, 123),
      MakeJointFix(8, segs.cameras[0], 2, kNose, 10, 20)};  // an untracked id

  const LoadedObservations plain = ObservationsFromTracks(rig, segs, tracks);
  ASSERT_EQ(plain.people.size(), 1u);
  EXPECT_EQ(plain.people[0].frames[1][1]->joints[kLAnkle].confidence, 0.4);

  const LoadedObservations fixed = ObservationsFromTracks(rig, segs, tracks, &edits);
  ASSERT_EQ(fixed.people.size(), 2u);
  const PersonObservations& p5 = fixed.people[0];
  EXPECT_EQ(p5.person_id, 5);
  const Keypoint2D& k = p5.frames[1][1]->joints[kLAnkle];
  EXPECT_EQ(k.px, Eigen::Vector2d(321, 123));
  EXPECT_EQ(k.confidence, 1.0);
  // Everything else as the tracker's association gave it.
  EXPECT_EQ(p5.frames[1][0]->joints[kLAnkle].confidence, 0.4);
  EXPECT_EQ(p5.frames[0][1]->joints[kLAnkle].confidence, 0.4);
  EXPECT_EQ(p5.frames[1][1]->joints[kNose].confidence, 0.4);
  // A fix for a person the tracker has no skeleton for adds that observation alone.
  EXPECT_EQ(fixed.people[1].person_id, 8);
  ASSERT_TRUE(fixed.people[1].frames[2][0]);
  EXPECT_EQ(fixed.people[1].frames[2][0]->NumPresent(), 1);
  EXPECT_FALSE(fixed.people[1].frames[1][0]);
}

TEST(JointDelete, RemovesTheJointAndALaterMoveOverridesIt) {
  std::vector<Edit> edits = {MakeJointDelete(3, "cam_a", 7, kRWrist)};
  Pose2D p = SomePose();
  EXPECT_EQ(ApplyJointFixes(edits, 3, "cam_a", 7, &p), 1);
  EXPECT_FALSE(p.joints[kRWrist].present());
  EXPECT_EQ(p.NumPresent(), kNumJoints - 1);
  Pose2D other = SomePose();
  EXPECT_EQ(ApplyJointFixes(edits, 3, "cam_b", 7, &other), 0);
  EXPECT_TRUE(other.joints[kRWrist].present());
  std::array<bool, kNumJoints> moved{}, deleted{};
  JointFixState(edits, 3, "cam_a", 7, &moved, &deleted);
  EXPECT_TRUE(deleted[kRWrist]);
  EXPECT_FALSE(moved[kRWrist]);
  // Dragged afterwards: moved again, at confidence 1.
  edits.push_back(MakeJointFix(3, "cam_a", 7, kRWrist, 40, 41));
  p = SomePose();
  ApplyJointFixes(edits, 3, "cam_a", 7, &p);
  EXPECT_EQ(p.joints[kRWrist].px, Eigen::Vector2d(40, 41));
  EXPECT_EQ(p.joints[kRWrist].confidence, 1.0);
  JointFixState(edits, 3, "cam_a", 7, &moved, &deleted);
  EXPECT_TRUE(moved[kRWrist]);
  EXPECT_FALSE(deleted[kRWrist]);
  // And deleted again.
  edits.push_back(MakeJointDelete(3, "cam_a", 7, kRWrist));
  p = SomePose();
  ApplyJointFixes(edits, 3, "cam_a", 7, &p);
  EXPECT_FALSE(p.joints[kRWrist].present());
}

TEST(JointDelete, JsonRoundTripAndOldFilesStillLoad) {
  const Edit del = MakeJointDelete(2, "cam_b", 4, kLKnee);
  const Json j = EditToJson(del);
  EXPECT_TRUE(j.at("missing").get<bool>());
  EXPECT_FALSE(j.contains("position")) << "a deleted joint has no position";
  const Edit back = EditFromJson(JsonCursor(j, "edit"));
  EXPECT_EQ(back, del);
  EXPECT_TRUE(back.missing);
  EXPECT_FALSE(back == MakeJointFix(2, "cam_b", 4, kLKnee, 0, 0)) << "a delete is not a move to (0, 0)";
  // A joint_fix as files before the delete edit wrote it: no "missing" member.
  const Json old = Json::parse(R"({"kind": "joint_fix", "frame": 4, "camera": "cam_b", "person": 2,
                                   "joint": 9, "position": [12.5, 30]})");
  const Edit moved = EditFromJson(JsonCursor(old, "edit"));
  EXPECT_FALSE(moved.missing);
  EXPECT_EQ(moved.position, Eigen::Vector2d(12.5, 30));
  EXPECT_FALSE(EditToJson(moved).contains("missing")) << "written as before";
  // A moved joint still needs its position.
  const Json no_pos = Json::parse(R"({"kind": "joint_fix", "frame": 4, "camera": "cam_b", "person": 2, "joint": 9})");
  EXPECT_THROW(EditFromJson(JsonCursor(no_pos, "edit")), Error);
}

TEST(JointDelete, TheFitInputLosesThatJointOnly) {
  const OneTrack one = OneTrackedPerson(3, SomePose());
  const Rig& rig = one.rig;
  ProjectSegments segs = one.segs;
  const TrackResult& tracks = one.tracks;
  const std::vector<Edit> edits = {MakeJointDelete(5, segs.cameras[0], 1, kLElbow),
                                   MakeJointDelete(5, segs.cameras[1], 2, kNose)};
  const LoadedObservations obs = ObservationsFromTracks(rig, segs, tracks, &edits);
  ASSERT_EQ(obs.people.size(), 1u);
  const PersonObservations& p5 = obs.people[0];
  ASSERT_TRUE(p5.frames[1][0]);
  EXPECT_FALSE(p5.frames[1][0]->joints[kLElbow].present()) << "deleted: no observation for the fit";
  EXPECT_EQ(p5.frames[1][0]->NumPresent(), kNumJoints - 1);
  EXPECT_FALSE(p5.frames[2][1]->joints[kNose].present());
  // Everywhere else the tracker's skeleton as it was.
  EXPECT_EQ(p5.frames[1][1]->joints[kLElbow].confidence, 0.4);
  EXPECT_EQ(p5.frames[0][0]->joints[kLElbow].confidence, 0.4);
  EXPECT_EQ(p5.frames[2][0]->joints[kNose].confidence, 0.4);
  EXPECT_EQ(p5.frames[1][0]->joints[kNose].confidence, 0.4);
}

}  // namespace
}  // namespace panopose

namespace panopose {
namespace {

Pose2D PoseAt(double x, double y, bool neck = true) {
  Pose2D p;
  for (int j = 0; j < kNumJoints; ++j) p.joints[j] = {Eigen::Vector2d(x + (j % 3) - 1, y + 3 * j), 0.6};
  if (!neck) p.joints[kNeck] = {};
  return p;
}

TEST(PoseAttach, ReferencePointIsTheNeckOrTheWrappedMeanOfTheJoints) {
  EXPECT_EQ(*PoseReferencePoint(PoseAt(100, 50)), PoseAt(100, 50).joints[kNeck].px);
  EXPECT_FALSE(PoseReferencePoint(Pose2D{}));
  // No neck, joints on both sides of the seam of a 400 px image: the mean is on the seam.
  Pose2D p;
  p.joints[kLHip] = {Eigen::Vector2d(398, 100), 0.5};
  p.joints[kRHip] = {Eigen::Vector2d(4, 110), 0.5};
  const auto r = PoseReferencePoint(p, 400);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->x(), 1.0, 1e-9);
  EXPECT_NEAR(r->y(), 105.0, 1e-9);
  EXPECT_NEAR(PoseReferencePoint(p)->x(), 201.0, 1e-9);  // without the width: a plain mean
}

TEST(PoseAttach, NearestSkeletonWithinToleranceLaterEditsWin) {
  const std::vector<Pose2D> poses = {PoseAt(100, 50), PoseAt(300, 60), PoseAt(2, 40, false)};
  const Edit a = *MakePoseAttach(7, "cam_b", 4, poses[1], 400);
  EXPECT_EQ(a.kind, EditKind::kPoseAttach);
  EXPECT_EQ(PoseAttachments({a}, "cam_b", 4, poses, 400), (std::vector<int>{-1, 7, -1}));
  // Another camera or frame: nothing.
  EXPECT_EQ(PoseAttachments({a}, "cam_a", 4, poses, 400), (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(PoseAttachments({a}, "cam_b", 5, poses, 400), (std::vector<int>{-1, -1, -1}));
  // The skeleton moved a little (re-detected): still found; too far: gone.
  std::vector<Pose2D> moved = poses;
  moved[1] = PoseAt(310, 60);
  EXPECT_EQ(PoseAttachments({a}, "cam_b", 4, moved, 400)[1], 7);
  moved[1] = PoseAt(340, 60);
  EXPECT_EQ(PoseAttachments({a}, "cam_b", 4, moved, 400)[1], -1);
  // Across the seam (reference point wrapped).
  Edit seam = *MakePoseAttach(3, "cam_b", 4, poses[2], 400);
  seam.position.x() = 398;  // 4 px away the short way round
  EXPECT_EQ(PoseAttachments({seam}, "cam_b", 4, poses, 400)[2], 3);
  // The same skeleton given to someone else later: the later edit wins; the same
  // person given a second skeleton leaves the first.
  const Edit b = *MakePoseAttach(9, "cam_b", 4, poses[1], 400);
  EXPECT_EQ(PoseAttachments({a, b}, "cam_b", 4, poses, 400), (std::vector<int>{-1, 9, -1}));
  const Edit c = *MakePoseAttach(7, "cam_b", 4, poses[0], 400);
  EXPECT_EQ(PoseAttachments({a, c}, "cam_b", 4, poses, 400), (std::vector<int>{7, -1, -1}));
  EXPECT_FALSE(MakePoseAttach(7, "cam_b", 4, Pose2D{}, 400));
}

TEST(PoseAttach, JsonRoundTripAndErrors) {
  const Edit a = *MakePoseAttach(2, "cam_a", 11, PoseAt(120.5, 40), 0);
  const Json j = EditToJson(a);
  EXPECT_EQ(j["kind"], "pose_attach");
  EXPECT_EQ(EditFromJson(JsonCursor(j, "p.json", "/edits/0")), a);
  Json bad = j;
  bad.erase("position");
  try {
    EditFromJson(JsonCursor(bad, "p.json", "/edits/0"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: /edits/0: missing required member \"position\""), std::string::npos) << e.what();
  }
  bad = j;
  bad.erase("camera");
  EXPECT_THROW(EditFromJson(JsonCursor(bad, "p.json", "/edits/0")), Error);
}

// The fit's input: the attached skeleton is the person's in that view (replacing the
// one of their segment), and their joint fixes apply on top of it.
TEST(PoseAttach, ObservationsFromTracksTakeTheAttachedSkeleton) {
  OneTrack one = OneTrackedPerson(3, PoseAt(100, 50));
  const Rig& rig = one.rig;
  const int width = rig.cameras[0].model->width();
  ProjectSegments& segs = one.segs;
  const TrackResult& tracks = one.tracks;
  for (int c = 0; c < 2; ++c)
    for (auto& frame : segs.detections[c].frames) frame.poses = {PoseAt(width - 1.0, 70, false), PoseAt(500, 80)};
  const auto& unassigned = segs.detections[1].frames[1].poses;
  const std::vector<Edit> edits = {*MakePoseAttach(5, segs.cameras[1], 1, unassigned[0], width),
                                   MakeJointFix(5, segs.cameras[1], 1, kNose, 3, 60, width),
                                   *MakePoseAttach(6, segs.cameras[1], 2, segs.detections[1].frames[2].poses[1], width)};
  const LoadedObservations obs = ObservationsFromTracks(rig, segs, tracks, &edits);
  ASSERT_EQ(obs.people.size(), 2u);
  const PersonObservations& p5 = obs.people[0];
  ASSERT_TRUE(p5.frames[1][1]);
  EXPECT_EQ(p5.frames[1][1]->joints[kLHip].px, unassigned[0].joints[kLHip].px) << "the attached skeleton";
  EXPECT_FALSE(p5.frames[1][1]->joints[kNeck].present());
  EXPECT_EQ(p5.frames[1][1]->joints[kNose].px, Eigen::Vector2d(3, 60)) << "the joint fix on top of it";
  EXPECT_EQ(p5.frames[1][0]->joints[kNeck].px, PoseAt(100, 50).joints[kNeck].px) << "other views: the segment's";
  EXPECT_EQ(p5.frames[0][1]->joints[kNeck].px, PoseAt(100, 50).joints[kNeck].px);
  // A person the tracker has nowhere gets that one view.
  EXPECT_EQ(obs.people[1].person_id, 6);
  ASSERT_TRUE(obs.people[1].frames[2][1]);
  EXPECT_EQ(obs.people[1].frames[2][1]->NumPresent(), kNumJoints);
  EXPECT_FALSE(obs.people[1].frames[2][0]);
  EXPECT_FALSE(obs.people[1].frames[1][1]);
}

}  // namespace
}  // namespace panopose
