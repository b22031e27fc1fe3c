#include "engine/session/project.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/fit/skeleton_fitter.h"
#include "engine/track/track_project.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const char* kRigInline = R"({"cameras": [
  {"name": "cam_a", "model": "equirect", "width": 1920, "height": 960,
   "position": [-1.8, 0, 1.4], "yaw_pitch_roll_deg": [90, 0, 0]},
  {"name": "cam_b", "model": "equirect", "width": 1920, "height": 960,
   "position": [1.8, 0, 1.4], "yaw_pitch_roll_deg": [90, 0, 0]}]})";

std::string ProjectText(const std::string& extra = "") {
  return std::string(R"({"schema": "panopose.project", "version": 1, "name": "studio",
    "rig": )") + kRigInline + R"(,
    "fps": 29.97, "frame_count": 300,
    "videos": [{"camera": "cam_a", "path": "videos/a.mp4", "time_offset_frames": 12},
               {"camera": "cam_b", "path": "videos/b.mp4", "time_offset_frames": -3}],
    "detections": [{"camera": "cam_a", "format": "openpose_json", "path": "det/a"}],
    "ground_truth": "gt",
    "settings": {"fit": {"s": 0.5}, "track": {"phi_a": 2.5}},
    "edits": [{"kind": "seed", "frame": 4, "camera": "cam_a", "segment": 1, "person": 0},
              {"kind": "swap", "frame": 40, "person": 0, "other_person": 2},
              {"kind": "occluded", "frame": 50, "frame_end": 60, "person": 1},
              {"kind": "joint_fix", "frame": 7, "camera": "cam_b", "person": 0, "joint": 4,
               "position": [100.25, 200.5]}],
    "results": {"tracks": "out/tracks.json", "skeletons": "out/skel.json"})" +
         extra + "}";
}

std::string LoadError(const fs::path& f) {
  try {
    LoadProject(f);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Project, LoadsEverything) {
  test::TempDir tmp;
  test::WriteText(tmp / "p.panopose.json", ProjectText());
  const Project p = LoadProject(tmp / "p.panopose.json");
  EXPECT_EQ(p.name, "studio");
  EXPECT_EQ(p.rig.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(p.fps, 29.97);
  ASSERT_EQ(p.videos.size(), 2u);
  EXPECT_EQ(p.videos[0].time_offset_frames, 12);
  EXPECT_EQ(p.videos[1].time_offset_frames, -3);
  EXPECT_EQ(p.Resolve(p.videos[0].path), (tmp.path() / "videos/a.mp4").lexically_normal());
  EXPECT_EQ(p.settings.fit.s, 0.5);
  EXPECT_EQ(p.settings.track.phi_a, 2.5);
  EXPECT_EQ(p.settings.track.phi_p, 2.0);  // default kept
  ASSERT_EQ(p.edits.size(), 4u);
  EXPECT_EQ(p.edits[3].kind, EditKind::kJointFix);
  EXPECT_EQ(p.edits[3].position, Eigen::Vector2d(100.25, 200.5));
  EXPECT_EQ(EarliestAffectedFrame(p.edits), 4);
}

TEST(Project, SaveLoadRoundTripsExactly) {
  test::TempDir tmp;
  test::WriteText(tmp / "p.panopose.json", ProjectText());
  Project p = LoadProject(tmp / "p.panopose.json");
  SaveProject(&p, tmp / "q.panopose.json");
  const std::string first = ReadFileToString(tmp / "q.panopose.json");
  Project q = LoadProject(tmp / "q.panopose.json");
  EXPECT_EQ(ProjectToJson(q), ProjectToJson(p));
  SaveProject(&q, tmp / "q.panopose.json");
  EXPECT_EQ(ReadFileToString(tmp / "q.panopose.json"), first);
  EXPECT_EQ(ReadFileToString(BackupPath(tmp / "q.panopose.json")), first);
}

TEST(Project, SaveAsElsewhereKeepsRelativePathsPointingAtTheSameFiles) {
  test::TempDir tmp;
  fs::create_directories(tmp / "sub/deeper");
  test::WriteText(tmp / "p.panopose.json", ProjectText());
  Project p = LoadProject(tmp / "p.panopose.json");
  const fs::path video_before = p.Resolve(p.videos[0].path);
  SaveProject(&p, tmp / "sub/deeper/moved.panopose.json");
  EXPECT_EQ(p.videos[0].path, fs::path("../../videos/a.mp4"));
  const Project moved = LoadProject(tmp / "sub/deeper/moved.panopose.json");
  EXPECT_EQ(moved.Resolve(moved.videos[0].path), video_before);
  EXPECT_EQ(moved.Resolve(moved.ground_truth), (tmp.path() / "gt").lexically_normal());
}

TEST(Project, ExternalRigFile) {
  test::TempDir tmp;
  test::WriteText(tmp / "rig.json", kRigInline);
  std::string text = ProjectText();
  const auto pos = text.find("\"rig\": ");
  const auto end = text.find("]}]}", pos) + 4;
  text.replace(pos, end - pos, "\"rig\": \"rig.json\"");
  test::WriteText(tmp / "p.panopose.json", text);
  Project p = LoadProject(tmp / "p.panopose.json");
  EXPECT_EQ(p.rig_file, fs::path("rig.json"));
  EXPECT_EQ(p.rig.cameras.size(), 2u);
  SaveProject(&p, tmp / "p.panopose.json");
  EXPECT_TRUE(ProjectToJson(LoadProject(tmp / "p.panopose.json"))["rig"].is_string());
  fs::remove(tmp / "rig.json");
  EXPECT_THAT(LoadError(tmp / "p.panopose.json"), HasSubstr("/rig: rig file"));
}

TEST(Project, ClearErrors) {
  test::TempDir tmp;
  const fs::path f = tmp / "p.panopose.json";
  // Newer schema.
  std::string t = ProjectText();
  t.replace(t.find("\"version\": 1"), 12, "\"version\": 7");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("p.panopose.json: /version: written by a newer panopose"));
  // Truncated file.
  test::WriteText(f, ProjectText().substr(0, 400));
  const std::string trunc = LoadError(f);
  EXPECT_THAT(trunc, HasSubstr("p.panopose.json: line"));
  EXPECT_THAT(trunc, HasSubstr("invalid JSON"));
  // Wrong types.
  test::WriteText(f, ProjectText(R"(, "fps2": 1)"));
  EXPECT_THAT(LoadError(f), HasSubstr("unknown member \"fps2\""));
  t = ProjectText();
  t.replace(t.find("\"time_offset_frames\": 12"), 24, "\"time_offset_frames\": \"12\"");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("/videos/0/time_offset_frames: expected an integer, got string"));
  t = ProjectText();
  t.replace(t.find("\"s\": 0.5"), 8, "\"s\": \"x\"");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("/settings/fit/s: expected a number"));
  t = ProjectText();
  t.replace(t.find("\"camera\": \"cam_b\", \"path\""), 17, "\"camera\": \"cam_z\"");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("/videos/1/camera: no camera named \"cam_z\""));
  t = ProjectText();
  t.replace(t.find("\"kind\": \"swap\""), 14, "\"kind\": \"flip\"");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("/edits/1/kind: unknown edit kind \"flip\""));
  t = ProjectText();
  t.replace(t.find("\"frame_end\": 60"), 15, "\"frame_end\": 10");
  test::WriteText(f, t);
  EXPECT_THAT(LoadError(f), HasSubstr("/edits/2/frame_end: frame_end must not be before frame"));
  test::WriteText(f, R"({"schema": "something.else", "version": 1})");
  EXPECT_THAT(LoadError(f), HasSubstr("/schema: not a panopose project"));
  EXPECT_THAT(LoadError(tmp / "absent.json"), HasSubstr("absent.json: cannot open"));
}

TEST(Settings, PaperDefaults) {
  const Settings s;
  EXPECT_EQ(s.appearance.hist_bins, 20);
  EXPECT_EQ(s.appearance.bands, 4);
  EXPECT_EQ(s.appearance.phi_glo, 2);
  EXPECT_EQ(s.appearance.phi_reg, 1);
  EXPECT_EQ(s.appearance.phi_loc, 3);
  EXPECT_EQ(s.appearance.lambda_hue_deg, 10);
  EXPECT_EQ(s.appearance.zeta_sat, 50);
  EXPECT_EQ(s.match.phi_scale, 1);
  EXPECT_EQ(s.track.phi_p, 2);
  EXPECT_EQ(s.track.phi_o, 2);
  EXPECT_EQ(s.track.phi_d, 1);
  EXPECT_EQ(s.track.phi_a, 2);
  EXPECT_EQ(s.track.reject_threshold, 0.6);
  EXPECT_EQ(s.track.jump_min_frames, 15);
  EXPECT_EQ(s.skeleton.trim_fraction, 0.1);
  EXPECT_EQ(s.fit.s, 2);
  // Round trip through JSON.
  const Json j = SettingsToJson(s);
  EXPECT_EQ(SettingsToJson(SettingsFromJson(JsonCursor(j, "mem"))), j);
}

// The error SettingsFromJson gives for `text` read as p.json's /settings.
std::string SettingsError(const char* text) {
  const Json j = Json::parse(text);
  try {
    SettingsFromJson(JsonCursor(j, "p.json", "/settings"));
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Settings, ValidationNamesTheSetting) {
  EXPECT_THAT(SettingsError(R"({"skeleton": {"trim_fraction": 0.7}})"),
              HasSubstr("p.json: /settings/skeleton/trim_fraction: must be in [0, 0.5)"));
  const Json k = Json::parse(R"({"fit": {"sigma": 1}})");
  EXPECT_THROW(SettingsFromJson(JsonCursor(k, "p.json")), Error);
  EXPECT_THAT(SettingsError(R"({"fit": {"smoother_window": -2}})"),
              HasSubstr("p.json: /settings/fit/smoother_window: must be 0 (off) or a frame count"));
  EXPECT_THAT(SettingsError(R"({"match": {"phi_height": -1}})"),
              HasSubstr("p.json: /settings/match/phi_height: must be non-negative"));
  EXPECT_THAT(SettingsError(R"({"match": {"phi_extent": -1}})"),
              HasSubstr("p.json: /settings/match/phi_extent: must be non-negative"));
  EXPECT_THAT(SettingsError(R"({"match": {"extent_min_m": 0}})"),
              HasSubstr("p.json: /settings/match/extent_min_m: must be positive"));
  EXPECT_THAT(SettingsError(R"({"match": {"extent_max_m": 0.4}})"),
              HasSubstr("p.json: /settings/match/extent_max_m: extent_max_m must be greater than extent_min_m"));
}

// The visible-extent term is a project setting (people sitting, children, a camera
// at another height may need other bounds), and it reaches the tracker's options.
TEST(Settings, VisibleExtentReachesTheTracker) {
  EXPECT_EQ(Settings{}.match.phi_extent, 3.0);
  const Json j = Json::parse(R"({"match": {"phi_extent": 0, "extent_min_m": 0.3, "extent_max_m": 2.0}})");
  Project p;
  p.settings = SettingsFromJson(JsonCursor(j, "p.json", "/settings"));
  const TrackerOptions o = TrackerOptionsFromProject(p);
  EXPECT_EQ(o.match.phi_extent, 0.0);
  EXPECT_EQ(o.match.extent_min_m, 0.3);
  EXPECT_EQ(o.match.extent_max_m, 2.0);
  // Written back as read.
  const Json back = SettingsToJson(p.settings);
  EXPECT_EQ(back["match"]["extent_min_m"], 0.3);
}

// The height agreement's weight is a project setting (it was only a tracker variant
// before): 0 turns it off, and it reaches the tracker's options.
TEST(Settings, HeightAgreementWeightReachesTheTracker) {
  EXPECT_EQ(Settings{}.match.phi_height, 3.0);
  const Json j = Json::parse(R"({"match": {"phi_height": 0}})");
  Project p;
  p.settings = SettingsFromJson(JsonCursor(j, "p.json", "/settings"));
  EXPECT_EQ(p.settings.match.phi_height, 0.0);
  EXPECT_EQ(TrackerOptionsFromProject(p).match.phi_height, 0.0);
}

// The smoother's window is a project setting: default on, 0 turns it off, and it
// reaches the fit's options.
TEST(Settings, SmootherWindowReachesTheFitOptions) {
  EXPECT_EQ(FitOptions::FromSettings(Settings{}).smoother_window, 40);
  const Json j = Json::parse(R"({"fit": {"smoother_window": 0}})");
  const Settings s = SettingsFromJson(JsonCursor(j, "p.json"));
  EXPECT_EQ(s.fit.smoother_window, 0);
  EXPECT_EQ(FitOptions::FromSettings(s).smoother_window, 0);
  EXPECT_EQ(SettingsFromJson(JsonCursor(Json::parse(R"({"fit": {"smoother_window": 20}})"), "p.json")).fit.smoother_window,
            20);
}

}  // namespace
}  // namespace panopose
