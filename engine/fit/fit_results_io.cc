#include "engine/fit/fit_results_io.h"

#include <cmath>
#include <limits>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace panopose {
namespace {

constexpr const char* kSchema = "panopose.skeletons";
constexpr int kVersion = 1;

Json PoseToJson(const Pose3D& p) {
  Json a = Json::array();
  for (int j = 0; j < kNumJoints; ++j)
    a.push_back(p.valid[j] ? Json::array({p.joints[j].x(), p.joints[j].y(), p.joints[j].z()}) : Json());
  return a;
}

Pose3D PoseFromJson(const JsonCursor& c) {
  c.RequireArray();
  if (c.Size() != kNumJoints) c.Fail("expected " + std::to_string(kNumJoints) + " joints");
  Pose3D p;
  for (int j = 0; j < kNumJoints; ++j) {
    const JsonCursor e = c.At(j);
    if (e.raw().is_null()) continue;
    const auto v = e.AsFixed<3>();
    p.joints[j] = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!p.joints[j].allFinite()) e.Fail("not finite");
    p.valid[j] = true;
  }
  return p;
}

}  // namespace

Json FitResultsToJson(const FitResults& r) {
  Json j;
  j["schema"] = kSchema;
  j["version"] = kVersion;
  j["fps"] = r.fps;
  if (!r.settings.is_null()) j["settings"] = r.settings;
  Json names = Json::array();
  for (int k = 0; k < kNumJoints; ++k) names.push_back(JointName(k));
  j["joint_names"] = names;
  Json people = Json::array();
  for (const PersonFit& p : r.people) {
    Json pj;
    pj["id"] = p.person_id;
    Json bones = Json::array();
    for (int b = 0; b < kNumBones; ++b) {
      const BoneLengthStats& s = p.bones.bones[b];
      bones.push_back({{"parent", JointName(kBones[b].parent)}, {"child", JointName(kBones[b].child)},
                       {"length_m", s.length_m}, {"std_m", s.std_m}, {"iqr_m", s.iqr_m},
                       {"count", s.count}, {"estimated", s.estimated},
                       {"trimmed_mean_m", s.trimmed_mean_m}, {"refined", s.refined},
                       {"data_m", s.data_m}, {"data_se_m", s.data_se_m}, {"prior_weight", s.prior_weight},
                       {"face_bundle", s.data_override}, {"shoulder_span", s.shoulder_span}});
    }
    pj["bones"] = bones;
    pj["summary"] = {{"fitted", p.summary.fitted}, {"single_view", p.summary.single_view},
                     {"coasting", p.summary.coasting}, {"missing", p.summary.missing},
                     {"mean_iterations", p.summary.mean_iterations}, {"seconds", p.summary.seconds},
                     {"monocular", p.summary.monocular}, {"height_scale", p.summary.height_scale},
                     {"floor_height_m", std::isfinite(p.summary.floor_height_m) ? Json(p.summary.floor_height_m)
                                                                                 : Json()}};
    Json frames = Json::array();
    for (size_t f = 0; f < p.frames.size(); ++f) {
      const FitFrame& ff = p.frames[f];
      Json fj;
      fj["status"] = ToString(ff.status);
      fj["joints"] = PoseToJson(ff.pose);
      Json res = Json::array();
      for (double v : ff.residual_px) res.push_back(v >= 0 ? Json(v) : Json());
      fj["residual_px"] = res;
      fj["num_views"] = ff.num_views;
      fj["iterations"] = ff.iterations;
      fj["eq7"] = {{"cv", ff.terms.cv}, {"mv", ff.terms.mv}, {"ac", ff.terms.ac}, {"objective", ff.objective}};
      if (ff.swapped_groups) fj["swapped_groups"] = ff.swapped_groups;
      if (ff.branch_flips) fj["branch_flips"] = ff.branch_flips;
      if (ff.mirrored_groups) fj["mirrored_groups"] = ff.mirrored_groups;
      if (ff.restarted) fj["restarted"] = true;
      if (ff.turned) fj["turned"] = true;
      if (ff.backward) fj["backward"] = true;
      if (ff.floor_legs) fj["floor_legs"] = ff.floor_legs;
      if (ff.floor_rebase_m != 0) fj["floor_rebase_m"] = ff.floor_rebase_m;
      if (f < p.naive.size()) fj["naive"] = PoseToJson(p.naive[f]);
      frames.push_back(fj);
    }
    pj["frames"] = frames;
    people.push_back(pj);
  }
  j["people"] = people;
  return j;
}

FitResults FitResultsFromJson(const JsonCursor& root) {
  root.RequireObject();
  if (root.GetString("schema", "") != kSchema) root["schema"].Fail(std::string("expected \"") + kSchema + "\"");
  const int version = root["version"].AsInt();
  if (version > kVersion)
    root["version"].Fail("written by a newer panopose (version " + std::to_string(version) + ")");
  FitResults r;
  r.fps = root.GetDouble("fps", 30.0);
  if (root.Has("settings")) r.settings = root["settings"].raw();
  const JsonCursor people = root["people"];
  people.RequireArray();
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonCursor pj = people.At(i);
    PersonFit p;
    p.person_id = pj["id"].AsInt();
    const JsonCursor bones = pj["bones"];
    if (bones.Size() != kNumBones) bones.Fail("expected " + std::to_string(kNumBones) + " bones");
    for (int b = 0; b < kNumBones; ++b) {
      const JsonCursor bj = bones.At(b);
      BoneLengthStats& s = p.bones.bones[b];
      s.length_m = bj["length_m"].AsDouble();
      s.std_m = bj.GetDouble("std_m", 0);
      s.iqr_m = bj.GetDouble("iqr_m", 0);
      s.count = bj.GetInt("count", 0);
      s.estimated = bj.GetBool("estimated", true);
      s.trimmed_mean_m = bj.GetDouble("trimmed_mean_m", s.length_m);
      s.refined = bj.GetBool("refined", false);
      s.data_m = bj.GetDouble("data_m", 0);
      s.data_se_m = bj.GetDouble("data_se_m", 0);
      s.prior_weight = bj.GetDouble("prior_weight", 0);
      s.data_override = bj.GetBool("face_bundle", false);
      s.shoulder_span = bj.GetBool("shoulder_span", false);
    }
    if (pj.Has("summary")) {
      const JsonCursor sj = pj["summary"];
      p.summary.fitted = sj.GetInt("fitted", 0);
      p.summary.single_view = sj.GetInt("single_view", 0);
      p.summary.coasting = sj.GetInt("coasting", 0);
      p.summary.missing = sj.GetInt("missing", 0);
      p.summary.mean_iterations = sj.GetDouble("mean_iterations", 0);
      p.summary.seconds = sj.GetDouble("seconds", 0);
      p.summary.monocular = sj.GetBool("monocular", false);
      p.summary.height_scale = sj.GetDouble("height_scale", 1.0);
      p.summary.floor_height_m = sj.Has("floor_height_m") && !sj["floor_height_m"].raw().is_null()
                                     ? sj.GetDouble("floor_height_m", 0)
                                     : std::numeric_limits<double>::quiet_NaN();
    }
    const JsonCursor frames = pj["frames"];
    frames.RequireArray();
    bool has_naive = true;
    for (size_t f = 0; f < frames.Size(); ++f) {
      const JsonCursor fj = frames.At(f);
      FitFrame ff;
      try {
        ff.status = FitStatusFromString(fj["status"].AsString());
      } catch (const Error& e) {
        fj["status"].Fail(e.what());
      }
      ff.pose = PoseFromJson(fj["joints"]);
      ff.residual_px.fill(-1);
      if (fj.Has("residual_px")) {
        const JsonCursor res = fj["residual_px"];
        for (size_t k = 0; k < res.Size() && k < kNumJoints; ++k)
          if (!res.At(k).raw().is_null()) ff.residual_px[k] = res.At(k).AsDouble();
      }
      ff.num_views = fj.GetInt("num_views", 0);
      ff.iterations = fj.GetInt("iterations", 0);
      ff.swapped_groups = fj.GetInt("swapped_groups", 0);
      ff.branch_flips = fj.GetInt("branch_flips", 0);
      ff.mirrored_groups = fj.GetInt("mirrored_groups", 0);
      ff.restarted = fj.GetBool("restarted", false);
      ff.turned = fj.GetBool("turned", false);
      ff.backward = fj.GetBool("backward", false);
      ff.floor_legs = fj.GetInt("floor_legs", 0);
      ff.floor_rebase_m = fj.GetDouble("floor_rebase_m", 0);
      if (fj.Has("eq7")) {
        const JsonCursor e = fj["eq7"];
        ff.terms = {e.GetDouble("cv", 0), e.GetDouble("mv", 0), e.GetDouble("ac", 0)};
        ff.objective = e.GetDouble("objective", 0);
      }
      has_naive = has_naive && fj.Has("naive");
      if (has_naive) p.naive.push_back(PoseFromJson(fj["naive"]));
      p.frames.push_back(ff);
    }
    if (!has_naive) p.naive.clear();
    r.people.push_back(std::move(p));
  }
  return r;
}

void SaveFitResults(const FitResults& results, const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  WriteFileAtomic(file, FitResultsToJson(results).dump(1) + "\n");
}

FitResults LoadFitResults(const std::filesystem::path& file) {
  const Json j = ReadJsonFile(file);
  return FitResultsFromJson(JsonCursor(j, file.string()));
}

}  // namespace panopose
