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
};

template <typename S>
Json Write(const S& s, std::initializer_list<Field<S>> fields) {
  Json j = Json::object();
  for (const auto& f : fields) {
    if (f.d) j[f.name] = s.*(f.d);
    else j[f.name] = s.*(f.i);
  }
  return j;
}

template <typename S>
void Read(const JsonCursor& c, S* s, std::initializer_list<Field<S>> fields) {
  c.RequireObject();
  for (auto it = c.raw().begin(); it != c.raw().end(); ++it) {
    bool known = false;
    for (const auto& f : fields) known = known || it.key() == f.name;
    if (!known) c[it.key()].Fail("unknown setting");
  }
  for (const auto& f : fields) {
    if (!c.Has(f.name)) continue;
    if (f.d) s->*(f.d) = c[f.name].AsDouble();
    else s->*(f.i) = c[f.name].AsInt();
  }
}

using A = AppearanceSettings;
using M = MatchSettings;
using T = TrackSettings;
using K = SkeletonSettings;
using F = FitSettings;

#define PP_D(S, n) Field<S>{#n, &S::n, nullptr}
#define PP_I(S, n) Field<S>{#n, nullptr, &S::n}
#define APPEARANCE_FIELDS                                                                    \
  {PP_I(A, hist_bins), PP_I(A, bands), PP_I(A, normalised_height), PP_D(A, phi_glo),         \
   PP_D(A, phi_reg), PP_D(A, phi_loc), PP_D(A, lambda_hue_deg), PP_D(A, zeta_sat)}
#define MATCH_FIELDS {PP_D(M, phi_scale), PP_D(M, reject_cost)}
#define TRACK_FIELDS                                                                        \
  {PP_D(T, phi_p), PP_D(T, phi_o), PP_D(T, phi_d), PP_D(T, phi_a), PP_D(T, reject_threshold), \
   PP_I(T, jump_min_frames), PP_I(T, max_lost_frames), PP_D(T, lost_gate_growth),                \
   PP_D(T, max_speed_mps), PP_D(T, triangulation_slack_m), PP_D(T, position_gate)}
#define SKELETON_FIELDS {PP_D(K, trim_fraction)}
#define FIT_FIELDS                                                                      \
  {PP_D(F, s), PP_D(F, weight_cv), PP_D(F, weight_mv), PP_D(F, weight_ac),              \
   PP_D(F, robust_loss_px), PP_D(F, min_confidence), PP_I(F, max_iterations)}

void Check(const JsonCursor& c, bool ok, const char* key, const char* what) {
  if (!ok) c[key].Fail(what);
}

}  // namespace

Json SettingsToJson(const Settings& s) {
  Json j;
  j["appearance"] = Write<A>(s.appearance, APPEARANCE_FIELDS);
  j["match"] = Write<M>(s.match, MATCH_FIELDS);
  j["track"] = Write<T>(s.track, TRACK_FIELDS);
  j["skeleton"] = Write<K>(s.skeleton, SKELETON_FIELDS);
  j["fit"] = Write<F>(s.fit, FIT_FIELDS);
  return j;
}

Settings SettingsFromJson(const JsonCursor& c) {
  c.CheckKnownKeys({"appearance", "match", "track", "skeleton", "fit"});
  Settings s;
  if (c.Has("appearance")) {
    const JsonCursor a = c["appearance"];
    Read<A>(a, &s.appearance, APPEARANCE_FIELDS);
    if (a.Has("hist_bins")) Check(a, s.appearance.hist_bins >= 2, "hist_bins", "must be at least 2");
    if (a.Has("bands")) Check(a, s.appearance.bands >= 1, "bands", "must be at least 1");
    if (a.Has("normalised_height"))
      Check(a, s.appearance.normalised_height >= 8, "normalised_height", "must be at least 8");
  }
  if (c.Has("match")) Read<M>(c["match"], &s.match, MATCH_FIELDS);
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
  }
  return s;
}

}  // namespace panopose
