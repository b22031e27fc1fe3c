// `panopose fit`, `panopose eval-pose` and `panopose bench fit`: the 3D skeleton
// fit of a project, its evaluation against ground truth, and the fitter benchmark
// on the built-in synthetic test bed (docs/fitting.md).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "app/cli.h"
#include "engine/session/result_paths.h"
#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/export/skeleton_export.h"
#include "engine/fit/fit_inputs.h"
#include "engine/fit/fit_results_io.h"
#include "engine/fit/synthetic_walker.h"
#include "engine/session/project.h"

namespace panopose::cli {
namespace {

namespace fs = std::filesystem;


struct FitArgs {
  std::vector<std::string> overrides;
  std::string project;
  int threads = 0;
  std::string export_dir;
  bool no_gt = false;
  bool quiet = false;
};

int RunFit(const FitArgs& a) {
  const Project project = LoadProject(a.project);
  FitOptions options = FitOptions::FromSettings(project.settings);
  for (const std::string& kv : a.overrides) ApplyFitOverride(kv, &options);
  GroundTruth gt;
  if (!a.no_gt) gt = LoadGroundTruth(project);
  const LoadedObservations obs = LoadProjectObservations(project, a.no_gt ? nullptr : &gt);
  if (obs.people.empty()) throw Error(a.project + ": no 2D skeletons found in the project's openpose_json detections");
  if (!a.quiet)
    std::printf("fit: %s: %d frames, %zu people, %d OpenPose files, %zu input cameras, s = %g\n",
                project.name.c_str(), obs.frame_count, obs.people.size(), obs.files,
                project.rig.InputCameras().size(), options.s);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<PersonFit> fits =
      FitPeople(project.rig, obs.people, options, a.threads, [&](int done, int total) {
        if (!a.quiet) std::fprintf(stderr, "fit: %d/%d people done\n", done, total);
      });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path out = WriteFitOutputs(project, fits, a.export_dir, a.overrides);
  if (!a.quiet) {
    for (const PersonFit& p : fits)
      std::printf("  person %d: fitted %d, single view %d, coasting %d, missing %d; %.1f iterations/frame; %.2f s%s\n",
                  p.person_id, p.summary.fitted, p.summary.single_view, p.summary.coasting,
                  p.summary.missing, p.summary.mean_iterations, p.summary.seconds,
                  p.summary.monocular ? "; one camera only (depth from the floor)" : "");
    std::printf("fit: %.2f s wall; wrote %s\n", secs, out.string().c_str());
  }
  if (!a.export_dir.empty() && !a.quiet)
    std::printf("fit: exported BVH/CSV/JSON/TRC to %s\n", project.Resolve(a.export_dir).string().c_str());
  return 0;
}

// Fit and naive errors of one person against ground truth.
struct PersonScore {
  PoseErrors fit, naive, fit_common;
  double bone_max = 0, bone_mean = 0;  // relative errors
};

PersonScore Score(const PersonFit& fit, const std::vector<Pose3D>& gt, const std::array<double, kNumBones>& gt_bones) {
  PersonScore s;
  const std::vector<Pose3D> poses = FittedPoses(fit);
  s.fit = ComputePoseErrors(poses, gt);
  s.naive = ComputePoseErrors(fit.naive, gt);
  const auto common = IntersectValid(poses, fit.naive);
  s.fit_common = ComputePoseErrors(poses, gt, &common);
  for (int b = 0; b < kNumBones; ++b) {
    const double e = gt_bones[b] > 0 ? std::fabs(fit.bones.Length(b) / gt_bones[b] - 1) : 0;
    s.bone_max = std::max(s.bone_max, e);
    s.bone_mean += e / kNumBones;
  }
  return s;
}

struct EvalArgs {
  std::string project, results;
  bool match_gt = false;
};

// --match-gt: results whose person ids are track ids (`panopose run`) are scored
// against the ground-truth person their fit is closest to (lowest MPJPE over at
// least 5 frames' worth of joints); several tracks may map to one person.
int MatchGroundTruth(const PersonFit& p, const GroundTruth& gt) {
  int best = -1;
  double best_mm = 1e18;
  for (size_t g = 0; g < gt.joints3d.size(); ++g) {
    const PoseErrors e = ComputePoseErrors(FittedPoses(p), gt.joints3d[g]);
    if (e.joints >= 5 * kNumJoints && e.mpjpe_mm < best_mm) best_mm = e.mpjpe_mm, best = static_cast<int>(g);
  }
  return best;
}

int RunEvalPose(const EvalArgs& a) {
  const Project project = LoadProject(a.project);
  const FitResults res = LoadFitResults(a.results.empty() ? SkeletonsResultPath(project) : project.Resolve(a.results));
  const GroundTruth gt = LoadGroundTruth(project);
  if (gt.joints3d.empty()) throw Error(a.project + ": the project has no 3D ground truth (ground_truth/joints3d.json)");
  const LoadedObservations obs = LoadProjectObservations(project, &gt);
  std::printf("eval-pose: %s (%zu people)\n", project.name.c_str(), res.people.size());
  std::printf("| person | MPJPE fit (mm) | MPJPE naive (mm) | fit on naive's joints | PA-MPJPE fit | PA-MPJPE naive | naive coverage | bone err max / mean |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  // The scene's row: every scored (frame, joint) of every person pooled (PA-MPJPE per
  // frame), bone errors the worst / the mean over the people.
  struct Pool {
    double sum = 0;
    long n = 0;
    void Add(double mean, long count) { sum += mean * count, n += count; }
    double Mean() const { return n > 0 ? sum / n : 0.0; }
  } fit_all, naive_all, common_all, pa_fit_all, pa_naive_all, fit_two_view;
  double bone_max_all = 0, bone_mean_all = 0;
  int scored = 0, monocular = 0;
  // A mean of no joints prints as a dash, not 0.0.
  const auto mm = [](double v, long n) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return n > 0 ? std::string(buf) : std::string("–");
  };
  for (const PersonFit& p : res.people) {
    const int g = a.match_gt ? MatchGroundTruth(p, gt) : p.person_id;
    if (g < 0 || g >= static_cast<int>(gt.joints3d.size())) continue;
    const PersonScore s = Score(p, gt.joints3d[g], gt.BoneLengths(g));
    fit_all.Add(s.fit.mpjpe_mm, s.fit.joints);
    if (!p.summary.monocular) fit_two_view.Add(s.fit.mpjpe_mm, s.fit.joints);
    monocular += p.summary.monocular && s.fit.joints > 0;
    naive_all.Add(s.naive.mpjpe_mm, s.naive.joints);
    common_all.Add(s.fit_common.mpjpe_mm, s.fit_common.joints);
    pa_fit_all.Add(s.fit.pa_mpjpe_mm, s.fit.pa_frames);
    pa_naive_all.Add(s.naive.pa_mpjpe_mm, s.naive.pa_frames);
    if (s.fit.joints > 0) {
      bone_max_all = std::max(bone_max_all, s.bone_max);
      bone_mean_all += s.bone_mean;
      ++scored;
    }
    std::string who = std::to_string(a.match_gt ? g : p.person_id);
    if (a.match_gt) who += " (track " + std::to_string(p.person_id) + ")";
    if (p.summary.monocular) who += " (one camera)";
    std::printf("| %s | %s | %s | %s | %s | %s | %.0f %% | %.1f %% / %.1f %% |\n", who.c_str(),
                mm(s.fit.mpjpe_mm, s.fit.joints).c_str(), mm(s.naive.mpjpe_mm, s.naive.joints).c_str(),
                mm(s.fit_common.mpjpe_mm, s.fit_common.joints).c_str(), mm(s.fit.pa_mpjpe_mm, s.fit.pa_frames).c_str(),
                mm(s.naive.pa_mpjpe_mm, s.naive.pa_frames).c_str(),
                s.fit.joints > 0 ? 100.0 * s.naive.joints / s.fit.joints : 0.0, 100 * s.bone_max, 100 * s.bone_mean);
  }
  std::printf("| all (pooled) | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f %% | %.1f %% / %.1f %% |\n", fit_all.Mean(),
              naive_all.Mean(), common_all.Mean(), pa_fit_all.Mean(), pa_naive_all.Mean(),
              fit_all.n > 0 ? 100.0 * naive_all.n / fit_all.n : 0.0, 100 * bone_max_all,
              scored > 0 ? 100 * bone_mean_all / scored : 0.0);
  // FitOptions::monocular_start: people fitted from one camera alone have no naive
  // joints to compare with; the fit's pooled MPJPE without them.
  if (monocular > 0)
    std::printf("| all without the one-camera people (%d) | %.1f | | | | | | |\n", monocular, fit_two_view.Mean());
  // Table 3: reprojection onto each evaluation camera.
  for (int c : project.rig.EvaluationCameras()) {
    const RigCamera& cam = project.rig.cameras[c];
    std::printf("\nTable 3 protocol, evaluation camera %s (px; raw / distance-normalised)\n", cam.name.c_str());
    std::printf("| person | fit vs detections | naive vs detections | fit vs GT 2D | naive vs GT 2D |\n|---|---|---|---|---|\n");
    for (const PersonFit& p : res.people) {
      const int g = a.match_gt ? MatchGroundTruth(p, gt) : p.person_id;
      if (g < 0) continue;
      std::vector<std::optional<Pose2D>> det(p.frames.size()), ref(p.frames.size());
      for (const PersonObservations& o : obs.people)
        if (o.person_id == g)
          for (size_t f = 0; f < det.size() && f < o.frames.size(); ++f) det[f] = o.frames[f][c];
      if (c < static_cast<int>(gt.joints2d.size()))
        for (size_t f = 0; f < ref.size() && f < gt.joints2d[c].size(); ++f)
          if (g < static_cast<int>(gt.joints2d[c][f].size())) ref[f] = gt.joints2d[c][f][g];
      const auto poses = FittedPoses(p);
      const auto fd = ComputeReprojectionErrors(cam, poses, det), nd = ComputeReprojectionErrors(cam, p.naive, det);
      const auto fg = ComputeReprojectionErrors(cam, poses, ref), ng = ComputeReprojectionErrors(cam, p.naive, ref);
      std::printf("| %d | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f |\n", p.person_id, fd.mean_px,
                  fd.normalised_px, nd.mean_px, nd.normalised_px, fg.mean_px, fg.normalised_px, ng.mean_px,
                  ng.normalised_px);
    }
  }
  return 0;
}

// ---- bench fit -------------------------------------------------------------

struct BenchArgs {
  int frames = 150;
  int people = 2;
  std::string noise = "openpose-like";
  bool ablate = false;
  uint64_t seed = 1;
  std::vector<std::string> overrides;  // --set, on the cameras table's options
};

Rig BenchRig(int cameras) {
  Stereo360RigOptions ro;
  ro.evaluation_position = Eigen::Vector3d(0, 6.5, 1.4);
  ro.evaluation_yaw_deg = -90;
  Rig rig = MakeStereo360Rig(ro);
  const std::vector<Eigen::Vector3d> extra = {{0, 6.5, 1.5}, {-4, 3, 1.3}, {4, 3, 1.45}, {-3, 6, 1.35}};
  for (int i = 0; i + 2 < cameras; ++i) {
    RigCamera c = rig.cameras[0];
    c.name = "extra" + std::to_string(i);
    c.position = extra[i];
    rig.cameras.push_back(c);
  }
  return rig;
}

SyntheticSceneSpec BenchScene(const BenchArgs& a) {
  SyntheticSceneSpec s;
  s.frames = a.frames;
  s.seed = a.seed;
  s.noise = a.noise == "clean" ? Noise2DSpec::Clean() : Noise2DSpec::OpenPoseLike();
  if (a.noise == "hard") s.noise = {6.0, 0.1, 0.05, 0.03, 0.2, 1.0};
  for (int p = 0; p < a.people; ++p) {
    WalkerSpec w;
    w.height_m = 1.6 + 0.07 * (p % 4);
    w.arm_ratio = 1.0 + 0.03 * (p % 3);
    if (p % 2) {
      w.radius_m = 0;
      w.from = Eigen::Vector2d(-2.5, 1.5 + 0.6 * p), w.to = Eigen::Vector2d(2.5, 2.0 + 0.6 * p);
      w.phase = 0.13 * p;
    } else {
      w.centre = Eigen::Vector2d(0.4 * p, 3.0 + 0.5 * p);
      w.radius_m = 1.2 + 0.2 * p;
      w.phase = 0.9 * p;
    }
    s.people.push_back(w);
  }
  return s;
}

struct BenchRow {
  double iterations = 0;
  double ms_per_person_frame = 0, mpjpe = 0, naive = 0, pa = 0, naive_pa = 0, bone_max = 0, reproj = 0,
         naive_reproj = 0;
};

std::string LoadAverage() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(f >> a >> b >> c)) return "load average unknown";
  char buf[96];
  std::snprintf(buf, sizeof buf, "load average %.2f %.2f %.2f", a, b, c);
  return buf;
}

BenchRow RunOne(const Rig& rig, const SyntheticScene& scene, const FitOptions& opt) {
  BenchRow r;
  const auto t0 = std::chrono::steady_clock::now();
  const auto fits = FitPeople(rig, scene.observed, opt, 1);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int eval_cam = rig.EvaluationCameras().empty() ? -1 : rig.EvaluationCameras()[0];
  long n = 0;
  for (size_t p = 0; p < fits.size(); ++p) {
    const PersonScore s = Score(fits[p], scene.gt[p], scene.gt_bones[p]);
    r.mpjpe += s.fit.mpjpe_mm / fits.size();
    r.naive += s.naive.mpjpe_mm / fits.size();
    r.pa += s.fit.pa_mpjpe_mm / fits.size();
    r.naive_pa += s.naive.pa_mpjpe_mm / fits.size();
    r.bone_max = std::max(r.bone_max, s.bone_max);
    n += static_cast<long>(fits[p].frames.size());
    r.iterations += fits[p].summary.mean_iterations / fits.size();
    if (eval_cam >= 0) {
      std::vector<std::optional<Pose2D>> ref;
      for (const auto& f : scene.observed[p].frames) ref.push_back(f[eval_cam]);
      r.reproj += ComputeReprojectionErrors(rig.cameras[eval_cam], FittedPoses(fits[p]), ref).normalised_px / fits.size();
      r.naive_reproj += ComputeReprojectionErrors(rig.cameras[eval_cam], fits[p].naive, ref).normalised_px / fits.size();
    }
  }
  r.ms_per_person_frame = n > 0 ? 1000.0 * secs / n : 0;
  return r;
}

void PrintRow(const char* label, const BenchRow& r) {
  std::printf("| %s | %.2f (%.1f it) | %.1f | %.1f | %.1f | %.1f | %.1f %% | %.1f | %.1f |\n", label, r.ms_per_person_frame,
              r.iterations, r.mpjpe, r.naive, r.pa, r.naive_pa, 100 * r.bone_max, r.reproj, r.naive_reproj);
}

int RunBench(const BenchArgs& a) {
  std::printf("panopose bench fit: %u hardware threads, %d frames, %d people, noise %s, 1 fitting thread; %s\n",
              std::thread::hardware_concurrency(), a.frames, a.people, a.noise.c_str(), LoadAverage().c_str());
  std::printf("| cameras | ms / person / frame | MPJPE fit (mm) | MPJPE naive | PA-MPJPE fit | PA-MPJPE naive | bone err max | "
              "eval-cam px fit | eval-cam px naive |\n|---|---|---|---|---|---|---|---|---|\n");
  const SyntheticSceneSpec spec = BenchScene(a);
  for (int cams : {2, 3, 4, 6}) {
    const Rig rig = BenchRig(cams);
    const SyntheticScene scene = MakeSyntheticScene(rig, spec);
    FitOptions opt;
    for (const std::string& kv : a.overrides) ApplyFitOverride(kv, &opt);
    PrintRow(std::to_string(cams).c_str(), RunOne(rig, scene, opt));
    std::fflush(stdout);
  }
  std::printf("load average after: %s\n", LoadAverage().c_str());
  if (!a.ablate) return 0;
  std::printf("\nAblation (2 cameras)\n| variant | ms / person / frame | MPJPE fit (mm) | MPJPE naive | PA-MPJPE fit | "
              "PA-MPJPE naive | bone err max | eval-cam px fit | eval-cam px naive |\n|---|---|---|---|---|---|---|---|---|\n");
  const Rig rig = BenchRig(2);
  const SyntheticScene scene = MakeSyntheticScene(rig, spec);
  struct Variant {
    const char* name;
    std::function<void(FitOptions*)> apply;
  };
  const std::vector<Variant> variants = {
      {"default", [](FitOptions*) {}},
      {"before issue 5 (weights 1,1,1, trimmed-mean lengths, autodiff, QR)",
       [](FitOptions* o) {
         o->weight_mv = 1, o->debias_bone_lengths = false, o->merge_temporal = false, o->normal_cholesky = false,
         o->analytic_jacobian = false;
       }},
      {"paper lengths (10 % trimmed mean)", [](FitOptions* o) { o->debias_bone_lengths = false; }},
      {"de-biased lengths, no prior", [](FitOptions* o) { o->bone_prior_relative_sd = 0; }},
      {"weight_mv 1", [](FitOptions* o) { o->weight_mv = 1; }},
      {"weight_mv 0.1", [](FitOptions* o) { o->weight_mv = 0.1; }},
      {"weight_ac 0.3", [](FitOptions* o) { o->weight_ac = 0.3; }},
      {"unobserved joints: lambda_mv + lambda_ac", [](FitOptions* o) { o->unobserved_temporal = UnobservedTemporal::kBoth; }},
      {"unobserved joints: lambda_ac only",
       [](FitOptions* o) { o->unobserved_temporal = UnobservedTemporal::kAccelerationOnly; }},
      {"unobserved joints: none", [](FitOptions* o) { o->unobserved_temporal = UnobservedTemporal::kNone; }},
      {"s = 0.5", [](FitOptions* o) { o->s = 0.5; }},
      {"s = 1", [](FitOptions* o) { o->s = 1.0; }},
      {"s = 3", [](FitOptions* o) { o->s = 3.0; }},
      {"no lambda_mv", [](FitOptions* o) { o->weight_mv = 0; }},
      {"no lambda_ac", [](FitOptions* o) { o->weight_ac = 0; }},
      {"lambda_cv only", [](FitOptions* o) { o->weight_mv = o->weight_ac = 0; }},
      {"no robust loss", [](FitOptions* o) { o->robust_loss_px = 0; }},
      {"smoother, window 10, 3 iterations", [](FitOptions* o) { o->smoother_window = 10, o->smoother_iterations = 3; }},
      {"smoother, window 20, 3 iterations", [](FitOptions* o) { o->smoother_window = 20, o->smoother_iterations = 3; }},
      {"smoother, window 20, 10 iterations", [](FitOptions* o) { o->smoother_window = 20; }},
      {"no L/R swap check", [](FitOptions* o) { o->swap_check = false; }},
      {"no mirrored-skeleton hypothesis", [](FitOptions* o) { o->mirror_skeleton = false; }},
      {"no turn hypothesis", [](FitOptions* o) { o->turn_check = false; }},
      {"branch check", [](FitOptions* o) { o->branch_check = true; }},
      {"branch check, no mirrored skeleton", [](FitOptions* o) { o->branch_check = true, o->mirror_skeleton = false; }},
      {"symmetric bones", [](FitOptions* o) { o->symmetric_bones = true; }},
      {"autodiff Jacobian", [](FitOptions* o) { o->analytic_jacobian = false; }},
      {"no mv/ac merge", [](FitOptions* o) { o->merge_temporal = false; }},
      {"dense QR", [](FitOptions* o) { o->normal_cholesky = false; }},
      {"length refinement on", [](FitOptions* o) { o->refine_bone_lengths = true; }},
  };
  for (const Variant& v : variants) {
    FitOptions o;
    v.apply(&o);
    PrintRow(v.name, RunOne(rig, scene, o));
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

// `fit` / `run` / `bench fit` --set key=value: FitOptions overrides on top of the
// project's settings (for ablations on real projects; the documented settings stay
// the interface).
void ApplyFitOverride(const std::string& kv, FitOptions* o) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw Error("--set expects key=value, got '" + kv + "'");
  const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
  auto num = [&]() {
    try {
      return std::stod(v);
    } catch (...) {
      throw Error("--set " + k + ": '" + v + "' is not a number");
    }
  };
  if (k == "s") o->s = num();
  else if (k == "weight_cv") o->weight_cv = num();
  else if (k == "weight_mv") o->weight_mv = num();
  else if (k == "weight_ac") o->weight_ac = num();
  else if (k == "robust_loss_px") o->robust_loss_px = num();
  else if (k == "unobserved_temporal") {
    if (v == "both") o->unobserved_temporal = UnobservedTemporal::kBoth;
    else if (v == "ac_only") o->unobserved_temporal = UnobservedTemporal::kAccelerationOnly;
    else if (v == "none") o->unobserved_temporal = UnobservedTemporal::kNone;
    else throw Error("--set unobserved_temporal: both, ac_only or none");
  } else if (k == "debias_bone_lengths") o->debias_bone_lengths = num() != 0;
  else if (k == "bone_prior_relative_sd") o->bone_prior_relative_sd = num();
  else if (k == "bone_trim_correction") o->bone_trim_correction = num() != 0;
  else if (k == "bone_population_prior") o->bone_population_prior = num() != 0;
  else if (k == "face_shape_bundle") o->face_shape_bundle = num() != 0;
  else if (k == "face_shape_bias_replicates") o->face_shape_bias_replicates = static_cast<int>(num());
  else if (k == "bone_population_relative_sd") o->bone_population_relative_sd = num();
  else if (k == "bone_population_body_relative_sd") o->bone_population_body_relative_sd = num();
  else if (k == "bone_dispersion_se") o->bone_dispersion_se = num() != 0;
  else if (k == "bone_shoulder_span") o->bone_shoulder_span = num() != 0;
  else if (k == "bone_symmetric_data") o->bone_symmetric_data = num() != 0;
  else if (k == "restart_residual_px") o->restart_residual_px = num();
  else if (k == "restart_distance_m") o->restart_distance_m = num();
  else if (k == "single_view_root_weight") o->single_view_root_weight = num();
  else if (k == "single_view_velocity_decay") o->single_view_velocity_decay = num();
  else if (k == "single_view_floor_weight") o->single_view_floor_weight = num();
  else if (k == "single_view_floor_depth_sd") o->single_view_floor_depth_sd = num();
  else if (k == "single_view_velocity_sd") o->single_view_velocity_sd = num();
  else if (k == "single_view_floor_rebase_m") o->single_view_floor_rebase_m = num();
  else if (k == "single_view_floor_rebase_frames") o->single_view_floor_rebase_frames = static_cast<int>(num());
  else if (k == "facing_weight") o->facing_weight = num();
  else if (k == "facing_margin_m") o->facing_margin_m = num();
  else if (k == "facing_all_frames") o->facing_all_frames = num() != 0;
  else if (k == "hip_side_weight") o->hip_side_weight = num();
  else if (k == "hip_side_margin_m") o->hip_side_margin_m = num();
  else if (k == "leg_floor_margin_m") o->leg_floor_margin_m = num();
  else if (k == "leg_floor_two_view") o->leg_floor_two_view = num() != 0;
  else if (k == "bidirectional_gaps") o->bidirectional_gaps = num() != 0;
  else if (k == "bidirectional_lead_in") o->bidirectional_lead_in = num() != 0;
  else if (k == "scene_floor") o->scene_floor = num() != 0;
  else if (k == "monocular_start") o->monocular_start = num() != 0;
  else if (k == "function_tolerance") o->function_tolerance = num();
  else if (k == "max_iterations") o->max_iterations = static_cast<int>(num());
  else if (k == "analytic_jacobian") o->analytic_jacobian = num() != 0;
  else if (k == "merge_temporal") o->merge_temporal = num() != 0;
  else if (k == "normal_cholesky") o->normal_cholesky = num() != 0;
  else if (k == "refine_bone_lengths") o->refine_bone_lengths = num() != 0;
  else if (k == "damping_translation") o->damping_translation = num();
  else if (k == "damping_rotation") o->damping_rotation = num();
  else if (k == "damping_reference_px") o->damping_reference_px = num();
  else if (k == "smoother_damping_scale") o->smoother_damping_scale = num();
  else if (k == "damping_reference_px_per_rad") o->damping_reference_px_per_rad = num();
  else if (k == "damping_reference_distance_m") o->damping_reference_distance_m = num();
  else if (k == "damping_distance_exponent") o->damping_distance_exponent = num();
  else if (k == "damping_distance_exponent_near") o->damping_distance_exponent_near = num();
  else if (k == "swap_check") o->swap_check = num() != 0;
  else if (k == "branch_check") o->branch_check = num() != 0;
  else if (k == "smoother_window") o->smoother_window = static_cast<int>(num());
  else if (k == "smoother_temporal_scale") o->smoother_temporal_scale = num();
  else if (k == "smoother_iterations") o->smoother_iterations = static_cast<int>(num());
  else if (k == "smoother_banded") o->smoother_banded = num() != 0;
  else if (k == "per_frame_banded") o->per_frame_banded = num() != 0;
  else if (k == "smoother_initial_radius") o->smoother_initial_radius = num();
  else if (k == "smoother_function_tolerance") o->smoother_function_tolerance = num();
  else if (k == "mirror_skeleton") o->mirror_skeleton = num() != 0;
  else if (k == "limb_ac_other_cameras") o->limb_ac_other_cameras = num() != 0;
  else if (k == "limb_ac_scale") o->limb_ac_scale = num();
  else if (k == "limb_ac_min_views") o->limb_ac_min_views = static_cast<int>(num());
  else if (k == "mirror_min_views") o->mirror_min_views = static_cast<int>(num());
  else if (k == "mirror_cost_ratio") o->mirror_cost_ratio = num();
  else if (k == "turn_check") o->turn_check = num() != 0;
  else if (k == "turn_min_deg") o->turn_min_deg = num();
  else if (k == "bidirectional") o->bidirectional = num() != 0;
  else if (k == "constant_velocity_init") o->constant_velocity_init = num() != 0;
  else if (k == "coast_decay") o->coast_decay = num();
  else if (k == "coast_run_velocity_frames") o->coast_run_velocity_frames = static_cast<int>(num());
  else if (k == "coast_windowed_velocity") o->coast_windowed_velocity = num() != 0;
  else if (k == "coast_bridge") o->coast_bridge = num() != 0;
  else if (k == "coast_bridge_ends") o->coast_bridge_ends = static_cast<int>(num());
  else if (k == "reinit_after_frames") o->reinit_after_frames = static_cast<int>(num());
  else throw Error("--set: unknown fit option '" + k + "'");
}

void RegisterFit(CLI::App& app, Registry& reg) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand("fit", "Fit temporally consistent 3D skeletons (writes results.skeletons)");
  sub->add_option("project", a->project, "Project file")->required();
  sub->add_option("--threads", a->threads, "Worker threads across people (0: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--export", a->export_dir, "Also write BVH, CSV, JSON and TRC per person into this directory");
  sub->add_flag("--no-gt-association", a->no_gt, "Associate detections by OpenPose person_id / order, not ground truth");
  sub->add_flag("--quiet", a->quiet, "No progress output");
  sub->add_option("--set", a->overrides, "Override a fit option, key=value (repeatable; docs/fitting.md)");
  reg.Add(sub, [a]() { return RunFit(*a); });

  auto e = std::make_shared<EvalArgs>();
  CLI::App* ev = app.add_subcommand("eval-pose", "Score fitted skeletons against 3D ground truth (MPJPE, Table 3)");
  ev->add_option("project", e->project, "Project file")->required();
  ev->add_option("--results", e->results, "Skeleton results (default: the project's results.skeletons)");
  ev->add_flag("--match-gt", e->match_gt,
               "Person ids are track ids (panopose run): score each against its closest ground-truth person");
  reg.Add(ev, [e]() { return RunEvalPose(*e); });

  auto b = std::make_shared<BenchArgs>();
  CLI::App* bs = BenchCommand(app)->add_subcommand("fit", "Skeleton fit timings and accuracy on the synthetic test bed");
  bs->add_option("--frames", b->frames, "Frames per scene")->check(CLI::PositiveNumber);
  bs->add_option("--people", b->people, "People per scene")->check(CLI::PositiveNumber);
  bs->add_option("--noise", b->noise, "2D noise")->check(CLI::IsMember({"clean", "openpose-like", "hard"}));
  bs->add_option("--seed", b->seed, "Scene seed");
  bs->add_flag("--ablate", b->ablate, "Also run the eq. 7 ablation table");
  bs->add_option("--set", b->overrides, "Override a fit option for the cameras table, key=value (repeatable)");
  reg.Add(bs, [b]() { return RunBench(*b); });
}

fs::path WriteFitOutputs(const Project& project, const std::vector<PersonFit>& fits, const std::string& export_dir,
                         const std::vector<std::string>& overrides) {
  FitResults results;
  results.fps = project.fps;
  results.settings = SettingsToJson(project.settings)["fit"];
  if (!overrides.empty()) results.settings["overrides"] = overrides;
  results.people = fits;
  const fs::path file = SkeletonsResultPath(project);
  SaveFitResults(results, file);
  if (!export_dir.empty()) {
    ExportOptions eo;
    eo.fps = project.fps;
    for (const PersonFit& p : fits) ExportPerson(p, project.Resolve(export_dir), eo);
  }
  return file;
}

}  // namespace panopose::cli
