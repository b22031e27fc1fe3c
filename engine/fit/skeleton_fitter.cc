#include "engine/fit/skeleton_fitter.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <ceres/ceres.h>

#include "engine/core/angles.h"
#include "engine/core/error.h"
#include "engine/fit/banded_lm.h"
#include "engine/fit/face_shape.h"
#include "engine/fit/pose_cost.h"
#include "engine/skeleton/kinematics.h"

namespace panopose {
// The per-frame pass's output that the smoother starts from (PersonFit::smoother_memo).
struct SmootherMemo {
  std::vector<std::optional<SkeletonState>> states;
  std::vector<std::vector<ProjectionEntry>> cv;
  std::vector<std::optional<Eigen::Vector3d>> root_target;
  std::vector<FitFrame> frames;
};

namespace {

using Projections = std::vector<std::array<Eigen::Vector2d, kNumJoints>>;  // [camera][joint]

// The fit's Ceres solves: one thread, silent, the given solver and limits.
ceres::Solver::Options SolverOptions(ceres::LinearSolverType solver, int max_iterations, double function_tolerance) {
  ceres::Solver::Options so;
  so.linear_solver_type = solver;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

// DampingImageScale's distance floor (metres): a root at a camera's centre.
constexpr double kDampingMinDistance = 0.3;

// Limb groups whose left/right labels detectors swap together.
constexpr std::array<std::array<int, 3>, 3> kSwapGroups = {{
    {kRShoulder, kRElbow, kRWrist}, {kRHip, kRKnee, kRAnkle}, {kREye, kREar, -1}}};

Projections ProjectPose(const std::vector<CameraProjector>& cams, const Pose3D& pose) {
  Projections out(cams.size());
  for (size_t c = 0; c < cams.size(); ++c)
    for (int j = 0; j < kNumJoints; ++j) {
      Eigen::Vector2d px = Eigen::Vector2d::Zero();
      cams[c].ProjectPoint(pose.joints[j], &px);
      out[c][j] = px;
    }
  return out;
}

bool Usable(const Keypoint2D& k, double min_conf) { return k.present() && k.confidence >= min_conf; }

// The person's floor height for the floor contact (FitOptions::single_view_floor_weight):
// the median over the frames of the lower triangulated ankle's height; none from
// fewer than 5 such frames.
std::optional<double> FloorHeight(const std::vector<NaiveTriangulationResult>& tri) {
  std::vector<double> z;
  for (const auto& t : tri) {
    const bool r = t.pose.valid[kRAnkle], l = t.pose.valid[kLAnkle];
    if (r && l) z.push_back(std::min(t.pose.joints[kRAnkle].z(), t.pose.joints[kLAnkle].z()));
    else if (r || l) z.push_back(t.pose.joints[r ? kRAnkle : kLAnkle].z());
  }
  if (z.size() < 5) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

// An initial skeleton from the naive triangulation: root at the neck, body frame
// from shoulders/hips, triangulated bone directions, neutral ones elsewhere.
bool InitialState(const Pose3D& tri, int min_joints, SkeletonState* state) {
  int n = 0;
  for (bool v : tri.valid) n += v;
  if (n < min_joints) return false;
  Eigen::Vector3d root;
  if (tri.valid[kNeck]) root = tri.joints[kNeck];
  else if (tri.valid[kRShoulder] && tri.valid[kLShoulder])
    root = 0.5 * (tri.joints[kRShoulder] + tri.joints[kLShoulder]);
  else return false;

  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  if (tri.valid[kRShoulder] && tri.valid[kLShoulder]) left += tri.joints[kLShoulder] - tri.joints[kRShoulder];
  if (tri.valid[kRHip] && tri.valid[kLHip]) left += tri.joints[kLHip] - tri.joints[kRHip];
  left.z() = 0;
  if (left.norm() < 1e-6) left = Eigen::Vector3d::UnitY();
  left.normalize();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d body;
  body.col(0) = left.cross(up).normalized();
  body.col(1) = left;
  body.col(2) = up;

  std::array<Eigen::Vector3d, kNumBones> dirs;
  for (int b = 0; b < kNumBones; ++b) {
    const int p = kBones[b].parent, c = kBones[b].child;
    const Eigen::Vector3d d = tri.joints[c] - tri.joints[p];
    dirs[b] = tri.valid[p] && tri.valid[c] && d.norm() > 1e-6 ? Eigen::Vector3d(d.normalized())
                                                              : Eigen::Vector3d(body * NeutralDirection(b));
  }
  *state = StateFromDirections(root, body, dirs);
  return true;
}

using FrameHistory = FitLoopState::History;

BoneLengthOptions BoneOptions(const FitOptions& o) {
  BoneLengthOptions bl;
  bl.trim_fraction = o.trim_fraction;
  bl.symmetric = o.symmetric_bones;
  bl.prior_relative_sd = o.bone_prior_relative_sd;
  bl.trim_correction = o.bone_trim_correction;
  bl.population_relative_sd = o.bone_population_relative_sd;
  bl.population_body_relative_sd = o.bone_population_body_relative_sd;
  bl.dispersion_se = o.bone_dispersion_se;
  bl.shoulder_span = o.bone_shoulder_span;
  bl.symmetric_data = o.bone_symmetric_data;
  return bl;
}

// Runs body(i) for every i in [0, count) on up to num_threads threads (<= 0: all
// cores). Every i runs; `after`, when set, is called after each body, thrown or not;
// the first exception is rethrown once all have finished.
void ForEachPerson(size_t count, int num_threads, const std::function<void(size_t)>& body,
                   const std::function<void()>& after = {}) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (size_t i; (i = next++) < count;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
      if (after) after();
    }
  };
  int n = num_threads > 0 ? num_threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(1, std::min<int>(n, static_cast<int>(count)));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

// FitOptions::face_shape_bundle: the face bones' data estimates from the rigid-head
// bundle; nullopt when it is off or has no estimate for this person.
std::optional<BoneDataOverride> FaceShapeData(const std::vector<CameraProjector>& cams, const std::vector<int>& inputs,
                                              const PersonObservations& person,
                                              const std::vector<NaiveTriangulationResult>& tri, const FitOptions& o) {
  if (!o.face_shape_bundle || !o.debias_bone_lengths) return std::nullopt;
  FaceShapeOptions fo;
  fo.min_confidence = o.min_confidence;
  fo.bias_replicates = o.face_shape_bias_replicates;
  const FaceShapeEstimate e = EstimateFaceShape(cams, inputs, person.frames, tri, DefaultBoneLengths(), fo);
  if (!e.ok) return std::nullopt;
  BoneDataOverride d;
  for (int b : FaceShapeBones()) d.use[b] = true, d.length_m[b] = e.length_m[b], d.se_m[b] = e.se_m[b];
  return d;
}

// The per-person sequence priors FitPeople / RefitPeople compute before the fits.
struct PeoplePriors {
  // FitOptions::bone_population_prior: each person's prior from everyone else's
  // de-biased (and trim-corrected) estimates. Empty when it does not apply.
  std::vector<BonePopulationPrior> population;
  // The rigid-head bundle's face data per person, when the pool needed it (the fits
  // reuse it rather than solve the bundle again). Empty: each fit solves its own.
  std::vector<std::optional<BoneDataOverride>> face;
  const BonePopulationPrior* Population(size_t i) const { return population.empty() ? nullptr : &population[i]; }
  const std::optional<BoneDataOverride>* Face(size_t i) const { return face.empty() ? nullptr : &face[i]; }
  // FitOptions::scene_floor: the median of the people's own floor heights (none
  // with fewer than two people or when nobody has one).
  std::optional<double> floor;
};

std::optional<double> SceneFloor(const Rig& rig, const std::vector<PersonObservations>& people, const FitOptions& o) {
  if (!o.scene_floor || people.size() < 2) return std::nullopt;
  NaiveTriangulationOptions tri_opt;
  tri_opt.min_confidence = o.min_confidence;
  std::vector<double> floors;
  for (const PersonObservations& p : people) {
    std::vector<NaiveTriangulationResult> tri;
    tri.reserve(p.frames.size());
    for (const MultiViewPose2D& views : p.frames) tri.push_back(TriangulatePose(rig, views, tri_opt));
    if (const std::optional<double> h = FloorHeight(tri)) floors.push_back(*h);
  }
  if (floors.empty()) return std::nullopt;
  std::nth_element(floors.begin(), floors.begin() + floors.size() / 2, floors.end());
  return floors[floors.size() / 2];
}

PeoplePriors PopulationPriors(const Rig& rig, const std::vector<PersonObservations>& people, const FitOptions& o,
                              int num_threads) {
  PeoplePriors out;
  out.floor = SceneFloor(rig, people, o);
  if (!o.bone_population_prior || !o.debias_bone_lengths || o.bone_prior_relative_sd <= 0 || people.size() < 2)
    return out;
  NaiveTriangulationOptions tri_opt;
  tri_opt.min_confidence = o.min_confidence;
  BoneLengthOptions bl = BoneOptions(o);
  bl.trim_correction = true;
  std::vector<BoneLengths> data(people.size());
  const std::vector<CameraProjector> cams = MakeProjectors(rig);
  const std::vector<int> inputs = rig.InputCameras();
  out.face.resize(people.size());
  // Per person (the rigid-head bundle is most of it).
  ForEachPerson(people.size(), num_threads, [&](size_t i) {
    std::vector<NaiveTriangulationResult> tri(people[i].frames.size());
    for (size_t f = 0; f < tri.size(); ++f) tri[f] = TriangulatePose(rig, people[i].frames[f], tri_opt);
    out.face[i] = FaceShapeData(cams, inputs, people[i], tri, o);
    data[i] = EstimateBoneLengthsDebiased(tri, bl, nullptr, out.face[i] ? &*out.face[i] : nullptr);
  });
  for (size_t i = 0; i < people.size(); ++i) {
    std::vector<const BoneLengths*> others;
    for (size_t k = 0; k < people.size(); ++k)
      if (k != i) others.push_back(&data[k]);
    out.population.push_back(EstimateBonePopulationPrior(others, bl));
  }
  return out;
}

// Thrown inside PersonFitter when the progress callback cancels; caught by the
// entry points (never leaves this file).
struct FitCancelled {};

class PersonFitter {
 public:
  // `face`: the person's rigid-head face data when already solved (PeoplePriors);
  // null: Prepare solves it.
  // `scene_floor`: FitOptions::scene_floor's floor height (PeoplePriors::floor).
  PersonFitter(const Rig& rig, const PersonObservations& person, const FitOptions& options,
               const BonePopulationPrior* population = nullptr,
               const std::optional<BoneDataOverride>* face = nullptr,
               std::optional<double> scene_floor = std::nullopt)
      : rig_(rig),
        person_(person),
        opt_(options),
        population_(population),
        face_(face),
        scene_floor_(scene_floor),
        cams_(MakeProjectors(rig)),
        inputs_(rig.InputCameras()) {
    shaping_.s = opt_.s;
    shaping_.robust_px = opt_.robust_loss_px;
  }

  // The sequence-wide quantities of `person_` (naive triangulation, bone lengths,
  // psi), as a full fit computes them, into `out` and the fitter.
  void Prepare(PersonFit* po) {
    PersonFit& out = *po;
    out.person_id = person_.person_id;
    const size_t nf = person_.frames.size();

    NaiveTriangulationOptions tri_opt;
    tri_opt.min_confidence = opt_.min_confidence;
    out.naive.resize(nf);
    std::vector<NaiveTriangulationResult> tri(nf);
    for (size_t f = 0; f < nf; ++f) {
      tri[f] = TriangulatePose(rig_, person_.frames[f], tri_opt);
      out.naive[f] = tri[f].pose;
    }
    tri_ = tri;

    const BoneLengthOptions bl = BoneOptions(opt_);
    const auto face = face_ ? *face_ : FaceShapeData(cams_, inputs_, person_, tri, opt_);
    out.bones = opt_.debias_bone_lengths ? EstimateBoneLengthsDebiased(tri, bl, population_, face ? &*face : nullptr)
                                         : EstimateBoneLengths(out.naive, bl);
    lengths_ = out.bones.Lengths();
    floor_height_ = FloorHeight(tri);
    if (!floor_height_ && opt_.scene_floor) floor_height_ = scene_floor_;
    height_scale_ = 1.0;
    monocular_ = false;
    if (opt_.monocular_start && floor_height_ && !AnyTwoViewStart()) {
      // At least 10 frames with a floor depth: a track fragment of a few frames would
      // otherwise start a skeleton that coasts for the rest of the clip.
      const std::vector<Eigen::Vector3d> necks = MonocularNecks();
      monocular_ = necks.size() >= 10;
      if (const std::optional<double> r = monocular_ ? ApparentHeightScale(necks) : std::nullopt) {
        // The lengths are priors only (nothing triangulated): the apparent height
        // scales them all.
        height_scale_ = *r;
        for (int b = 0; b < kNumBones; ++b) {
          lengths_[b] *= *r;
          out.bones.bones[b].length_m *= *r;
          out.bones.bones[b].trimmed_mean_m *= *r;
        }
        out.bones.scale *= *r;
      }
    }

    // Cameras that are not inputs (the evaluation camera) get zeros: Eigen leaves a
    // default-constructed vector uninitialised, and Resume compares every camera's psi.
    std::array<Eigen::Vector2d, kNumJoints> zero;
    zero.fill(Eigen::Vector2d::Zero());
    psi_.assign(cams_.size(), zero);
    for (int c : inputs_) {
      std::vector<const Pose2D*> seq(nf, nullptr);
      for (size_t f = 0; f < nf; ++f)
        if (c < static_cast<int>(person_.frames[f].size()) && person_.frames[f][c])
          seq[f] = &*person_.frames[f][c];
      psi_[c] = MeanJointMotion(cams_[c], seq, opt_.min_confidence);
    }
    out.psi = psi_;
  }

  // A full fit.
  PersonFit Run() {
    const auto t0 = std::chrono::steady_clock::now();
    PersonFit out;
    Prepare(&out);
    RunPass(out.naive, &out.frames, 0, &out);
    if (opt_.refine_bone_lengths && RefineLengths(&out.bones)) {
      lengths_ = out.bones.Lengths();
      RunPass(out.naive, &out.frames, 0, &out);
    }
    Finish(t0, &out);
    return out;
  }

  // A resume from frame `from` (RefitPersonFrom); nullopt with `why` when it cannot.
  std::optional<PersonFit> Resume(const PersonFit& previous, int from, std::string* why, bool* exact) {
    const auto t0 = std::chrono::steady_clock::now();
    const int nf = static_cast<int>(person_.frames.size());
    if (from <= 0) return Fail(why, "the edit starts at frame 0");
    if (opt_.refine_bone_lengths) return Fail(why, "refine_bone_lengths is on");
    if (opt_.bidirectional) return Fail(why, "bidirectional is on (the backward pass sees every later frame)");
    if (Smoothing() && (!previous.smoother_memo || previous.smoother_memo->frames.size() != previous.frames.size()))
      return Fail(why, "the previous fit kept no smoother input");
    if (!previous.loop_states || previous.loop_states->size() != previous.frames.size())
      return Fail(why, "the previous fit kept no loop states");
    if (previous.person_id != person_.person_id) return Fail(why, "another person");
    if (previous.resume_key != ResumeKey(rig_, opt_)) return Fail(why, "the rig or the fit options changed");
    if (from > nf || from > static_cast<int>(previous.frames.size()))
      return Fail(why, "the edit starts after the previous fit's frames");
    PersonFit out;
    Prepare(&out);
    const auto& pl = previous.bones.Lengths();
    double bone_change = 0, psi_change = 0;
    for (int b = 0; b < kNumBones; ++b) bone_change = std::max(bone_change, std::fabs(lengths_[b] - pl[b]));
    if (previous.psi.size() != psi_.size()) return Fail(why, "the previous fit has another camera count");
    for (size_t c = 0; c < psi_.size(); ++c)
      for (int j = 0; j < kNumJoints; ++j)
        psi_change = std::max(psi_change, (psi_[c][j] - previous.psi[c][j]).cwiseAbs().maxCoeff());
    const double floor_now = floor_height_.value_or(std::numeric_limits<double>::quiet_NaN());
    const double floor_then = previous.summary.floor_height_m;
    if (!(floor_now == floor_then || (std::isnan(floor_now) && std::isnan(floor_then))) ||
        previous.summary.monocular != monocular_)
      return Fail(why, "the floor height changed (the other people's, FitOptions::scene_floor)");
    char buf[160];
    if (bone_change > opt_.resume_bone_tolerance_m) {
      std::snprintf(buf, sizeof buf, "the bone lengths changed (by up to %.3g mm)", 1e3 * bone_change);
      return Fail(why, buf);
    }
    if (psi_change > opt_.resume_psi_tolerance_px) {
      std::snprintf(buf, sizeof buf, "the mean joint motion psi changed (by up to %.3g px)", psi_change);
      return Fail(why, buf);
    }
    *exact = bone_change == 0 && psi_change == 0;
    if (!*exact) {  // within tolerance: the whole sequence keeps the previous constants
      out.bones = previous.bones;
      lengths_ = out.bones.Lengths();
      psi_ = out.psi = previous.psi;
    }
    out.frames.assign(previous.frames.begin(), previous.frames.begin() + from);
    auto states = std::make_shared<std::vector<FitLoopState>>(previous.loop_states->begin(),
                                                              previous.loop_states->begin() + from);
    // The coasting frames before `from` as the coast left them (the loop state after a
    // coasting frame is its skeleton), not as the coast bridge moved them: the bridge
    // is redone over the whole sequence, as in a full fit.
    for (int f = 0; f < from; ++f)
      if (out.frames[f].status == FitStatus::kCoasting) out.frames[f].pose = StatePose((*states)[f].state, lengths_);
    Restore((*states)[from - 1]);
    out.loop_states = states;
    resume_memo_ = previous.smoother_memo.get();
    RunPass(out.naive, &out.frames, from, &out);
    resume_memo_ = nullptr;
    Finish(t0, &out);
    return out;
  }

  // Called after every solved frame; returning false cancels (throws FitCancelled).
  void SetTick(std::function<bool()> tick) { tick_ = std::move(tick); }

 private:
  static std::optional<PersonFit> Fail(std::string* why, const std::string& what) {
    *why = what;
    return std::nullopt;
  }

  void Finish(std::chrono::steady_clock::time_point t0, PersonFit* o) {
    PersonFit& out = *o;
    const size_t nf = person_.frames.size();
    out.resume_key = ResumeKey(rig_, opt_);
    out.summary = PersonFitSummary{};
    long total_iterations = 0;
    for (size_t f = 0; f < nf; ++f) {
      const FitFrame& ff = out.frames[f];
      total_iterations += ff.iterations;
      switch (ff.status) {
        case FitStatus::kFitted: ++out.summary.fitted; break;
        case FitStatus::kSingleView: ++out.summary.single_view; break;
        case FitStatus::kCoasting: ++out.summary.coasting; break;
        case FitStatus::kMissing: ++out.summary.missing; break;
      }
    }
    const int solved = out.summary.fitted + out.summary.single_view;
    out.summary.mean_iterations = solved > 0 ? static_cast<double>(total_iterations) / solved : 0;
    out.summary.monocular = monocular_;
    out.summary.height_scale = height_scale_;
    out.summary.floor_height_m = floor_height_.value_or(std::numeric_limits<double>::quiet_NaN());
    out.summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  FitLoopState Snapshot() const {
    FitLoopState st;
    st.initialised = initialised_;
    st.frames_unseen = frames_unseen_;
    st.state = state_;
    st.velocity = velocity_;
    st.prev = prev_;
    st.prev2 = prev2_;
    // Only the roots AnchorTarget can still use: within anchor_window of the newest
    // (newer ones only move the window on), among the last 64 kept.
    if (!two_view_roots_.empty()) {
      const int newest = two_view_roots_.back().first;
      for (const auto& r : two_view_roots_)
        if (newest - r.first <= opt_.anchor_window) st.two_view_roots.push_back(r);
    }
    st.single_view_roots = single_view_roots_;
    return st;
  }

  void Restore(const FitLoopState& st) {
    initialised_ = st.initialised;
    frames_unseen_ = st.frames_unseen;
    state_ = st.state;
    velocity_ = st.velocity;
    prev_ = st.prev;
    prev2_ = st.prev2;
    two_view_roots_ = st.two_view_roots;
    single_view_roots_ = st.single_view_roots;
  }

  // Solves frames [from, end) into `frames` (resized to the sequence), continuing
  // from the fitter's current loop state (reset when from = 0).
  void RunPass(const std::vector<Pose3D>& naive, std::vector<FitFrame>* frames, int from, PersonFit* out) {
    const size_t nf = person_.frames.size();
    std::shared_ptr<std::vector<FitLoopState>> states;
    if (KeepStates()) {
      states = std::make_shared<std::vector<FitLoopState>>();
      if (from > 0 && out->loop_states) states->assign(out->loop_states->begin(), out->loop_states->begin() + from);
      states->reserve(nf);
    }
    if (from == 0) {
      initialised_ = false;
      frames_unseen_ = 0;
      velocity_.setZero();
      prev_ = prev2_ = FrameHistory{};
      two_view_roots_.clear();
      single_view_roots_.clear();
    }
    frames->resize(nf, FitFrame{});
    solved_states_.assign(nf, std::nullopt);
    solved_cv_.assign(nf, {});
    pass_states_.assign(nf, std::nullopt);
    pass_cv_.assign(nf, {});
    pass_root_target_.assign(nf, std::nullopt);
    for (size_t f = from; f < nf; ++f) {
      (*frames)[f] = FitFrame{};
      FitOne(static_cast<int>(f), person_.frames[f], naive[f], &(*frames)[f]);
      if (states) states->push_back(Snapshot());
      if (tick_ && !tick_()) throw FitCancelled{};
    }
    out->loop_states = states;
    if (opt_.bidirectional && from == 0 && !backward_) MergeBackwardPass(naive, frames);
    if (Smoothing() && !backward_) {
      // What the smoother starts from, needed only by a resume (frames < from are
      // the previous fit's) and by the memo a later resume reads.
      std::vector<FitFrame> pass_frames;
      if (from > 0 || KeepStates()) pass_frames = *frames;
      if (from > 0) {
        if (!resume_memo_) throw Error("skeleton fit: resuming the smoother without the previous pass");
        for (int f = 0; f < static_cast<int>(from); ++f) {
          pass_states_[f] = resume_memo_->states[f];
          pass_cv_[f] = resume_memo_->cv[f];
          pass_root_target_[f] = resume_memo_->root_target[f];
          pass_frames[f] = resume_memo_->frames[f];
        }
      }
      if (KeepStates()) {
        auto memo = std::make_shared<SmootherMemo>();
        memo->states = pass_states_;
        memo->cv = pass_cv_;
        memo->root_target = pass_root_target_;
        memo->frames = pass_frames;
        out->smoother_memo = memo;
      }
      Smooth(frames, static_cast<int>(from), pass_frames);
    }
    if (opt_.coast_bridge && !backward_) BridgeCoasts(opt_.coast_bridge_ends, frames);
  }

  // FitOptions::coast_bridge: each run of coasting frames [f, g) with a seen frame
  // (two-view or single-view) at a = f - 1 and at e = g is moved rigidly, frame by
  // frame, so that its root is on the line from a's root to e's: at frame k,
  // root(a) + (k - a) / (e - a) (root(e) - root(a)). Each frame keeps its pose
  // relative to its root. With coast_bridge_ends > 1, a and e and their roots are
  // the medians of the seen frames next to the gap. (Resume puts the coast's own
  // poses back first.)
  static void BridgeCoasts(int ends, std::vector<FitFrame>* frames) {
    const int nf = static_cast<int>(frames->size());
    const auto seen = [&](int f) {
      const FitFrame& ff = (*frames)[f];
      if (ff.status != FitStatus::kFitted && ff.status != FitStatus::kSingleView) return false;
      for (bool v : ff.pose.valid)
        if (!v) return false;
      return true;
    };
    for (int f = 0; f < nf;) {
      if ((*frames)[f].status != FitStatus::kCoasting) {
        ++f;
        continue;
      }
      int g = f;
      while (g < nf && (*frames)[g].status == FitStatus::kCoasting) ++g;
      int a = f - 1, e = g;
      if (a >= 0 && e < nf && seen(a) && seen(e)) {
        Eigen::Vector3d ra = (*frames)[a].pose.joints[kNeck], re = (*frames)[e].pose.joints[kNeck];
        if (ends > 1) {
          // FitOptions::coast_bridge_ends: each end is the median frame and the
          // component-wise median root of the seen frames in a row next to the gap.
          auto end = [&](int from, int step, int* at, Eigen::Vector3d* root) {
            std::vector<int> idx;
            for (int k = from; k >= 0 && k < nf && static_cast<int>(idx.size()) < ends && seen(k); k += step)
              idx.push_back(k);
            if (idx.size() < 3) return;
            if (idx.size() % 2 == 0) idx.pop_back();
            const size_t m = idx.size() / 2;
            Eigen::Vector3d r;
            for (int d = 0; d < 3; ++d) {
              std::vector<double> v;
              for (int k : idx) v.push_back((*frames)[k].pose.joints[kNeck][d]);
              std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
              r[d] = v[v.size() / 2];
            }
            *at = idx[m];
            *root = r;
          };
          end(a, -1, &a, &ra);
          end(e, +1, &e, &re);
        }
        for (int k = f; k < g; ++k) {
          const Eigen::Vector3d target = ra + (static_cast<double>(k - a) / (e - a)) * (re - ra);
          Pose3D& p = (*frames)[k].pose;
          const Eigen::Vector3d neck = p.joints[kNeck];
          for (int j = 0; j < kNumJoints; ++j) p.joints[j] = target + (p.joints[j] - neck);
        }
      }
      f = g;
    }
  }

  bool Smoothing() const { return opt_.smoother_window > 1 && opt_.s == 2.0; }
  // Loop states and the smoother memo serve only a resume, which the bidirectional
  // pass rules out (Resume), so they are not kept then.
  bool KeepStates() const { return opt_.keep_loop_states && !opt_.bidirectional; }

  // Bidirectional fit (FitOptions::bidirectional): the per-frame pass again over the
  // time-reversed sequence, with the same bone lengths (psi, the mean joint motion,
  // reverses with it), and in every frame that both passes solved with two or more
  // cameras, the backward solve replaces the forward one when its lambda_cv (the
  // shaped, confidence-weighted reprojection sum of eq. 7 against that pass's own
  // left/right decisions) is lower. A pass that lags a fast turn explains the
  // detections worse than the other, which meets the turn from its far side.
  // One- and no-camera frames keep the forward pass (its lambda_cv cannot judge
  // depth there). The smoother then joins the frames.
  void MergeBackwardPass(const std::vector<Pose3D>& naive, std::vector<FitFrame>* frames) {
    const int nf = static_cast<int>(person_.frames.size());
    PersonObservations rev;
    rev.person_id = person_.person_id;
    rev.frames.assign(person_.frames.rbegin(), person_.frames.rend());
    PersonFitter back(rig_, rev, opt_);
    back.backward_ = true;
    back.opt_.keep_loop_states = false;
    back.tick_ = tick_;
    // The sequence-wide quantities, reversed rather than recomputed: the naive
    // triangulation frame by frame, the same bone lengths bit for bit, and psi (the
    // mean per-frame image motion, eq. 7) negated, as the reversed sequence's own
    // mean would be up to rounding.
    const std::vector<Pose3D> rev_naive(naive.rbegin(), naive.rend());
    back.tri_.assign(tri_.rbegin(), tri_.rend());
    back.lengths_ = lengths_;
    back.floor_height_ = floor_height_;  // the floor contact and floor depth of its single-view frames
    back.monocular_ = monocular_;
    back.height_scale_ = height_scale_;
    back.psi_ = psi_;
    for (auto& per_camera : back.psi_)
      for (auto& m : per_camera) m = -m;
    PersonFit bo;
    bo.person_id = person_.person_id;
    back.RunPass(rev_naive, &bo.frames, 0, &bo);
    std::vector<Eigen::Vector3d> forward_root(nf);
    for (int f = 0; f < nf; ++f) forward_root[f] = (*frames)[f].pose.joints[kNeck];
    for (int f = 0; f < nf; ++f) {
      const int b = nf - 1 - f;
      FitFrame& ff = (*frames)[f];
      const FitFrame& fb = bo.frames[b];
      if (ff.status != FitStatus::kFitted || fb.status != FitStatus::kFitted) continue;
      if (!pass_states_[f] || !back.pass_states_[b]) continue;
      const double forward_cost = ScoreCost(pass_cv_[f], StatePose(*pass_states_[f], lengths_));
      const double backward_cost = ScoreCost(back.pass_cv_[b], StatePose(*back.pass_states_[b], lengths_));
      const bool take_back = backward_cost < forward_cost;
      const bool graft = opt_.leg_floor_margin_m > 0 && opt_.leg_floor_two_view && floor_height_;
      std::optional<SkeletonState> other;  // the pass not taken, for the legs
      if (graft) other = take_back ? pass_states_[f] : back.pass_states_[b];
      if (take_back) {
        pass_states_[f] = back.pass_states_[b];
        pass_cv_[f] = back.pass_cv_[b];
        pass_root_target_[f] = back.pass_root_target_[b];
        const int iterations = ff.iterations + fb.iterations;
        ff = fb;
        ff.iterations = iterations;
        ff.backward = true;
      }
      if (graft) {
        ff.floor_legs = GraftLowerLegs(*other, pass_cv_[f], &*pass_states_[f]);
        if (ff.floor_legs > 0) {
          ff.pose = StatePose(*pass_states_[f], lengths_);
          ff.residual_px = ResidualPx(pass_cv_[f], ff.pose);
        }
      }
    }
    if (opt_.bidirectional_gaps) BlendGaps(back, bo.frames, forward_root, frames);
    if (opt_.bidirectional_lead_in) FillLeadIn(back, bo.frames, frames);
  }

  // FitOptions::bidirectional_lead_in: the run of frames before the forward pass's
  // first fitted one, where the backward pass has single-view fits, takes them (and
  // their smoother inputs). Coasting frames stay missing: nothing saw the person yet.
  void FillLeadIn(const PersonFitter& back, const std::vector<FitFrame>& bframes, std::vector<FitFrame>* frames) {
    const int nf = static_cast<int>(frames->size());
    int first = 0;
    while (first < nf && (*frames)[first].status == FitStatus::kMissing) ++first;
    if (first >= nf || (*frames)[first].status != FitStatus::kFitted) return;
    for (int f = first - 1; f >= 0; --f) {
      const int b = nf - 1 - f;
      const FitFrame& fb = bframes[b];
      if (fb.status != FitStatus::kSingleView || !back.pass_states_[b]) break;
      FitFrame& ff = (*frames)[f];
      const int iterations = ff.iterations + fb.iterations;
      ff = fb;
      ff.iterations = iterations;
      ff.backward = true;
      pass_states_[f] = back.pass_states_[b];
      pass_cv_[f] = back.pass_cv_[b];
      pass_root_target_[f] = back.pass_root_target_[b];
    }
  }

  // FitFrame::residual_px of `pose` against the lambda_cv entries `cv`.
  std::array<double, kNumJoints> ResidualPx(const std::vector<ProjectionEntry>& cv, const Pose3D& pose) const {
    std::array<double, kNumJoints> sum{}, out{};
    std::array<int, kNumJoints> cnt{};
    for (const ProjectionEntry& e : cv) {
      Eigen::Vector2d px;
      cams_[e.camera].ProjectPoint(pose.joints[e.joint], &px);
      sum[e.joint] += cams_[e.camera].Difference(e.target, px).norm();
      cnt[e.joint]++;
    }
    for (int j = 0; j < kNumJoints; ++j) out[j] = cnt[j] > 0 ? sum[j] / cnt[j] : -1.0;
    return out;
  }

  // The variance (m^2 per frame^2, summed over x, y, z) of the root velocity a line
  // fit gives through the two-view roots of `frames` within anchor_window frames of
  // frame `end` on the side `dir` (-1: before, +1: after), end included; the
  // residual variance floored at (1 cm)^2. Fewer than three such frames: 1e6 (no
  // trust).
  double VelocityVariance(const std::vector<FitFrame>& frames, int end, int dir) const {
    std::vector<std::pair<double, Eigen::Vector3d>> pts;
    for (int k = 0; k <= opt_.anchor_window; ++k) {
      const int g = end + dir * k;
      if (g < 0 || g >= static_cast<int>(frames.size())) break;
      if (frames[g].status == FitStatus::kFitted) pts.emplace_back(g, frames[g].pose.joints[kNeck]);
    }
    const int n = static_cast<int>(pts.size());
    if (n < 3) return 1e6;
    double tm = 0;
    Eigen::Vector3d pm = Eigen::Vector3d::Zero();
    for (const auto& [t, p] : pts) tm += t / n, pm += p / n;
    double stt = 0;
    Eigen::Vector3d stp = Eigen::Vector3d::Zero();
    for (const auto& [t, p] : pts) stt += (t - tm) * (t - tm), stp += (t - tm) * (p - pm);
    const Eigen::Vector3d v = stp / stt;
    double rss = 0;
    for (const auto& [t, p] : pts) rss += (p - pm - (t - tm) * v).squaredNorm();
    return std::max(rss / (n - 2), 1e-4) / stt;
  }

  // FitOptions::leg_floor_margin_m: each leg of `state` whose knee and ankle the
  // entries `cv` show to at most one camera takes `other`'s thigh and shin (their
  // global rotations) when other's ankle, hung from state's hip, is nearer the floor
  // height by more than the margin. Both are on the same rays up to the hip's offset,
  // so lambda_cv cannot choose; a foot is on or near the floor most of a walk.
  // Returns the number of legs changed.
  int GraftLowerLegs(const SkeletonState& other, const std::vector<ProjectionEntry>& cv,
                      SkeletonState* state) const {
    std::vector<std::array<bool, kNumJoints>> seen(cams_.size(), std::array<bool, kNumJoints>{});
    for (const ProjectionEntry& e : cv) seen[e.camera][e.joint] = true;
    const auto views = [&](int j) {
      int n = 0;
      for (const auto& cam : seen) n += cam[j];
      return n;
    };
    int changed = 0;
    const Pose3D mine = StatePose(*state, lengths_);
    const auto before = ResidualPx(cv, mine);
    for (int hip : {kRHip, kLHip}) {
      const int knee = hip == kRHip ? kRKnee : kLKnee, ankle = hip == kRHip ? kRAnkle : kLAnkle;
      if (views(knee) > 1 || views(ankle) > 1) continue;
      const int bk = BoneOfJoint(knee), ba = BoneOfJoint(ankle);
      const Eigen::Vector3d theirs = mine.joints[hip] + lengths_[bk] * other.bone_rotation[bk].col(0) +
                                     lengths_[ba] * other.bone_rotation[ba].col(0);
      const double d_mine = std::abs(mine.joints[ankle].z() - *floor_height_);
      const double d_theirs = std::abs(theirs.z() - *floor_height_);
      if (!(d_theirs + opt_.leg_floor_margin_m < d_mine)) continue;
      SkeletonState grafted = *state;
      grafted.bone_rotation[bk] = other.bone_rotation[bk];
      grafted.bone_rotation[ba] = other.bone_rotation[ba];
      // Not onto other rays: a seen knee or ankle may not move further from its
      // detection than the robust loss's knee (the passes can label a leg group
      // differently).
      const auto after = ResidualPx(cv, StatePose(grafted, lengths_));
      const double limit = opt_.robust_loss_px;
      if ((after[knee] > std::max(before[knee], limit)) || (after[ankle] > std::max(before[ankle], limit))) continue;
      *state = grafted;
      ++changed;
    }
    return changed;
  }

  // FitOptions::bidirectional_gaps: in a stretch of single-view and coasting frames
  // between two two-view frames a and e, each pass extrapolates from its own end.
  // Each pass's roots are first moved by the merged fit's correction at its end
  // (merged minus the pass's own root at a for the forward pass, at e for the
  // backward one). Frame f, k_f = f - a and k_b = e - f, then takes the pass whose
  // extrapolation is the surer, with the root moved to the inverse-variance blend of
  // the two, an extrapolation's variance taken as k^2 times the variance of the
  // velocity at its end (VelocityVariance). Likewise the single-view root prior's
  // target.
  void BlendGaps(const PersonFitter& back, const std::vector<FitFrame>& bframes,
                 const std::vector<Eigen::Vector3d>& forward_root, std::vector<FitFrame>* frames) {
    const int nf = static_cast<int>(frames->size());
    // A monocular person (FitOptions::monocular_start) has no two-view frames: its
    // single-view frames are the ends, and the gaps its coasting runs.
    auto end = [&](FitStatus st) {
      return st == FitStatus::kFitted || (monocular_ && st == FitStatus::kSingleView);
    };
    auto gap = [&](FitStatus st) {
      return st == FitStatus::kCoasting || (!monocular_ && st == FitStatus::kSingleView);
    };
    int f = 0;
    while (f < nf) {
      if (!gap((*frames)[f].status) || f == 0 || !end((*frames)[f - 1].status)) {
        ++f;
        continue;
      }
      int e = f;
      while (e < nf && gap((*frames)[e].status)) ++e;
      if (e >= nf || !end((*frames)[e].status)) {
        f = e;
        continue;
      }
      const int a = f - 1;
      const Eigen::Vector3d fix_f = (*frames)[a].pose.joints[kNeck] - forward_root[a];
      const Eigen::Vector3d fix_b = (*frames)[e].pose.joints[kNeck] - bframes[nf - 1 - e].pose.joints[kNeck];
      const double var_f = VelocityVariance(*frames, a, -1), var_b = VelocityVariance(*frames, e, +1);
      for (int g = f; g < e; ++g) {
        const int b = nf - 1 - g;
        FitFrame& ff = (*frames)[g];
        const FitFrame& fb = bframes[b];
        if (!gap(fb.status) || fb.status != ff.status) continue;
        const bool single = ff.status == FitStatus::kSingleView;
        if (single && (!pass_states_[g] || !back.pass_states_[b])) continue;
        const double kf = g - a, kb = e - g;
        const double wb = kf * kf * var_f / (kf * kf * var_f + kb * kb * var_b);
        const Eigen::Vector3d root_f = ff.pose.joints[kNeck], root_b = fb.pose.joints[kNeck];
        const Eigen::Vector3d root = (1 - wb) * (root_f + fix_f) + wb * (root_b + fix_b);
        const bool take_back = wb > 0.5;
        const std::optional<SkeletonState> forward_state = single ? pass_states_[g] : std::nullopt;
        if (take_back) {
          const int iterations = ff.iterations + fb.iterations;
          ff = fb;
          ff.iterations = iterations;
          ff.backward = true;
        }
        const Eigen::Vector3d shift = root - (take_back ? root_b : root_f);
        for (auto& j : ff.pose.joints) j += shift;
        if (!single) continue;
        if (take_back) {
          pass_states_[g] = back.pass_states_[b];
          pass_cv_[g] = back.pass_cv_[b];
        }
        pass_states_[g]->root += shift;
        if (opt_.leg_floor_margin_m > 0 && floor_height_) {
          const SkeletonState& other = take_back ? *forward_state : *back.pass_states_[b];
          ff.floor_legs = GraftLowerLegs(other, pass_cv_[g], &*pass_states_[g]);
          if (ff.floor_legs > 0) ff.pose = StatePose(*pass_states_[g], lengths_);
        }
        ff.residual_px = ResidualPx(pass_cv_[g], ff.pose);
        const auto& tf = pass_root_target_[g];
        const auto& tb = back.pass_root_target_[b];
        if (tf && tb) pass_root_target_[g] = Eigen::Vector3d((1 - wb) * (*tf + fix_f) + wb * (*tb + fix_b));
        else if (tf) pass_root_target_[g] = Eigen::Vector3d(*tf + (root - root_f));
        else if (tb) pass_root_target_[g] = Eigen::Vector3d(*tb + (root - root_b));
      }
      f = e;
    }
  }

  // The windowed smoother (FitOptions::smoother_window, ours). Blocks that end
  // before `from` (a resume's first changed frame) are the same as in the previous
  // fit, whose smoothed frames `frames` already holds: a block depends only on its
  // own frames and the smoothed frames before it. The other blocks start from the
  // per-frame pass's frames `pass_frames` (read only below `from`).
  void Smooth(std::vector<FitFrame>* frames, int from, const std::vector<FitFrame>& pass_frames) {
    const int nf = static_cast<int>(frames->size());
    const int k = opt_.smoother_window;
    std::vector<Projections> smoothed_px(nf);
    // Progress: one tick per frame >= from, given when the block holding it is done
    // (so a cancel lands within one block).
    int ticked = from;
    const auto tick_to = [&](int end) {
      for (; ticked < end; ++ticked)
        if (tick_ && !tick_()) throw FitCancelled{};
    };
    for (int a = 0; a < nf;) {
      if (!pass_states_[a]) {
        ++a;
        continue;
      }
      int b = a;
      while (b < nf && pass_states_[b]) ++b;  // run [a, b)
      for (int s0 = a; s0 < b; s0 += k) {
        const int e0 = std::min(b, s0 + k);
        // Unchanged: a full block, or one cut by a run end, before `from`. (A block
        // cut at e0 == from may have been longer in the previous fit.)
        if (e0 <= from && (e0 == s0 + k || e0 < from)) {
          for (int f = s0; f < e0; ++f) smoothed_px[f] = ProjectPose(cams_, (*frames)[f].pose);
          continue;
        }
        for (int f = s0; f < std::min(e0, from); ++f) (*frames)[f] = pass_frames[f];
        SmoothBlock(a, s0, e0, frames, &smoothed_px);
        tick_to(e0);
      }
      a = b;
    }
    tick_to(nf);
  }

  void SmoothBlock(int run_start, int s0, int e0, std::vector<FitFrame>* frames, std::vector<Projections>* spx) {
    const int n = e0 - s0;
    std::vector<std::shared_ptr<PoseFitModel>> models(n);
    std::vector<Projections> base_px(n);
    // The block's residual blocks: (cost, frames of the block it depends on).
    std::vector<std::pair<std::unique_ptr<ceres::CostFunction>, std::vector<int>>> terms;
    for (int i = 0; i < n; ++i) {
      const int f = s0 + i;
      auto m = std::make_shared<PoseFitModel>();
      m->SetBase(*pass_states_[f]);
      m->lengths = lengths_;
      m->cameras = cams_;
      models[i] = m;
      base_px[i] = ProjectPose(cams_, StatePose(*pass_states_[f], lengths_));
      if (!pass_cv_[f].empty())
        terms.emplace_back(std::make_unique<SkeletonProjectionAnalyticCost>(m, pass_cv_[f], shaping_),
                           std::vector<int>{i});
      terms.emplace_back(std::unique_ptr<ceres::CostFunction>(
                             DampingCost(opt_.smoother_damping_scale *
                                         DampingImageScale(*pass_states_[f], pass_cv_[f]))),
                         std::vector<int>{i});
      if (pass_root_target_[f]) {  // a single-view frame
        terms.emplace_back(std::make_unique<RootPriorCost>(*pass_root_target_[f] - pass_states_[f]->root,
                                                           opt_.single_view_root_weight),
                           std::vector<int>{i});
        if (auto floor = FloorCost(m, *pass_states_[f])) terms.emplace_back(std::move(floor), std::vector<int>{i});
      }
      if (auto facing = FacingTerm(m, pass_root_target_[f].has_value()))
        terms.emplace_back(std::move(facing), std::vector<int>{i});
      if (auto hips = HipSideTerm(m)) terms.emplace_back(std::move(hips), std::vector<int>{i});
    }
    const double scale = opt_.smoother_temporal_scale;
    for (int i = 0; i < n; ++i) {
      const int f = s0 + i;
      if (f - 1 < run_start || pass_cv_[f].empty()) continue;
      std::vector<TemporalSmoothingCost::Slot> slots;
      std::vector<int> blocks;
      for (int g = std::max(run_start, f - 2); g <= f; ++g) {
        TemporalSmoothingCost::Slot sl;
        if (g >= s0) {
          sl.model = models[g - s0];
          sl.px = base_px[g - s0];
          blocks.push_back(g - s0);
        } else {
          sl.px = (*spx)[g];
        }
        slots.push_back(std::move(sl));
      }
      std::vector<TemporalSmoothingCost::Entry> te;
      for (const ProjectionEntry& e : pass_cv_[f])  // eq. 7's temporal terms where observed
        te.push_back({e.camera, e.joint, psi_[e.camera][e.joint], scale * opt_.weight_mv, scale * opt_.weight_ac});
      terms.emplace_back(std::make_unique<TemporalSmoothingCost>(std::move(slots), std::move(te)), std::move(blocks));
    }
    std::vector<double> x(static_cast<size_t>(n) * kNumPoseParams, 0.0);  // increments from the pass's states
    bool usable = false;
    int iterations = 0;
    if (opt_.smoother_banded) {
      BandedProblem problem(n, kNumPoseParams);
      for (auto& t : terms) problem.AddResidualBlock(std::move(t.first), std::move(t.second));
      BandedLmOptions lo;
      lo.max_iterations = opt_.smoother_iterations;
      lo.function_tolerance = opt_.smoother_function_tolerance;
      lo.initial_trust_region_radius = opt_.smoother_initial_radius;
      const BandedLmSummary summary = SolveBandedLm(problem, lo, &x);
      usable = summary.usable;
      iterations = summary.iterations;
    } else {
      ceres::Problem problem;
      for (auto& t : terms) {
        std::vector<double*> blocks;
        for (int b : t.second) blocks.push_back(x.data() + static_cast<size_t>(b) * kNumPoseParams);
        problem.AddResidualBlock(t.first.release(), nullptr, blocks);
      }
      ceres::Solver::Options so =
          SolverOptions(ceres::SPARSE_NORMAL_CHOLESKY, opt_.smoother_iterations, opt_.smoother_function_tolerance);
      so.initial_trust_region_radius = opt_.smoother_initial_radius;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      usable = summary.IsSolutionUsable();
      iterations = static_cast<int>(summary.iterations.size());
    }
    for (int i = 0; i < n; ++i) {
      const int f = s0 + i;
      FitFrame& ff = (*frames)[f];
      SkeletonState st = ApplyIncrement(*pass_states_[f], x.data() + static_cast<size_t>(i) * kNumPoseParams);
      Pose3D pose = StatePose(st, lengths_);
      bool finite = usable;
      for (const auto& j : pose.joints) finite = finite && j.allFinite();
      if (finite) {
        ff.pose = pose;
        ff.iterations += iterations;
        ff.residual_px = ResidualPx(pass_cv_[f], pose);
      }
      (*spx)[f] = ProjectPose(cams_, ff.pose);
    }
  }

  // Bone lengths by maximum likelihood over a sample of frames (ours, not the
  // paper's): the poses of up to `refine_frames` two-view frames of the first pass
  // and the 17 lengths are solved together on their lambda_cv residuals, so the
  // lengths no longer carry the upward bias of lengths between noisy triangulated
  // points (E|a - b| > |E a - E b|). Starts from the trimmed means.
  bool RefineLengths(BoneLengths* bones) {
    std::vector<int> frames;
    for (size_t f = 0; f < solved_states_.size(); ++f)
      if (solved_states_[f] && solved_cv_[f].size() >= 8) frames.push_back(static_cast<int>(f));
    if (static_cast<int>(frames.size()) < opt_.refine_min_frames) return false;
    std::vector<int> pick;
    const int k = std::min<int>(opt_.refine_frames, static_cast<int>(frames.size()));
    for (int i = 0; i < k; ++i) pick.push_back(frames[(static_cast<long>(i) * frames.size()) / k]);

    std::array<double, kNumBones> lengths = lengths_;
    std::vector<std::array<double, kNumPoseParams>> xs(pick.size());
    for (auto& x : xs) x.fill(0.0);
    ceres::Problem problem;
    ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
    for (size_t i = 0; i < pick.size(); ++i) {
      auto model = std::make_shared<PoseFitModel>();
      model->SetBase(*solved_states_[pick[i]]);
      model->lengths = lengths_;
      model->cameras = cams_;
      problem.AddResidualBlock(SkeletonLengthsProjectionCost::Create(model, solved_cv_[pick[i]], shaping_), nullptr,
                               xs[i].data(), lengths.data());
      problem.AddResidualBlock(DampingCost(DampingImageScale(*solved_states_[pick[i]], solved_cv_[pick[i]])), nullptr,
                               xs[i].data());
      ordering->AddElementToGroup(xs[i].data(), 0);
    }
    ordering->AddElementToGroup(lengths.data(), 1);
    for (int b = 0; b < kNumBones; ++b) problem.SetParameterLowerBound(lengths.data(), b, 0.01);
    ceres::Solver::Options so = SolverOptions(ceres::DENSE_SCHUR, opt_.max_iterations, opt_.function_tolerance);
    so.linear_solver_ordering.reset(ordering);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) return false;
    for (int b = 0; b < kNumBones; ++b) {
      if (!std::isfinite(lengths[b])) return false;
      bones->bones[b].length_m = lengths[b];
      bones->bones[b].refined = true;
    }
    return true;
  }

  // Usable observations of this frame per rig camera (null where none / too few).
  std::vector<const Pose2D*> Views(const MultiViewPose2D& frame, int* num_views) const {
    std::vector<const Pose2D*> views(cams_.size(), nullptr);
    *num_views = 0;
    for (int c : inputs_) {
      if (c >= static_cast<int>(frame.size()) || !frame[c]) continue;
      if (frame[c]->NumPresent(0.0) == 0) continue;
      int n = 0;
      for (const auto& k : frame[c]->joints) n += Usable(k, opt_.min_confidence);
      if (n < opt_.min_joints_per_view) continue;
      views[c] = &*frame[c];
      ++*num_views;
    }
    return views;
  }

  // Whether the detection `obs` of swap group g fits the predicted projections
  // `pred` much better mirrored (2), as labelled (1), or cannot tell (0).
  int SwapVote(const Pose2D& obs, const std::array<Eigen::Vector2d, kNumJoints>& pred, const CameraProjector& cam,
               const std::array<int, 3>& g) const {
    const double cap = opt_.robust_loss_px > 0 ? 5 * opt_.robust_loss_px : 1e9;
    double direct = 0, mirrored = 0;
    int n = 0;
    for (int j : g) {
      if (j < 0) continue;
      const int m = kJointMirror[j];
      const Keypoint2D &kj = obs.joints[j], &km = obs.joints[m];
      if (!Usable(kj, opt_.min_confidence) || !Usable(km, opt_.min_confidence)) continue;
      direct += std::min(cap, cam.Difference(kj.px, pred[j]).norm()) +
                std::min(cap, cam.Difference(km.px, pred[m]).norm());
      mirrored += std::min(cap, cam.Difference(km.px, pred[j]).norm()) +
                  std::min(cap, cam.Difference(kj.px, pred[m]).norm());
      ++n;
    }
    if (n == 0) return 0;
    return mirrored < opt_.swap_ratio * direct ? 2 : 1;
  }

  // Un-swaps left/right limb groups that fit the predicted skeleton much better mirrored.
  Pose2D FixSwaps(const Pose2D& obs, const std::array<Eigen::Vector2d, kNumJoints>& pred,
                  const CameraProjector& cam, int* swapped, int* group_mask) const {
    Pose2D out = obs;
    for (size_t gi = 0; gi < kSwapGroups.size(); ++gi) {
      const auto& g = kSwapGroups[gi];
      if (SwapVote(obs, pred, cam, g) != 2) continue;
      *group_mask |= 1 << gi;
      for (int j : g) {
        if (j < 0) continue;
        std::swap(out.joints[j], out.joints[kJointMirror[j]]);
      }
      ++*swapped;
    }
    return out;
  }

  // Mirrors group g of the skeleton itself (FitOptions::mirror_skeleton): the bones
  // ending at the group's right joints exchange global rotations with their left
  // mirrors (the neck -> shoulder / hip bones included for the arm and leg groups),
  // so the right limb takes the left limb's place and vice versa.
  static void MirrorSkeletonGroup(SkeletonState* state, const std::array<int, 3>& g) {
    for (int j : g) {
      if (j < 0) continue;
      std::swap(state->bone_rotation[BoneOfJoint(j)], state->bone_rotation[BoneOfJoint(kJointMirror[j])]);
    }
  }

  // FitOptions' image-scale factor on the damping for a solve from `s` over `entries`
  // (the cameras with entries, else the input cameras).
  double DampingImageScale(const SkeletonState& s, const std::vector<ProjectionEntry>& entries) const {
    std::vector<int> cameras;
    for (const ProjectionEntry& e : entries)
      if (std::find(cameras.begin(), cameras.end(), e.camera) == cameras.end()) cameras.push_back(e.camera);
    if (cameras.empty()) cameras = inputs_;
    return panopose::DampingImageScale(cams_, cameras, s.root, opt_);
  }

  // The increment prior at this fit's exponent, times `scale`.
  ceres::CostFunction* DampingCost(double scale) const {
    const double k = scale * DampingExponentScale(opt_.s, opt_.damping_reference_px);
    return IncrementDampingCost::Create(k * opt_.damping_translation, k * opt_.damping_rotation);
  }

  // One LM solve of the increments from `start`; never returns a non-finite state.
  SkeletonState Solve(const SkeletonState& start, const std::vector<ProjectionEntry>& entries, int* iterations,
                      const std::optional<Eigen::Vector3d>& root_target = std::nullopt) const {
    auto model = std::make_shared<PoseFitModel>();
    model->SetBase(start);
    model->lengths = lengths_;
    model->cameras = cams_;
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    if (!entries.empty())
      costs.emplace_back(opt_.analytic_jacobian
                             ? static_cast<ceres::CostFunction*>(new SkeletonProjectionAnalyticCost(model, entries, shaping_))
                             : SkeletonProjectionCost::Create(model, entries, shaping_));
    costs.emplace_back(DampingCost(DampingImageScale(start, entries)));
    if (root_target) {  // a single-view frame
      costs.emplace_back(new RootPriorCost(*root_target - start.root, opt_.single_view_root_weight));
      if (auto floor = FloorCost(model, start)) costs.push_back(std::move(floor));
    }
    if (auto facing = FacingTerm(model, root_target.has_value())) costs.push_back(std::move(facing));
    if (auto hips = HipSideTerm(model)) costs.push_back(std::move(hips));
    std::vector<double> x(kNumPoseParams, 0.0);
    if (opt_.per_frame_banded) {
      BandedProblem problem(1, kNumPoseParams);
      for (auto& c : costs) problem.AddResidualBlock(std::move(c), {0});
      BandedLmOptions lo;
      lo.max_iterations = opt_.max_iterations;
      lo.function_tolerance = opt_.function_tolerance;
      const BandedLmSummary summary = SolveBandedLm(problem, lo, &x);
      *iterations = summary.iterations + 1;  // counted as Ceres does: the start is iteration 0
    } else {
      ceres::Problem problem;
      for (auto& c : costs) problem.AddResidualBlock(c.release(), nullptr, x.data());
      const ceres::Solver::Options so = SolverOptions(
          opt_.normal_cholesky ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_QR, opt_.max_iterations,
          opt_.function_tolerance);
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      *iterations = static_cast<int>(summary.iterations.size());
    }
    const SkeletonState solved = ApplyIncrement(start, x.data());
    const Pose3D pose = StatePose(solved, lengths_);
    for (const auto& j : pose.joints)
      if (!j.allFinite()) return start;  // never NaN: keep the start skeleton
    return solved;
  }

  // Median distance (metres) of `pose` to the naive triangulation of frame f over its
  // triangulated joints, and the median expected error of those joints
  // (sqrt(rss / dof * noise_factor)); -1 when fewer than min_init_joints.
  double MedianNaiveDistance(int f, const Pose3D& pose, double* expected) const {
    std::vector<double> d, e;
    const NaiveTriangulationResult& t = tri_[f];
    for (int j = 0; j < kNumJoints; ++j) {
      if (!t.pose.valid[j]) continue;
      d.push_back((pose.joints[j] - t.pose.joints[j]).norm());
      e.push_back(t.dof[j] > 0 ? std::sqrt(t.rss[j] / t.dof[j] * t.noise_factor[j]) : 0.0);
    }
    if (static_cast<int>(d.size()) < opt_.min_init_joints) return -1;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    *expected = e[e.size() / 2];
    return d[d.size() / 2];
  }

  // FitOptions::single_view_floor_weight: the ankle of `base` nearer the floor held at
  // the person's floor height; null when off or no height is known.
  std::unique_ptr<ceres::CostFunction> FloorCost(const std::shared_ptr<PoseFitModel>& model,
                                                 const SkeletonState& base) const {
    if (opt_.single_view_floor_weight <= 0 || !floor_height_) return nullptr;
    const Pose3D pose = StatePose(base, lengths_);
    const int joint = pose.joints[kRAnkle].z() <= pose.joints[kLAnkle].z() ? kRAnkle : kLAnkle;
    return std::unique_ptr<ceres::CostFunction>(
        FloorContactCost::Create(model, joint, *floor_height_, opt_.single_view_floor_weight));
  }

  // FitOptions::facing_weight: the nose held in front of the shoulder line, in a
  // single-view frame (`single_view`) or, with facing_all_frames, in every frame;
  // null when off.
  std::unique_ptr<ceres::CostFunction> FacingTerm(const std::shared_ptr<PoseFitModel>& model,
                                                  bool single_view) const {
    if (opt_.facing_weight <= 0 || !(single_view || opt_.facing_all_frames)) return nullptr;
    return std::unique_ptr<ceres::CostFunction>(FacingCost::Create(model, opt_.facing_margin_m, opt_.facing_weight));
  }

  // FitOptions::hip_side_weight: the hips on their own sides of the shoulder line, in
  // every frame; null when off.
  std::unique_ptr<ceres::CostFunction> HipSideTerm(const std::shared_ptr<PoseFitModel>& model) const {
    if (opt_.hip_side_weight <= 0) return nullptr;
    return std::unique_ptr<ceres::CostFunction>(
        HipSideCost::Create(model, opt_.hip_side_margin_m, opt_.hip_side_weight));
  }

  // Root target of a single-view frame: the last two-view root moved on by the
  // velocity over the last `anchor_window` two-view frames.
  // With FitOptions::single_view_floor_depth_sd, its depth from camera `cam` is
  // blended with the floor's (FloorDepth).
  // `rebase` (optional) receives the floor rebase's shift (FloorRebase).
  std::optional<Eigen::Vector3d> AnchorTarget(int f, int cam, const Pose2D* view, double* rebase = nullptr) const {
    if (two_view_roots_.empty() || opt_.single_view_root_weight <= 0) return std::nullopt;
    const int fa = two_view_roots_.back().first;
    const Eigen::Vector3d target = Extrapolated(f);
    if (opt_.single_view_floor_depth_sd <= 0 || !view) return target;
    // Depth along the camera's ray to the target: extrapolated (sd grows with the
    // frames since the last two-view one) and from the floor.
    const Eigen::Vector3d c = rig_.cameras[static_cast<size_t>(cam)].position;
    const double rho0 = (target - c).norm();
    if (rho0 < 1e-6) return target;
    const Eigen::Vector3d u = (target - c) / rho0;
    const double shift = FloorRebase(f, cam);
    if (rebase) *rebase = shift;
    const double rho_e = rho0 + shift;
    if (rho_e < 1e-6) return target;
    const std::optional<double> rho_f = FloorRange(cam, *view, u);
    if (!rho_f) return shift == 0 ? target : Eigen::Vector3d(c + u * rho_e);  // unmoved: exactly the extrapolation
    const double se = opt_.single_view_velocity_sd * (f - fa), sf = opt_.single_view_floor_depth_sd;
    const double wf = se * se / (se * se + sf * sf);
    return Eigen::Vector3d(c + u * ((1 - wf) * rho_e + wf * *rho_f));
  }

  // The root target's extrapolation (AnchorTarget, without the floor) at frame f.
  Eigen::Vector3d Extrapolated(int f) const {
    const auto& [fa, ra] = two_view_roots_.back();
    const Eigen::Vector3d v = TwoViewVelocity().value_or(Eigen::Vector3d::Zero());
    Eigen::Vector3d target = ra;
    double k = 1;
    for (int i = fa; i < f; ++i) k *= opt_.single_view_velocity_decay, target += k * v;
    return target;
  }

  // FitOptions::single_view_floor_rebase_m: the shift along camera `cam`'s ray that
  // the floor depths of the latest single-view frames (fa, f] of this run ask of the
  // extrapolation; 0 when off, too few, or within the ramp's lower half.
  double FloorRebase(int f, int cam) const {
    const double g = opt_.single_view_floor_rebase_m;
    const int window = opt_.single_view_floor_rebase_frames;
    if (g <= 0 || window <= 0 || two_view_roots_.empty()) return 0;
    const int fa = two_view_roots_.back().first;
    const Eigen::Vector3d c = rig_.cameras[static_cast<size_t>(cam)].position;
    std::vector<double> d;
    for (int i = f; i > fa && static_cast<int>(d.size()) < window; --i) {
      if (i < 0 || i >= static_cast<int>(person_.frames.size())) continue;
      int n = 0;
      const std::vector<const Pose2D*> views = Views(person_.frames[static_cast<size_t>(i)], &n);
      if (n != 1 || !views[static_cast<size_t>(cam)]) continue;
      const Eigen::Vector3d t = Extrapolated(i);
      const double rho = (t - c).norm();
      if (rho < 1e-6) continue;
      if (const std::optional<double> rf = FloorRange(cam, *views[static_cast<size_t>(cam)], (t - c) / rho))
        d.push_back(*rf - rho);
    }
    if (2 * static_cast<int>(d.size()) < window) return 0;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const double m = d[d.size() / 2];
    const double w = std::clamp((std::abs(m) - 0.5 * g) / (0.5 * g), 0.0, 1.0);
    return w * m;
  }

  // The distance along the unit direction `u` from camera `cam` to the point over the
  // floor depth (FloorDepth / the horizontal part of u); nullopt without a floor depth
  // or for a direction within 60 degrees of the vertical (horizontal part < 0.5).
  std::optional<double> FloorRange(int cam, const Pose2D& view, const Eigen::Vector3d& u) const {
    const double horizontal = u.head<2>().norm();
    const std::optional<double> d = FloorDepth(cam, view);
    if (!d || horizontal < 0.5) return std::nullopt;
    return *d / horizontal;
  }

  // FitOptions::monocular_start: whether some frame shows the person to two or more
  // cameras well enough for InitialState (then the usual two-view start, and the
  // lead-in, serve).
  bool AnyTwoViewStart() const {
    for (size_t f = 0; f < person_.frames.size(); ++f) {
      int n = 0;
      Views(person_.frames[f], &n);
      SkeletonState s;
      if (n >= 2 && InitialState(tri_[f].pose, opt_.min_init_joints, &s)) return true;
    }
    return false;
  }

  // The point over the floor depth (FloorDepth) on camera `cam`'s ray through the
  // view's neck keypoint (else the mean of the rays through both shoulders: COCO's
  // neck is their midpoint); nullopt without a floor depth, a neck or a ray within 60
  // degrees of the horizontal.
  std::optional<Eigen::Vector3d> MonocularNeck(int cam, const Pose2D& view) const {
    const RigCamera& camera = rig_.cameras[static_cast<size_t>(cam)];
    std::optional<Ray> ray;
    if (Usable(view.joints[kNeck], opt_.min_confidence)) {
      ray = camera.PixelRay(view.joints[kNeck].px);
    } else if (Usable(view.joints[kRShoulder], opt_.min_confidence) &&
               Usable(view.joints[kLShoulder], opt_.min_confidence)) {
      const std::optional<Ray> r = camera.PixelRay(view.joints[kRShoulder].px);
      const std::optional<Ray> l = camera.PixelRay(view.joints[kLShoulder].px);
      if (r && l && (r->direction + l->direction).norm() > 1e-6)
        ray = Ray{r->origin, (r->direction + l->direction).normalized()};
    }
    if (!ray) return std::nullopt;
    const std::optional<double> rho = FloorRange(cam, view, ray->direction);
    if (!rho) return std::nullopt;
    return Eigen::Vector3d(ray->origin + ray->direction * *rho);
  }

  // MonocularNeck of every single-view frame that has one.
  std::vector<Eigen::Vector3d> MonocularNecks() const {
    std::vector<Eigen::Vector3d> out;
    for (const MultiViewPose2D& frame : person_.frames) {
      int n = 0;
      const std::vector<const Pose2D*> views = Views(frame, &n);
      if (n != 1) continue;
      for (int c : inputs_)
        if (views[c])
          if (const std::optional<Eigen::Vector3d> p = MonocularNeck(c, *views[c])) out.push_back(*p);
    }
    return out;
  }

  // A start from one camera: the neutral skeleton with its neck at MonocularNeck,
  // facing the camera (FitOne tries the other quarter turns).
  bool MonocularInitialState(int cam, const Pose2D& view, SkeletonState* state) const {
    const std::optional<Eigen::Vector3d> root = MonocularNeck(cam, view);
    if (!root) return false;
    Eigen::Vector3d forward = rig_.cameras[static_cast<size_t>(cam)].position - *root;
    forward.z() = 0;
    if (forward.norm() < 1e-6) return false;
    forward.normalize();
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    Eigen::Matrix3d body;
    body.col(0) = forward;
    body.col(1) = up.cross(forward);
    body.col(2) = up;
    std::array<Eigen::Vector3d, kNumBones> dirs;
    for (int b = 0; b < kNumBones; ++b) dirs[b] = body * NeutralDirection(b);
    *state = StateFromDirections(*root, body, dirs);
    return true;
  }

  // The root target of a monocular frame: the floor depth along the camera's ray to
  // the start's root; the start's root itself without a floor depth (the depth held).
  // (A gate against ankle outliers, dropping floor depths more than 3 or 4
  // single_view_floor_depth_sd from the start's, was mixed: docs/fitting.md.)
  Eigen::Vector3d MonocularTarget(int cam, const Pose2D& view, const SkeletonState& start) const {
    const Eigen::Vector3d c = rig_.cameras[static_cast<size_t>(cam)].position;
    const double rho = (start.root - c).norm();
    if (rho < 1e-6) return start.root;
    const Eigen::Vector3d u = (start.root - c) / rho;
    const std::optional<double> rho_f = FloorRange(cam, view, u);
    return rho_f ? Eigen::Vector3d(c + u * *rho_f) : start.root;
  }

  // The apparent height (FitOptions::monocular_start): the median of the `necks`'
  // heights above the floor (MonocularNecks), over the skeleton's standing neck
  // height above its ankles (NeutralDirection, both legs averaged); clamped to
  // [0.75, 1.3]; nullopt without necks. No allowance for the gait: on the
  // people two cameras see (their lengths from the data) the same ratio is 0.96-1.06,
  // median 1.00 (docs/fitting.md "One camera only").
  std::optional<double> ApparentHeightScale(const std::vector<Eigen::Vector3d>& necks) const {
    if (!floor_height_) return std::nullopt;
    std::vector<double> h;
    for (const Eigen::Vector3d& p : necks) h.push_back(p.z() - *floor_height_);
    if (h.empty()) return std::nullopt;
    std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
    double standing = 0;
    for (int j : {kRHip, kRKnee, kRAnkle, kLHip, kLKnee, kLAnkle}) {
      const int b = BoneOfJoint(j);
      standing -= 0.5 * lengths_[b] * NeutralDirection(b).z();
    }
    if (standing <= 0) return std::nullopt;
    return std::clamp(h[h.size() / 2] / standing, 0.75, 1.3);
  }

  // Horizontal distance from camera `cam` to where its ray through the nearer of the
  // view's detected ankles meets the person's floor (FloorHeight); nullopt without a
  // floor height, a usable ankle, or a ray at least 5 degrees below the horizon. A
  // raised foot's ray meets the floor beyond the foot, so the nearer point is the
  // planted foot's; an upright person's neck stands over the feet.
  std::optional<double> FloorDepth(int cam, const Pose2D& view) const {
    if (!floor_height_) return std::nullopt;
    std::optional<double> best;
    for (int j : {kRAnkle, kLAnkle}) {
      if (!Usable(view.joints[j], opt_.min_confidence)) continue;
      const std::optional<Ray> ray = rig_.cameras[static_cast<size_t>(cam)].PixelRay(view.joints[j].px);
      if (!ray || ray->direction.z() > -std::sin(DegToRad(5.0))) continue;
      const double t = (*floor_height_ - ray->origin.z()) / ray->direction.z();
      if (t <= 0) continue;
      const double d = t * ray->direction.head<2>().norm();
      if (!best || d < *best) best = d;
    }
    return best;
  }

  // The root velocity (per frame) over the last two-view frames: from the oldest kept
  // two-view root >= 3 and <= anchor_window frames before the newest; nullopt when none.
  std::optional<Eigen::Vector3d> TwoViewVelocity() const {
    if (two_view_roots_.empty()) return std::nullopt;
    const auto& [fa, ra] = two_view_roots_.back();
    for (const auto& [fb, rb] : two_view_roots_)
      if (fa - fb <= opt_.anchor_window && fa - fb >= 3) return Eigen::Vector3d((ra - rb) / (fa - fb));
    return std::nullopt;
  }

  // For s = 2 the plain (non-robust) lambda_mv and lambda_ac entries of one
  // (camera, joint) are one quadratic: w1 |r - t1|^2 + w2 |r - t2|^2 =
  // (w1 + w2) |r - (w1 t1 + w2 t2) / (w1 + w2)|^2 + const, so they are merged into
  // one residual (same minimiser, same Jacobian of the cost; fewer rows to solve).
  std::vector<ProjectionEntry> MergeTemporal(const std::vector<ProjectionEntry>& entries,
                                             const std::vector<int>& kind) const {
    if (opt_.s != 2.0 || !opt_.merge_temporal) return entries;
    std::vector<ProjectionEntry> solve_entries;
    std::vector<int> slot(cams_.size() * kNumJoints, -1);
    for (size_t i = 0; i < entries.size(); ++i) {
      const ProjectionEntry& e = entries[i];
      if (kind[i] == 0) {
        solve_entries.push_back(e);
        continue;
      }
      int& k = slot[static_cast<size_t>(e.camera) * kNumJoints + e.joint];
      if (k < 0) {
        k = static_cast<int>(solve_entries.size());
        solve_entries.push_back(e);
        continue;
      }
      ProjectionEntry& m = solve_entries[k];
      // Unwrap the second target next to the first (360 seam) before averaging.
      const Eigen::Vector2d t = m.target + cams_[e.camera].Difference(e.target, m.target);
      m.target = (m.weight * m.target + e.weight * t) / (m.weight + e.weight);
      m.weight += e.weight;
    }
    return solve_entries;
  }

  // Eq. 7's entries of a frame: lambda_cv of `used`, lambda_mv / lambda_ac of the
  // previous projections; `mirror_mask` (swap groups) takes each temporal target of
  // a group joint from its mirror joint (the skeleton's group was mirrored).
  void BuildEntries(const std::vector<const Pose2D*>& views, const std::vector<Pose2D>& used, bool fresh,
                    int mirror_mask, std::vector<ProjectionEntry>* entries, std::vector<int>* kind) const {
    std::array<int, kNumJoints> src;
    for (int j = 0; j < kNumJoints; ++j) src[j] = j;
    for (size_t gi = 0; gi < kSwapGroups.size(); ++gi)
      if (mirror_mask >> gi & 1)
        for (int j : kSwapGroups[gi])
          if (j >= 0) src[j] = kJointMirror[j], src[kJointMirror[j]] = j;
    for (int c : inputs_) {
      if (!views[c] || opt_.weight_cv <= 0) continue;
      for (int j = 0; j < kNumJoints; ++j) {
        const Keypoint2D& k = used[c].joints[j];
        if (!Usable(k, opt_.min_confidence)) continue;
        entries->push_back({c, j, k.px, opt_.weight_cv * k.confidence, true});
        kind->push_back(0);
      }
    }
    if (fresh) return;
    std::array<bool, kNumJoints> seen_somewhere{};
    int num_views = 0;
    for (int c : inputs_) num_views += views[c] != nullptr;
    for (int c : inputs_)
      if (views[c] && num_views >= opt_.limb_ac_min_views)
        for (int j = 0; j < kNumJoints; ++j)
          seen_somewhere[j] = seen_somewhere[j] || Usable(used[c].joints[j], opt_.min_confidence);
    for (int c : inputs_)
      for (int j = 0; j < kNumJoints; ++j) {
        const int o = src[j];
        const bool observed = views[c] && Usable(used[c].joints[j], opt_.min_confidence);
        const bool limb = j == kRElbow || j == kLElbow || j == kRWrist || j == kLWrist || j == kRKnee ||
                          j == kLKnee || j == kRAnkle || j == kLAnkle;
        const bool limb_ac = opt_.limb_ac_other_cameras && limb && seen_somewhere[j];
        const bool mv_here = observed || opt_.unobserved_temporal == UnobservedTemporal::kBoth;
        const bool ac_here = observed || limb_ac || opt_.unobserved_temporal != UnobservedTemporal::kNone;
        if (prev_.valid && opt_.weight_mv > 0 && mv_here) {
          entries->push_back({c, j, MotionTarget(prev_.proj[c][o], psi_[c][o]), opt_.weight_mv, false});
          kind->push_back(1);
        }
        if (prev_.valid && prev2_.valid && opt_.weight_ac > 0 && ac_here) {
          entries->push_back(
              {c, j, AccelerationTarget(cams_[c], prev2_.proj[c][o], prev_.proj[c][o]),
               observed ? opt_.weight_ac : opt_.weight_ac * opt_.limb_ac_scale, false});
          kind->push_back(2);
        }
      }
  }

  // Eq. 7's literal sums (cost units of the solve) at `pose` over `score` entries.
  double ScoreCost(const std::vector<ProjectionEntry>& score, const Pose3D& pose) const {
    double total = 0;
    for (const ProjectionEntry& e : score) {
      Eigen::Vector2d px;
      cams_[e.camera].ProjectPoint(pose.joints[e.joint], &px);
      const Eigen::Vector2d d = cams_[e.camera].Difference(e.target, px);
      double r[2] = {d.x(), d.y()};
      ResidualShaping sh = shaping_;
      if (!e.robust) sh.robust_px = 0;
      sh.Apply(e.weight, r);
      total += r[0] * r[0] + r[1] * r[1];
    }
    return total;
  }

  // Points bone b of `state` along `dir` (unit, world); its descendants keep their
  // global rotations and move with it.
  static void PointBone(SkeletonState* state, int b, const Eigen::Vector3d& dir) {
    const Eigen::Vector3d cur = state->bone_rotation[b].col(0);
    const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(cur, dir).toRotationMatrix();
    state->bone_rotation[b] = r * state->bone_rotation[b];
  }

  // Directions from `from` to the intersections of the ray of camera c through
  // `through` with the sphere of radius `length` about `from` (both roots; the
  // closest point twice when the ray misses the sphere).
  std::array<Eigen::Vector3d, 2> RayBranches(int c, const Eigen::Vector3d& through, const Eigen::Vector3d& from,
                                             double length) const {
    const Eigen::Vector3d o = cams_[c].position;
    const Eigen::Vector3d u = (through - o).normalized();
    const Eigen::Vector3d q = from - o;
    const double m = u.dot(q);
    const double disc = m * m - (q.squaredNorm() - length * length);
    const double h = disc > 0 ? std::sqrt(disc) : 0.0;
    std::array<Eigen::Vector3d, 2> out;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d p = o + (m + (i == 0 ? -h : h)) * u;
      const Eigen::Vector3d d = p - from;
      out[i] = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    }
    return out;
  }

  // The branch check (FitOptions::branch_check). `observers[j]`: the input cameras
  // observing joint j in this frame. Per limb (upper arm + forearm, thigh + shin),
  // every bone whose child is seen by exactly one camera takes either intersection
  // of that camera's ray through the child with the bone's sphere about its
  // (possibly moved) parent: up to 4 candidates per limb, each keeping its
  // single-view joints on their rays. (Chains from the neck, with the shoulder /
  // hip bones free too, measured worse: docs/fitting.md.) Returns the number of
  // limbs changed.
  int ResolveBranches(const std::vector<std::vector<int>>& observers, const std::vector<ProjectionEntry>& score,
                      const std::vector<ProjectionEntry>& solve_entries,
                      const std::optional<Eigen::Vector3d>& root_target, SkeletonState* solved, int* iterations) {
    static constexpr std::array<std::array<int, 3>, 4> kChains = {
        {{-1, kRElbow, kRWrist}, {-1, kLElbow, kLWrist}, {-1, kRKnee, kRAnkle}, {-1, kLKnee, kLAnkle}}};
    SkeletonState best = *solved;
    double best_cost = ScoreCost(score, StatePose(best, lengths_));
    const double start_cost = best_cost;
    int flips = 0;
    for (const auto& chain : kChains) {
      std::array<int, 3> free{};
      int n = 0;
      for (int k = 0; k < 3; ++k) n += free[k] = chain[k] >= 0 && observers[chain[k]].size() == 1;
      if (n == 0) continue;
      const Pose3D pose = StatePose(best, lengths_);  // the rays pass through these joints
      SkeletonState chain_best = best;
      double chain_cost = best_cost;
      for (int mask = 0; mask < 8; ++mask) {
        bool skip = false;
        for (int k = 0; k < 3; ++k) skip = skip || (!free[k] && (mask >> k & 1));
        if (skip) continue;
        SkeletonState cand = best;
        for (int k = 0; k < 3; ++k) {
          if (!free[k]) continue;
          const int b = BoneOfJoint(chain[k]);
          const Pose3D cp = StatePose(cand, lengths_);
          const auto br = RayBranches(observers[chain[k]][0], pose.joints[chain[k]], cp.joints[kBones[b].parent],
                                      lengths_[b]);
          // Bit k set: the root farther from the bone's current direction (the mirror).
          const Eigen::Vector3d cur = best.bone_rotation[b].col(0);
          const bool first_near = (br[0] - cur).norm() <= (br[1] - cur).norm();
          PointBone(&cand, b, (mask >> k & 1) == first_near ? br[1] : br[0]);
        }
        const double cost = ScoreCost(score, StatePose(cand, lengths_));
        if (cost < chain_cost) chain_cost = cost, chain_best = cand;
      }
      if (chain_cost < best_cost) {
        best = chain_best;
        best_cost = chain_cost;
        ++flips;
      }
    }
    if (flips == 0) return 0;
    int it = 0;
    const SkeletonState polished = Solve(best, solve_entries, &it, root_target);
    *iterations += it;
    const double polished_cost = ScoreCost(score, StatePose(polished, lengths_));
    if (polished_cost >= start_cost) return 0;
    *solved = polished;
    return flips;
  }

  // One solve of a frame: the detections as used (after any swap fixes), the eq. 7
  // entries built from them (mirror_mask: BuildEntries'), and the solution from `start`
  // (its LM iterations added to *iterations).
  struct Hypothesis {
    std::vector<Pose2D> used;
    std::vector<ProjectionEntry> entries;
    std::vector<int> kind;  // 0 cv, 1 mv, 2 ac (parallel to entries)
    std::vector<ProjectionEntry> solve_entries;  // MergeTemporal(entries, kind)
    SkeletonState solved;
  };

  Hypothesis SolveHypothesis(const SkeletonState& start, std::vector<Pose2D> used,
                             const std::vector<const Pose2D*>& views, bool fresh, int mirror_mask,
                             const std::optional<Eigen::Vector3d>& root_target, int* iterations) const {
    Hypothesis h;
    h.used = std::move(used);
    BuildEntries(views, h.used, fresh, mirror_mask, &h.entries, &h.kind);
    h.solve_entries = MergeTemporal(h.entries, h.kind);
    int it = 0;
    h.solved = Solve(start, h.solve_entries, &it, root_target);
    *iterations += it;
    return h;
  }

  // Eq. 7's cost of a hypothesis at its solution (what the hypotheses compete on).
  double HypothesisCost(const Hypothesis& h) const { return ScoreCost(h.entries, StatePose(h.solved, lengths_)); }

  // The angle (radians, about +z) from the shoulder line of `state` to that of the
  // naive triangulation `tri`, both projected on the floor; 0 when `tri` lacks a
  // shoulder, when its shoulders are implausibly close or far apart (under half or
  // over twice the skeleton's shoulder width), or when the skeleton's own shoulder
  // line is nearly vertical (under a quarter of that width on the floor).
  double TurnToNaive(const SkeletonState& state, const Pose3D& tri) const {
    if (!tri.valid[kRShoulder] || !tri.valid[kLShoulder]) return 0.0;
    const Pose3D pose = StatePose(state, lengths_);
    const Eigen::Vector2d a = (pose.joints[kLShoulder] - pose.joints[kRShoulder]).head<2>();
    const Eigen::Vector2d b = (tri.joints[kLShoulder] - tri.joints[kRShoulder]).head<2>();
    const double width = lengths_[BoneOfJoint(kRShoulder)] + lengths_[BoneOfJoint(kLShoulder)];
    if (a.norm() < 0.25 * width || b.norm() < 0.5 * width || b.norm() > 2.0 * width) return 0.0;
    return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }

  // `state` turned by `angle` about the vertical through its neck.
  static SkeletonState TurnedAboutNeck(const SkeletonState& state, double angle) {
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    SkeletonState out = state;
    out.root_rotation = rz * state.root_rotation;
    for (auto& r : out.bone_rotation) r = rz * r;
    return out;
  }

  // Median pixel distance of the lambda_cv entries at `pose` (0 when none).
  double MedianCvResidual(const std::vector<ProjectionEntry>& entries, const std::vector<int>& kind,
                          const Pose3D& pose) const {
    std::vector<double> d;
    for (size_t i = 0; i < entries.size(); ++i) {
      if (kind[i] != 0) continue;
      Eigen::Vector2d px;
      cams_[entries[i].camera].ProjectPoint(pose.joints[entries[i].joint], &px);
      d.push_back(cams_[entries[i].camera].Difference(entries[i].target, px).norm());
    }
    if (d.empty()) return 0;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
  }

  void FitOne(int frame_index, const MultiViewPose2D& frame, const Pose3D& tri, FitFrame* ff) {
    ff->residual_px.fill(-1.0);
    int num_views = 0;
    std::vector<const Pose2D*> views = Views(frame, &num_views);
    ff->num_views = num_views;

    const bool restart = !initialised_ || frames_unseen_ > opt_.reinit_after_frames;
    bool fresh = false;
    if (restart && num_views >= 2) {
      SkeletonState init;
      if (InitialState(tri, opt_.min_init_joints, &init)) {
        state_ = init;
        initialised_ = true;
        fresh = true;
        prev_ = prev2_ = FrameHistory{};
      }
    }
    int seeing = -1;  // the one camera of a single-view frame
    for (int c : inputs_)
      if (views[c]) seeing = c;
    if (restart && !fresh && monocular_ && num_views == 1) {
      SkeletonState init;
      if (MonocularInitialState(seeing, *views[seeing], &init)) {
        state_ = init;
        initialised_ = true;
        fresh = true;
        prev_ = prev2_ = FrameHistory{};
      }
    }
    if (!initialised_) {
      ff->status = FitStatus::kMissing;
      ff->pose = Pose3D{};
      frames_unseen_++;
      return;
    }
    if (num_views == 0) {
      Coast(ff);
      return;
    }

    // Start: the previous skeleton, moved by the root velocity.
    SkeletonState start = state_;
    if (!fresh && opt_.constant_velocity_init && prev_.valid && prev2_.valid)
      start.root += prev_.root - prev2_.root;

    const Projections pred = ProjectPose(cams_, StatePose(start, lengths_));

    std::vector<Pose2D> used0(cams_.size());
    int swap_mask = 0;  // swap groups un-swapped in some camera
    for (int c : inputs_) {
      if (!views[c]) continue;
      used0[c] = opt_.swap_check && !fresh ? FixSwaps(*views[c], pred[c], cams_[c], &ff->swapped_groups, &swap_mask)
                                           : *views[c];
    }
    int iterations = 0;
    std::optional<Eigen::Vector3d> root_target;
    if (num_views == 1 && monocular_)
      root_target = MonocularTarget(seeing, *views[seeing], start);
    else if (num_views == 1 && !fresh)
      root_target = AnchorTarget(frame_index, seeing, views[seeing], &ff->floor_rebase_m);
    Hypothesis best = SolveHypothesis(start, std::move(used0), views, fresh, 0, root_target, &iterations);
    // FitOptions::monocular_start: one camera cannot tell which way the person faces
    // at the start; the four quarter turns about the neck compete on eq. 7's cost.
    if (fresh && monocular_ && num_views == 1) {
      for (int k = 1; k < 4; ++k) {
        const SkeletonState start_k = TurnedAboutNeck(start, k * 0.5 * kPi);
        std::vector<Pose2D> used_k(cams_.size());
        used_k[seeing] = *views[seeing];
        Hypothesis h = SolveHypothesis(start_k, std::move(used_k), views, fresh, 0, root_target, &iterations);
        if (HypothesisCost(h) < HypothesisCost(best)) best = std::move(h);
      }
    }
    // Mirrored-skeleton hypothesis (FitOptions::mirror_skeleton): when the swap
    // check un-swapped a group in some camera, the skeleton may be the one that is
    // mirrored (a fast turn); solve again with the skeleton's groups mirrored and
    // the detections as labelled, and keep whichever has the lower eq. 7 cost.
    if (opt_.mirror_skeleton && swap_mask != 0 && !fresh && num_views >= opt_.mirror_min_views) {
      SkeletonState start_b = start;
      for (size_t gi = 0; gi < kSwapGroups.size(); ++gi)
        if (swap_mask >> gi & 1) MirrorSkeletonGroup(&start_b, kSwapGroups[gi]);
      std::vector<Pose2D> used_b(cams_.size());
      for (int c : inputs_)
        if (views[c]) used_b[c] = *views[c];
      Hypothesis b = SolveHypothesis(start_b, std::move(used_b), views, fresh, swap_mask, root_target, &iterations);
      if (HypothesisCost(b) < opt_.mirror_cost_ratio * HypothesisCost(best)) {
        best = std::move(b);
        for (int g = 0; g < 3; ++g) ff->mirrored_groups += swap_mask >> g & 1;
        ff->swapped_groups = 0;
      }
    }
    // Turn hypothesis (FitOptions::turn_check): when this frame's naive triangulation
    // of the shoulders faces more than turn_min_deg away from the start skeleton's
    // shoulders (a turn faster than the temporal terms let the solve follow), solve
    // again from the start turned about the vertical through the neck by that angle,
    // swap check against the turned prediction, and keep whichever has the lower
    // eq. 7 cost.
    if (opt_.turn_check && !fresh && num_views >= 2) {
      const double turn = TurnToNaive(start, tri);
      if (std::fabs(turn) > DegToRad(opt_.turn_min_deg)) {
        const SkeletonState start_t = TurnedAboutNeck(start, turn);
        const Projections pred_t = ProjectPose(cams_, StatePose(start_t, lengths_));
        std::vector<Pose2D> used_t(cams_.size());
        int swapped_t = 0, mask_t = 0;
        for (int c : inputs_)
          if (views[c])
            used_t[c] = opt_.swap_check ? FixSwaps(*views[c], pred_t[c], cams_[c], &swapped_t, &mask_t) : *views[c];
        Hypothesis t = SolveHypothesis(start_t, std::move(used_t), views, fresh, 0, root_target, &iterations);
        if (HypothesisCost(t) < HypothesisCost(best)) {
          best = std::move(t);
          ff->swapped_groups = swapped_t;
          ff->mirrored_groups = 0;
          ff->turned = true;
        }
      }
    }
    SkeletonState& solved = best.solved;
    const std::vector<ProjectionEntry>& entries = best.entries;
    const std::vector<int>& kind = best.kind;
    const std::vector<ProjectionEntry>& solve_entries = best.solve_entries;
    const std::vector<Pose2D>& used = best.used;
    if (opt_.branch_check && !fresh) {
      std::vector<std::vector<int>> observers(kNumJoints);
      for (int c : inputs_)
        if (views[c])
          for (int j = 0; j < kNumJoints; ++j)
            if (Usable(used[c].joints[j], opt_.min_confidence)) observers[j].push_back(c);
      // Scored with eq. 7's sums over every input camera and joint (the paper's
      // literal lambda_mv / lambda_ac), whatever `unobserved_temporal` solves with.
      std::vector<ProjectionEntry> score;
      for (size_t i = 0; i < entries.size(); ++i)
        if (kind[i] == 0) score.push_back(entries[i]);
      for (int c : inputs_)
        for (int j = 0; j < kNumJoints; ++j) {
          if (prev_.valid && opt_.weight_mv > 0)
            score.push_back({c, j, MotionTarget(prev_.proj[c][j], psi_[c][j]), opt_.weight_mv, false});
          if (prev_.valid && prev2_.valid && opt_.weight_ac > 0)
            score.push_back(
                {c, j, AccelerationTarget(cams_[c], prev2_.proj[c][j], prev_.proj[c][j]), opt_.weight_ac, false});
        }
      ff->branch_flips = ResolveBranches(observers, score, solve_entries, root_target, &solved, &iterations);
    }
    ff->iterations = iterations;
    Pose3D pose = StatePose(solved, lengths_);

    // Divergence guard (ours): a two-view frame whose median lambda_cv residual is
    // above `restart_residual_px` is solved again from the naive triangulation, with
    // lambda_cv only; the restart is kept when its median residual is lower, and the
    // temporal history restarts from it.
    double expected = 0;
    const double naive_dist = num_views >= 2 ? MedianNaiveDistance(frame_index, pose, &expected) : -1;
    const bool off_residual = opt_.restart_residual_px > 0 && MedianCvResidual(entries, kind, pose) > opt_.restart_residual_px;
    const bool off_naive = opt_.restart_distance_m > 0 && naive_dist > std::max(opt_.restart_distance_m, 3 * expected);
    if (!fresh && num_views >= 2 && (off_residual || off_naive)) {
      SkeletonState init;
      if (InitialState(tri, opt_.min_init_joints, &init)) {
        std::vector<ProjectionEntry> cv_only;
        for (int c : inputs_) {
          if (!views[c]) continue;
          for (int j = 0; j < kNumJoints; ++j) {  // the raw detections, no swap fix
            const Keypoint2D& k = views[c]->joints[j];
            if (Usable(k, opt_.min_confidence)) cv_only.push_back({c, j, k.px, opt_.weight_cv * k.confidence, true});
          }
        }
        int it2 = 0;
        const SkeletonState again = Solve(init, cv_only, &it2);
        const Pose3D pose2 = StatePose(again, lengths_);
        ff->iterations += it2;
        double e2 = 0;
        const double d2 = MedianNaiveDistance(frame_index, pose2, &e2);
        const bool better = naive_dist >= 0 && d2 >= 0
                                ? d2 < naive_dist
                                : MedianCvResidual(entries, kind, pose2) < MedianCvResidual(entries, kind, pose);
        if (better) {
          solved = again;
          pose = pose2;
          ff->restarted = true;
          prev_ = prev2_ = FrameHistory{};
          two_view_roots_.clear();
        }
      }
    }
    if (fresh) two_view_roots_.clear();
    // A monocular person's single-view roots stand in for the two-view ones: the
    // coasting velocity (TwoViewVelocity) comes from them, over anchor_window frames,
    // not from the last step, whose depth the floor's noise dominates.
    if (num_views >= 2 || (monocular_ && num_views == 1)) {
      two_view_roots_.push_back({frame_index, solved.root});
      if (two_view_roots_.size() > 64) two_view_roots_.erase(two_view_roots_.begin());
    }
    if (fresh || num_views >= 2 || monocular_) {
      single_view_roots_.clear();
    } else if (opt_.coast_run_velocity_frames > 0) {
      single_view_roots_.push_back({frame_index, solved.root});
      if (static_cast<int>(single_view_roots_.size()) > opt_.coast_run_velocity_frames)
        single_view_roots_.erase(single_view_roots_.begin());
    }
    state_ = solved;
    ff->pose = pose;
    ff->status = num_views >= 2 ? FitStatus::kFitted : FitStatus::kSingleView;

    // Per-joint residuals and the literal eq. 7 terms at the solution.
    const Projections proj = ProjectPose(cams_, pose);
    std::array<double, kNumJoints> sum{};
    std::array<int, kNumJoints> cnt{};
    for (size_t i = 0; i < entries.size(); ++i) {
      const ProjectionEntry& e = entries[i];
      const double d = cams_[e.camera].Difference(e.target, proj[e.camera][e.joint]).norm();
      if (kind[i] == 0) {
        ff->terms.cv += d;
        sum[e.joint] += d;
        cnt[e.joint]++;
      } else if (kind[i] == 1) {
        ff->terms.mv += d;
      } else {
        ff->terms.ac += d;
      }
    }
    for (int j = 0; j < kNumJoints; ++j) ff->residual_px[j] = cnt[j] > 0 ? sum[j] / cnt[j] : -1.0;
    ff->objective = Eq7Objective(ff->terms, opt_.s);

    if (num_views >= 2) {
      solved_states_[frame_index] = solved;
      for (size_t i = 0; i < entries.size(); ++i)
        if (kind[i] == 0) solved_cv_[frame_index].push_back(entries[i]);
    }
    if (Smoothing() || opt_.bidirectional) {
      pass_states_[frame_index] = solved;
      for (size_t i = 0; i < entries.size(); ++i)
        if (kind[i] == 0) pass_cv_[frame_index].push_back(entries[i]);
      pass_root_target_[frame_index] = root_target;
    }

    prev2_ = prev_;
    prev_.valid = true;
    prev_.proj = proj;
    prev_.root = solved.root;
    frames_unseen_ = 0;
  }

  // FitOptions::coast_run_velocity_frames: the least-squares slope (per frame) of the
  // single-view roots since the last two-view frame, when the last solved frame is one
  // of them and there are at least half the window; nullopt otherwise.
  std::optional<Eigen::Vector3d> SingleViewRunVelocity() const {
    const int window = opt_.coast_run_velocity_frames;
    const auto& r = single_view_roots_;
    if (window <= 0 || 2 * static_cast<int>(r.size()) < window || r.size() < 2) return std::nullopt;
    double mt = 0;
    Eigen::Vector3d mp = Eigen::Vector3d::Zero();
    for (const auto& [t, p] : r) mt += t, mp += p;
    mt /= static_cast<double>(r.size());
    mp /= static_cast<double>(r.size());
    double stt = 0;
    Eigen::Vector3d stp = Eigen::Vector3d::Zero();
    for (const auto& [t, p] : r) stt += (t - mt) * (t - mt), stp += (t - mt) * (p - mp);
    if (stt <= 0) return std::nullopt;
    return Eigen::Vector3d(stp / stt);
  }

  void Coast(FitFrame* ff) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (prev_.valid && prev2_.valid) v = prev_.root - prev2_.root;
    // Ours (coast_windowed_velocity): the root velocity over the last two-view frames
    // (as the single-view root prior's), not the last frame's step, which the 2D noise
    // dominates (docs/fitting.md "Coasting").
    if (opt_.coast_windowed_velocity && frames_unseen_ == 0)
      if (const std::optional<Eigen::Vector3d> w = TwoViewVelocity()) v = *w;
    if (frames_unseen_ == 0)
      if (const std::optional<Eigen::Vector3d> w = SingleViewRunVelocity()) v = *w;
    velocity_ = frames_unseen_ == 0 ? v : velocity_;
    velocity_ *= opt_.coast_decay;
    state_.root += velocity_;
    ff->pose = StatePose(state_, lengths_);
    ff->status = FitStatus::kCoasting;
    prev_ = prev2_ = FrameHistory{};  // the temporal terms restart after a gap
    frames_unseen_++;
  }

  const Rig& rig_;
  const PersonObservations& person_;
  FitOptions opt_;
  const BonePopulationPrior* population_ = nullptr;  // not owned; null: the generic prior
  const std::optional<BoneDataOverride>* face_ = nullptr;  // not owned; null: Prepare solves the bundle
  std::optional<double> scene_floor_;  // PeoplePriors::floor
  std::vector<CameraProjector> cams_;
  std::vector<int> inputs_;
  ResidualShaping shaping_;
  std::array<double, kNumBones> lengths_{};
  std::vector<std::array<Eigen::Vector2d, kNumJoints>> psi_;

  bool initialised_ = false;
  int frames_unseen_ = 0;
  SkeletonState state_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  FrameHistory prev_, prev2_;
  std::vector<NaiveTriangulationResult> tri_;
  std::optional<double> floor_height_;  // FloorHeight(tri_), else the scene's (FitOptions::scene_floor)
  bool monocular_ = false;              // FitOptions::monocular_start applies (no two-view start)
  double height_scale_ = 1.0;           // its apparent-height scale of the bone lengths
  std::vector<std::pair<int, Eigen::Vector3d>> two_view_roots_;  // since the last (re)start
  std::vector<std::pair<int, Eigen::Vector3d>> single_view_roots_;  // since the last two-view frame
  std::vector<std::optional<SkeletonState>> solved_states_;  // two-view frames of this pass
  std::vector<std::vector<ProjectionEntry>> solved_cv_;       // their lambda_cv entries
  std::function<bool()> tick_;
  const SmootherMemo* resume_memo_ = nullptr;  // Resume: the previous fit's pass
  bool backward_ = false;  // the backward pass of a bidirectional fit (no merge, no smoother)
  // Per frame of this pass, for the smoother: the solved state, its lambda_cv
  // entries and the single-view root target.
  std::vector<std::optional<SkeletonState>> pass_states_;
  std::vector<std::vector<ProjectionEntry>> pass_cv_;
  std::vector<std::optional<Eigen::Vector3d>> pass_root_target_;
};

}  // namespace

const char* ToString(UnobservedTemporal u) {
  switch (u) {
    case UnobservedTemporal::kBoth: return "both";
    case UnobservedTemporal::kAccelerationOnly: return "ac_only";
    case UnobservedTemporal::kNone: return "none";
  }
  return "?";
}

const char* ToString(FitStatus s) {
  switch (s) {
    case FitStatus::kFitted: return "fitted";
    case FitStatus::kSingleView: return "single_view";
    case FitStatus::kCoasting: return "coasting";
    case FitStatus::kMissing: return "missing";
  }
  return "?";
}

FitStatus FitStatusFromString(const std::string& s) {
  for (FitStatus k : {FitStatus::kFitted, FitStatus::kSingleView, FitStatus::kCoasting, FitStatus::kMissing})
    if (s == ToString(k)) return k;
  throw Error("unknown fit status '" + s + "'");
}

FitOptions FitOptions::FromSettings(const Settings& settings) {
  FitOptions o;
  const FitSettings& f = settings.fit;
  o.s = f.s;
  o.weight_cv = f.weight_cv;
  o.weight_mv = f.weight_mv;
  o.weight_ac = f.weight_ac;
  o.robust_loss_px = f.robust_loss_px;
  o.min_confidence = f.min_confidence;
  o.max_iterations = f.max_iterations;
  o.smoother_window = f.smoother_window;
  o.trim_fraction = settings.skeleton.trim_fraction;
  return o;
}

double DampingExponentScale(double s, double reference_px) {
  return s * s / 4.0 * std::pow(reference_px, s - 2.0);
}

double DampingImageScale(const std::vector<CameraProjector>& cams, const std::vector<int>& cameras,
                         const Eigen::Vector3d& root, const FitOptions& o) {
  if (cameras.empty()) return 1.0;
  double sum = 0;
  for (int c : cameras) {
    double k = 1.0;
    if (o.damping_reference_px_per_rad > 0) k = std::pow(cams.at(c).PixelsPerRadian() / o.damping_reference_px_per_rad, 2);
    if (o.damping_reference_distance_m > 0) {
      const double d = std::max((root - cams.at(c).position).norm(), kDampingMinDistance);
      const double e = d < o.damping_reference_distance_m ? o.damping_distance_exponent_near : o.damping_distance_exponent;
      k *= std::pow(o.damping_reference_distance_m / d, e);
    }
    sum += k;
  }
  return sum / static_cast<double>(cameras.size());
}

void FitOptions::Check() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw Error(std::string("fit options: ") + what);
  };
  need(s > 0, "s must be positive");
  need(weight_cv >= 0 && weight_mv >= 0 && weight_ac >= 0, "weights must be >= 0");
  need(max_iterations >= 1, "max_iterations must be at least 1");
  need(trim_fraction >= 0 && trim_fraction < 0.5, "trim_fraction must be in [0, 0.5)");
  need(damping_translation > 0 && damping_rotation > 0, "damping weights must be positive");
  need(damping_reference_px > 0, "damping_reference_px must be positive");
  need(smoother_damping_scale > 0, "smoother_damping_scale must be positive");
  for (double e : {damping_distance_exponent, damping_distance_exponent_near})
    need(std::isfinite(e) && e >= 0 && e <= 8, "damping distance exponents must be in [0, 8]");
  need(min_init_joints >= 1, "min_init_joints must be at least 1");
  need(function_tolerance > 0 && smoother_function_tolerance > 0, "function tolerances must be positive");
  need(std::isfinite(bone_population_relative_sd) && bone_population_relative_sd >= 0,
       "bone_population_relative_sd must be >= 0");
  need(std::isfinite(bone_population_body_relative_sd) && bone_population_body_relative_sd >= 0,
       "bone_population_body_relative_sd must be >= 0");
  need(face_shape_bias_replicates >= 0 && face_shape_bias_replicates <= 64,
       "face_shape_bias_replicates must be in 0..64");
  need(std::isfinite(single_view_floor_weight), "single_view_floor_weight must be finite");
  need(std::isfinite(facing_weight) && std::isfinite(facing_margin_m),
       "facing_weight and facing_margin_m must be finite");
  need(std::isfinite(hip_side_weight) && std::isfinite(hip_side_margin_m),
       "hip_side_weight and hip_side_margin_m must be finite");
  need(std::isfinite(leg_floor_margin_m), "leg_floor_margin_m must be finite");
  need(std::isfinite(single_view_floor_depth_sd), "single_view_floor_depth_sd must be finite");
  need(std::isfinite(single_view_velocity_sd) && single_view_velocity_sd >= 0, "single_view_velocity_sd must be >= 0");
  need(std::isfinite(single_view_floor_rebase_m), "single_view_floor_rebase_m must be finite");
  need(single_view_floor_rebase_frames >= 1, "single_view_floor_rebase_frames must be >= 1");
  need(coast_bridge_ends >= 1, "coast_bridge_ends must be at least 1");
  need(std::isfinite(turn_min_deg) && turn_min_deg >= 0 && turn_min_deg <= 180, "turn_min_deg must be in [0, 180]");
}

std::vector<Pose3D> FittedPoses(const PersonFit& fit) {
  std::vector<Pose3D> out;
  out.reserve(fit.frames.size());
  for (const FitFrame& f : fit.frames) out.push_back(f.pose);
  return out;
}

std::string ResumeKey(const Rig& rig, const FitOptions& o) {
  std::ostringstream k;
  k.precision(17);
  k << RigToJson(rig).dump() << '|' << o.s << ' ' << o.weight_cv << ' ' << o.weight_mv << ' ' << o.weight_ac << ' '
    << static_cast<int>(o.unobserved_temporal) << ' ' << o.limb_ac_other_cameras << ' ' << o.limb_ac_scale << ' '
    << o.limb_ac_min_views << ' ' << o.robust_loss_px << ' ' << o.min_confidence << ' ' << o.max_iterations << ' '
    << o.merge_temporal << ' ' << o.normal_cholesky << ' ' << o.analytic_jacobian << ' ' << o.per_frame_banded << ' '
    << o.function_tolerance
    << ' ' << o.trim_fraction << ' ' << o.symmetric_bones << ' ' << o.debias_bone_lengths << ' '
    << o.bone_prior_relative_sd << ' ' << o.bone_trim_correction << ' ' << o.bone_population_prior << ' '
    << o.face_shape_bundle << ' ' << o.face_shape_bias_replicates << ' '
    << o.bone_population_relative_sd << ' ' << o.bone_population_body_relative_sd << ' ' << o.bone_dispersion_se << ' ' << o.bone_shoulder_span << ' ' << o.bone_symmetric_data << ' ' << o.refine_bone_lengths << ' ' << o.refine_frames << ' '
    << o.refine_min_frames << ' ' << o.damping_translation << ' ' << o.damping_rotation << ' '
    << o.damping_reference_px << ' ' << o.smoother_damping_scale << ' ' << o.damping_reference_px_per_rad << ' '
    << o.damping_reference_distance_m << ' ' << o.damping_distance_exponent << ' '
    << o.damping_distance_exponent_near << ' '
    << o.min_joints_per_view << ' ' << o.min_init_joints << ' ' << o.reinit_after_frames << ' ' << o.coast_decay
    << ' ' << o.coast_windowed_velocity << ' ' << o.coast_run_velocity_frames << ' ' << o.coast_bridge << ' ' << o.coast_bridge_ends
    << ' ' << o.constant_velocity_init << ' ' << o.swap_check << ' ' << o.restart_residual_px << ' '
    << o.restart_distance_m << ' ' << o.single_view_root_weight << ' ' << o.single_view_velocity_decay << ' '
    << o.anchor_window << ' ' << o.single_view_floor_weight << ' ' << o.single_view_floor_depth_sd << ' '
    << o.single_view_velocity_sd << ' ' << o.single_view_floor_rebase_m << ' ' << o.single_view_floor_rebase_frames << ' ' << o.facing_weight << ' ' << o.facing_margin_m << ' '
    << o.facing_all_frames << ' ' << o.hip_side_weight << ' ' << o.hip_side_margin_m << ' '
    << o.leg_floor_margin_m << ' ' << o.leg_floor_two_view << ' '
    << o.bidirectional_gaps << ' ' << o.bidirectional_lead_in << ' '
    << o.scene_floor << ' ' << o.monocular_start << ' '
    << o.swap_ratio << ' ' << o.mirror_skeleton << ' ' << o.mirror_min_views << ' ' << o.mirror_cost_ratio << ' '
    << o.turn_check << ' ' << o.turn_min_deg << ' ' << o.bidirectional << ' ' << o.branch_check << ' '
    << o.smoother_window << ' '
    << o.smoother_temporal_scale << ' ' << o.smoother_iterations << ' ' << o.smoother_banded << ' '
    << o.smoother_initial_radius << ' ' << o.smoother_function_tolerance;
  return k.str();
}

int FirstDifferentFrame(const PersonObservations& a, const PersonObservations& b) {
  const size_t n = std::min(a.frames.size(), b.frames.size());
  auto same_pose = [](const Pose2D& p, const Pose2D& q) {
    for (int j = 0; j < kNumJoints; ++j) {
      const Keypoint2D &x = p.joints[j], &y = q.joints[j];
      if (x.present() != y.present()) return false;
      if (x.present() && (x.px != y.px || x.confidence != y.confidence)) return false;
    }
    return true;
  };
  for (size_t f = 0; f < n; ++f) {
    const MultiViewPose2D &x = a.frames[f], &y = b.frames[f];
    const size_t nc = std::max(x.size(), y.size());
    for (size_t c = 0; c < nc; ++c) {
      const bool hx = c < x.size() && x[c], hy = c < y.size() && y[c];
      if (hx != hy || (hx && !same_pose(*x[c], *y[c]))) return static_cast<int>(f);
    }
  }
  return static_cast<int>(n);
}

namespace {

// Frames a full fit solves (progress).
// Progress units per frame: one per per-frame pass, and one more per pass for the
// smoother after it.
long UnitsPerFrame(const FitOptions& options) {
  const bool smoothing = options.smoother_window > 1 && options.s == 2.0;
  return (smoothing ? 2 : 1) + (options.bidirectional ? 1 : 0);
}

long FullFrames(const PersonObservations& person, const FitOptions& options) {
  return static_cast<long>(person.frames.size()) * (options.refine_bone_lengths ? 2 : 1) * UnitsPerFrame(options);
}

// Frames a refit request counts on before it knows whether it resumes.
long ResumeFrames(const PersonObservations& person, const FitOptions& options, const PersonFit* previous,
                  int from_frame) {
  const long nf = static_cast<long>(person.frames.size());
  return previous && from_frame > 0 && !options.bidirectional ? std::max(0L, nf - from_frame) * UnitsPerFrame(options)
                                    : FullFrames(person, options);
}

void CheckFitInputs(const Rig& rig, const FitOptions& options) {
  options.Check();
  if (rig.InputCameras().size() < 2) throw Error("fit: the rig needs at least two input cameras");
}

// One person's refit (no checks); throws FitCancelled. `tick` is called after every
// solved frame; `grow(n)` when a requested resume falls back to a full fit that
// solves n more frames than the resume would have.
PersonFit RefitOne(const Rig& rig, const PersonObservations& person, const FitOptions& options,
                   const PersonFit* previous, int from_frame, const std::function<bool()>& tick,
                   const std::function<void(long)>& grow, RefitInfo* info,
                   const BonePopulationPrior* population = nullptr,
                   const std::optional<BoneDataOverride>* face = nullptr,
                   std::optional<double> scene_floor = std::nullopt) {
  RefitInfo local;
  RefitInfo& in = info ? *info : local;
  in = RefitInfo{};
  PersonFitter fitter(rig, person, options, population, face, scene_floor);
  fitter.SetTick(tick);
  std::string why = "no previous fit";
  if (previous) {
    bool exact = true;
    if (std::optional<PersonFit> r = fitter.Resume(*previous, from_frame, &why, &exact)) {
      in.resumed = true;
      in.exact = exact;
      in.from_frame = from_frame;
      return std::move(*r);
    }
    if (grow) grow(FullFrames(person, options) - ResumeFrames(person, options, previous, from_frame));
  }
  in.why_full = why;
  return fitter.Run();
}

}  // namespace

PersonFit FitPerson(const Rig& rig, const PersonObservations& person, const FitOptions& options) {
  CheckFitInputs(rig, options);
  return PersonFitter(rig, person, options).Run();
}

std::optional<PersonFit> FitPersonWithProgress(const Rig& rig, const PersonObservations& person,
                                               const FitOptions& options, const FitProgressFn& progress) {
  CheckFitInputs(rig, options);
  PersonFitter fitter(rig, person, options);
  const long total = FullFrames(person, options);
  long done = 0;
  if (progress) fitter.SetTick([&] { return progress(++done, total); });
  try {
    return fitter.Run();
  } catch (const FitCancelled&) {
    return std::nullopt;
  }
}

std::optional<PersonFit> RefitPersonFrom(const Rig& rig, const PersonObservations& person,
                                         const FitOptions& options, const PersonFit& previous, int from_frame,
                                         const FitProgressFn& progress, RefitInfo* info) {
  CheckFitInputs(rig, options);
  if (from_frame < 0) throw Error("fit: resume frame " + std::to_string(from_frame) + " is negative");
  long total = ResumeFrames(person, options, &previous, from_frame), done = 0;
  std::function<bool()> tick;
  if (progress) tick = [&] { return progress(++done, total); };
  try {
    return RefitOne(rig, person, options, &previous, from_frame, tick, [&](long more) { total += more; }, info);
  } catch (const FitCancelled&) {
    return std::nullopt;
  }
}

std::vector<PersonRefitRequest> ResumeRequests(const std::vector<PersonObservations>& previous_obs,
                                               const std::vector<PersonFit>& previous,
                                               const std::vector<PersonObservations>& people) {
  if (previous_obs.size() != previous.size())
    throw Error("fit: " + std::to_string(previous.size()) + " previous fits for " +
                std::to_string(previous_obs.size()) + " previous observations");
  for (size_t i = 0; i < previous.size(); ++i)
    if (previous[i].person_id != previous_obs[i].person_id)
      throw Error("fit: previous fit " + std::to_string(i) + " is of person " + std::to_string(previous[i].person_id) +
                  ", its observations of person " + std::to_string(previous_obs[i].person_id));
  std::vector<PersonRefitRequest> out(people.size());
  for (size_t i = 0; i < people.size(); ++i)
    for (size_t k = 0; k < previous.size(); ++k)
      if (previous[k].person_id == people[i].person_id) {
        out[i] = {&previous[k], FirstDifferentFrame(previous_obs[k], people[i])};
        break;
      }
  return out;
}

RefitPeopleResult RefitPeople(const Rig& rig, const std::vector<PersonObservations>& people,
                              const FitOptions& options, const std::vector<PersonRefitRequest>& requests,
                              int num_threads, const FitProgressFn& progress) {
  CheckFitInputs(rig, options);
  if (!requests.empty() && requests.size() != people.size())
    throw Error("fit: " + std::to_string(requests.size()) + " refit requests for " + std::to_string(people.size()) +
                " people");
  for (const PersonRefitRequest& r : requests)
    if (r.from_frame < 0) throw Error("fit: resume frame " + std::to_string(r.from_frame) + " is negative");
  const size_t np = people.size();
  auto request = [&](size_t i) { return requests.empty() ? PersonRefitRequest{} : requests[i]; };
  const PeoplePriors priors = PopulationPriors(rig, people, options, num_threads);
  long total = 0;
  for (size_t i = 0; i < np; ++i) total += ResumeFrames(people[i], options, request(i).previous, request(i).from_frame);
  long done = 0;
  std::mutex progress_mutex;  // guards done, total and the progress calls
  std::atomic<bool> cancelled{false};
  RefitPeopleResult out;
  out.people.resize(np);
  out.info.resize(np);
  int n = num_threads > 0 ? num_threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(1, std::min<int>(n, static_cast<int>(np)));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto tick = [&]() {
    if (cancelled) return false;
    if (!progress) return true;
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (!progress(++done, total)) cancelled = true;
    return !cancelled.load();
  };
  auto grow = [&](long more) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    total += more;
  };
  auto worker = [&]() {
    for (size_t i; !cancelled && (i = next++) < np;) {
      try {
        const PersonRefitRequest r = request(i);
        out.people[i] = RefitOne(rig, people[i], options, r.previous, r.from_frame, tick, grow, &out.info[i],
                                 priors.Population(i), priors.Face(i), priors.floor);
      } catch (const FitCancelled&) {
        cancelled = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        cancelled = true;  // stop the others: the call fails anyway
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (cancelled) return RefitPeopleResult{true, {}, {}};
  return out;
}

std::vector<PersonFit> FitPeople(const Rig& rig, const std::vector<PersonObservations>& people,
                                 const FitOptions& options, int num_threads,
                                 const std::function<void(int, int)>& progress) {
  CheckFitInputs(rig, options);
  const PeoplePriors priors = PopulationPriors(rig, people, options, num_threads);
  std::vector<PersonFit> out(people.size());
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ForEachPerson(
      people.size(), num_threads,
      [&](size_t i) { out[i] = PersonFitter(rig, people[i], options, priors.Population(i), priors.Face(i), priors.floor).Run(); },
      [&]() {
        const int d = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(d, static_cast<int>(people.size()));
        }
      });
  return out;
}

}  // namespace panopose
