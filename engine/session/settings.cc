#include "engine/session/settings.h"

namespace panopose {
namespace {

// One table per struct drives both directions, so a new setting cannot be saved
// but not loaded.
template <typename S>
struct Field {
  const char* name;
  double S::*d = nullptr;
  int S::*i = nullptr;
  std::string S::*s = nullptr;
};

template <typename S>
Json Write(const S& s, std::initializer_list<Field<S>> fields) {
  Json j = Json::object();
  for (const auto& f : fields) {
    if (f.d) j[f.name] = s.*(f.d);
    else if (f.i) j[f.name] = s.*(f.i);
    else j[f.name] = s.*(f.s);
  }
  return j;
}

template <typename S>
void Read(const JsonCursor& c, S* s, std::initializer_list<Field<S>> fields,
          std::initializer_list<const char*> extra = {}) {
  c.RequireObject();
  for (auto it = c.raw().begin(); it != c.raw().end(); ++it) {
    bool known = false;
    for (const auto& f : fields) known = known || it.key() == f.name;
    for (const char* e : extra) known = known || it.key() == e;
    if (!known) c[it.key()].Fail("unknown setting");
  }
  for (const auto& f : fields) {
    if (!c.Has(f.name)) continue;
    if (f.d) s->*(f.d) = c[f.name].AsDouble();
    else if (f.i) s->*(f.i) = c[f.name].AsInt();
    else s->*(f.s) = c[f.name].AsString();
  }
}

using A = AppearanceSettings;
using M = MatchSettings;
using T = TrackSettings;
using K = SkeletonSettings;
using F = FitSettings;
using D = DetectSettings;

#define PP_D(S, n) Field<S>{#n, &S::n, nullptr}
#define PP_I(S, n) Field<S>{#n, nullptr, &S::n}
#define PP_S(S, n) Field<S>{#n, nullptr, nullptr, &S::n}
#define APPEARANCE_FIELDS                                                                    \
  {PP_I(A, hist_bins), PP_I(A, bands), PP_I(A, normalised_height), PP_D(A, phi_glo),         \
   PP_D(A, phi_reg), PP_D(A, phi_loc), PP_D(A, lambda_hue_deg), PP_D(A, zeta_sat)}
#define MATCH_FIELDS                                                                      \
  {PP_D(M, phi_scale), PP_D(M, reject_cost), PP_D(M, phi_height), PP_D(M, phi_extent), \
   PP_D(M, extent_min_m), PP_D(M, extent_max_m)}
#define TRACK_FIELDS                                                                        \
  {PP_D(T, phi_p), PP_D(T, phi_o), PP_D(T, phi_d), PP_D(T, phi_a), PP_D(T, reject_threshold), \
   PP_I(T, jump_min_frames), PP_I(T, max_lost_frames), PP_D(T, lost_gate_growth),                \
   PP_D(T, max_speed_mps), PP_D(T, triangulation_slack_m), PP_D(T, position_gate), \
   PP_D(T, reid_gate), PP_D(T, reid_margin)}
#define SKELETON_FIELDS {PP_D(K, trim_fraction)}
#define FIT_FIELDS                                                                      \
  {PP_D(F, s), PP_D(F, weight_cv), PP_D(F, weight_mv), PP_D(F, weight_ac),              \
   PP_D(F, robust_loss_px), PP_D(F, min_confidence), PP_I(F, max_iterations), \
   PP_I(F, smoother_window)}

// "proposers" (a string array) is read and written beside the table.
#define DETECT_FIELDS                                                                              \
  {PP_S(D, pose_model), PP_D(D, crop_scale), PP_D(D, min_pose_score), PP_I(D, refine_passes),         \
   PP_D(D, mask_threshold), PP_I(D, background_samples), PP_D(D, background_threshold),               \
   PP_S(D, darknet_cfg), PP_S(D, darknet_weights), PP_D(D, darknet_min_score),                        \
   PP_I(D, darknet_input_size), PP_S(D, onnx_detector), PP_I(D, onnx_detector_input_size),            \
   PP_D(D, onnx_detector_min_score), PP_S(D, maskrcnn_graph), PP_S(D, maskrcnn_pbtxt),               \
   PP_I(D, maskrcnn_input_size), PP_D(D, maskrcnn_min_score), PP_I(D, views),                          \
   PP_D(D, view_half_fov_deg),                                                                        \
   PP_D(D, view_elevation_deg), PP_S(D, blazepose_variant), PP_S(D, blazepose_model),                 \
   PP_S(D, openpose_prototxt), PP_S(D, openpose_caffemodel), PP_S(D, openpose_placement),             \
   PP_I(D, openpose_input_size), PP_D(D, openpose_peak_threshold), PP_D(D, openpose_paf_threshold),   \
   PP_I(D, openpose_min_joints), PP_D(D, openpose_min_mean_score), PP_S(D, onnx_pose_model),          \
   PP_S(D, onnx_pose_layout), PP_I(D, onnx_pose_input_size), PP_D(D, onnx_pose_scale),                \
   PP_D(D, onnx_pose_mean), PP_D(D, onnx_pose_min_confidence)}

void Check(const JsonCursor& c, bool ok, const char* key, const char* what) {
  if (!ok) c[key].Fail(what);
}

void OneOf(const JsonCursor& c, const std::string& value, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  c.Fail("unknown value \"" + value + "\" (expected one of " + list + ")");
}

void ReadDetect(const JsonCursor& d, DetectSettings* s) {
  Read<D>(d, s, DETECT_FIELDS, {"proposers"});
  if (d.Has("proposers")) {
    const JsonCursor p = d["proposers"];
    p.RequireArray();
    s->proposers.clear();
    for (size_t i = 0; i < p.Size(); ++i) {
      const std::string name = p.At(i).AsString();
      OneOf(p.At(i), name, {"background", "darknet", "onnx", "maskrcnn"});
      for (const auto& prev : s->proposers)
        if (prev == name) p.At(i).Fail("\"" + name + "\" is listed twice");
      s->proposers.push_back(name);
    }
  }
  auto positive = [&](const char* key, double v) {
    if (d.Has(key) && !(v > 0)) d[key].Fail("must be positive");
  };
  auto unit = [&](const char* key, double v) {
    if (d.Has(key) && !(v >= 0 && v <= 1)) d[key].Fail("must be in [0, 1]");
  };
  if (d.Has("pose_model")) OneOf(d["pose_model"], s->pose_model, {"blazepose", "openpose-caffe", "onnx"});
  if (d.Has("blazepose_variant")) OneOf(d["blazepose_variant"], s->blazepose_variant, {"lite", "full", "heavy"});
  if (d.Has("openpose_placement")) OneOf(d["openpose_placement"], s->openpose_placement, {"views", "proposals"});
  if (d.Has("onnx_pose_layout")) OneOf(d["onnx_pose_layout"], s->onnx_pose_layout, {"heatmaps", "openpose"});
  positive("crop_scale", s->crop_scale);
  unit("min_pose_score", s->min_pose_score);
  unit("mask_threshold", s->mask_threshold);
  unit("darknet_min_score", s->darknet_min_score);
  unit("onnx_detector_min_score", s->onnx_detector_min_score);
  unit("maskrcnn_min_score", s->maskrcnn_min_score);
  unit("openpose_peak_threshold", s->openpose_peak_threshold);
  unit("onnx_pose_min_confidence", s->onnx_pose_min_confidence);
  positive("onnx_pose_scale", s->onnx_pose_scale);
  if (d.Has("refine_passes") && (s->refine_passes < 0 || s->refine_passes > 3))
    d["refine_passes"].Fail("must be in 0..3");
  if (d.Has("background_samples") && s->background_samples < 3) d["background_samples"].Fail("must be at least 3");
  if (d.Has("views") && (s->views < 1 || s->views > 36)) d["views"].Fail("must be in 1..36");
  if (d.Has("view_half_fov_deg") && !(s->view_half_fov_deg > 5 && s->view_half_fov_deg < 80))
    d["view_half_fov_deg"].Fail("must be in (5, 80) degrees");
  for (const char* key : {"darknet_input_size", "onnx_detector_input_size", "maskrcnn_input_size", "openpose_input_size",
                          "onnx_pose_input_size"}) {
    const int v = key == std::string("darknet_input_size")         ? s->darknet_input_size
                  : key == std::string("onnx_detector_input_size") ? s->onnx_detector_input_size
                  : key == std::string("maskrcnn_input_size")      ? s->maskrcnn_input_size
                  : key == std::string("openpose_input_size")      ? s->openpose_input_size
                                                                   : s->onnx_pose_input_size;
    if (d.Has(key) && (v < 16 || v > 4096)) d[key].Fail("must be in 16..4096 pixels");
  }
  if (d.Has("openpose_min_joints") && (s->openpose_min_joints < 2 || s->openpose_min_joints > 18))
    d["openpose_min_joints"].Fail("must be in 2..18");
}

}  // namespace

Json SettingsToJson(const Settings& s) {
  Json j;
  j["appearance"] = Write<A>(s.appearance, APPEARANCE_FIELDS);
  j["match"] = Write<M>(s.match, MATCH_FIELDS);
  j["track"] = Write<T>(s.track, TRACK_FIELDS);
  j["skeleton"] = Write<K>(s.skeleton, SKELETON_FIELDS);
  j["fit"] = Write<F>(s.fit, FIT_FIELDS);
  j["detect"] = Write<D>(s.detect, DETECT_FIELDS);
  j["detect"]["proposers"] = s.detect.proposers;
  return j;
}

Settings SettingsFromJson(const JsonCursor& c) {
  c.CheckKnownKeys({"appearance", "match", "track", "skeleton", "fit", "detect"});
  Settings s;
  if (c.Has("appearance")) {
    const JsonCursor a = c["appearance"];
    Read<A>(a, &s.appearance, APPEARANCE_FIELDS);
    if (a.Has("hist_bins")) Check(a, s.appearance.hist_bins >= 2, "hist_bins", "must be at least 2");
    if (a.Has("bands")) Check(a, s.appearance.bands >= 1, "bands", "must be at least 1");
    if (a.Has("normalised_height"))
      Check(a, s.appearance.normalised_height >= 8, "normalised_height", "must be at least 8");
  }
  if (c.Has("match")) {
    const JsonCursor m = c["match"];
    Read<M>(m, &s.match, MATCH_FIELDS);
    if (m.Has("phi_height"))
      Check(m, s.match.phi_height >= 0, "phi_height", "must be non-negative (0 turns the height agreement off)");
    if (m.Has("phi_extent"))
      Check(m, s.match.phi_extent >= 0, "phi_extent", "must be non-negative (0 turns the visible-extent term off)");
    if (m.Has("extent_min_m")) Check(m, s.match.extent_min_m > 0, "extent_min_m", "must be positive");
    if (m.Has("extent_min_m") || m.Has("extent_max_m"))
      Check(m, s.match.extent_max_m > s.match.extent_min_m, m.Has("extent_max_m") ? "extent_max_m" : "extent_min_m",
            "extent_max_m must be greater than extent_min_m");
  }
  if (c.Has("track")) {
    const JsonCursor t = c["track"];
    Read<T>(t, &s.track, TRACK_FIELDS);
    if (t.Has("jump_min_frames"))
      Check(t, s.track.jump_min_frames >= 1, "jump_min_frames", "must be at least 1");
    if (t.Has("reject_threshold"))
      Check(t, s.track.reject_threshold > 0 && s.track.reject_threshold <= 1, "reject_threshold",
            "must be in (0, 1]");
    if (t.Has("max_lost_frames"))
      Check(t, s.track.max_lost_frames >= 0, "max_lost_frames", "must be non-negative");
    if (t.Has("max_speed_mps"))
      Check(t, s.track.max_speed_mps > 0, "max_speed_mps", "must be positive");
  }
  if (c.Has("skeleton")) {
    const JsonCursor k = c["skeleton"];
    Read<K>(k, &s.skeleton, SKELETON_FIELDS);
    if (k.Has("trim_fraction"))
      Check(k, s.skeleton.trim_fraction >= 0 && s.skeleton.trim_fraction < 0.5, "trim_fraction",
            "must be in [0, 0.5)");
  }
  if (c.Has("fit")) {
    const JsonCursor f = c["fit"];
    Read<F>(f, &s.fit, FIT_FIELDS);
    if (f.Has("s")) Check(f, s.fit.s > 0, "s", "exponent must be positive");
    if (f.Has("max_iterations"))
      Check(f, s.fit.max_iterations >= 1, "max_iterations", "must be at least 1");
    if (f.Has("smoother_window"))
      Check(f, s.fit.smoother_window >= 0, "smoother_window", "must be 0 (off) or a frame count");
  }
  if (c.Has("detect")) ReadDetect(c["detect"], &s.detect);
  return s;
}

}  // namespace panopose
