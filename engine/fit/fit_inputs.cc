#include "engine/fit/fit_inputs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <regex>

#include "engine/core/error.h"
#include "engine/core/json_file.h"
#include "engine/session/joint_fixes.h"

namespace panopose {
namespace {

constexpr std::array<int, kNumJoints> kBody25ToCoco = {0, 1, 2, 3, 4, 5, 6, 7, 9,
                                                       10, 11, 12, 13, 14, 15, 16, 17, 18};

// Median pixel distance between the joints present in both; -1 when fewer than 3.
double MedianJointDistance(const CameraModel& model, const Pose2D& a, const Pose2D& b) {
  std::vector<double> d;
  for (int j = 0; j < kNumJoints; ++j)
    if (a.joints[j].present() && b.joints[j].present())
      d.push_back(model.PixelDifference(a.joints[j].px, b.joints[j].px).norm());
  if (d.size() < 3) return -1;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

double SkeletonHeightPx(const Pose2D& p) {
  double lo = 1e18, hi = -1e18;
  for (const auto& k : p.joints)
    if (k.present()) lo = std::min(lo, k.px.y()), hi = std::max(hi, k.px.y());
  return hi > lo ? hi - lo : 0;
}

// Greedy nearest-first assignment of detections to GT people; -1 unassigned.
std::vector<int> AssociateWithGroundTruth(const CameraModel& model, const std::vector<Pose2D>& dets,
                                          const std::vector<Pose2D>& gt,
                                          const GroundTruthAssociationOptions& o) {
  struct Pair {
    double cost;
    int det, person;
  };
  std::vector<Pair> pairs;
  for (size_t d = 0; d < dets.size(); ++d)
    for (size_t p = 0; p < gt.size(); ++p) {
      const double c = MedianJointDistance(model, dets[d], gt[p]);
      if (c < 0 || c > std::max(o.min_px, o.fraction * SkeletonHeightPx(gt[p]))) continue;
      pairs.push_back({c, static_cast<int>(d), static_cast<int>(p)});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.cost != b.cost ? a.cost < b.cost : (a.det != b.det ? a.det < b.det : a.person < b.person);
  });
  std::vector<int> out(dets.size(), -1);
  std::vector<char> taken(gt.size(), 0);
  for (const Pair& p : pairs)
    if (out[p.det] < 0 && !taken[p.person]) out[p.det] = p.person, taken[p.person] = 1;
  return out;
}

}  // namespace

std::array<double, kNumBones> GroundTruth::BoneLengths(int person) const {
  std::array<double, kNumBones> l{};
  const auto& frames = joints3d.at(person);
  for (int b = 0; b < kNumBones; ++b) {
    double sum = 0;
    int n = 0;
    for (const Pose3D& p : frames)
      if (p.valid[kBones[b].parent] && p.valid[kBones[b].child])
        sum += (p.joints[kBones[b].child] - p.joints[kBones[b].parent]).norm(), ++n;
    l[b] = n > 0 ? sum / n : 0;
  }
  return l;
}

GroundTruth LoadGroundTruth(const Project& project) {
  namespace fs = std::filesystem;
  GroundTruth gt;
  if (project.ground_truth.empty()) return gt;
  const fs::path dir = project.Resolve(project.ground_truth);
  const fs::path j3 = dir / "joints3d.json";
  if (fs::exists(j3)) {
    const Json j = ReadJsonFile(j3);
    const JsonCursor root(j, j3.string());
    const JsonCursor frames = root["frames"];
    for (size_t f = 0; f < frames.Size(); ++f) {
      const JsonCursor people = frames.At(f)["people"];
      for (size_t i = 0; i < people.Size(); ++i) {
        const int id = people.At(i).GetInt("id", static_cast<int>(i));
        if (id < 0) people.At(i)["id"].Fail("negative person id");
        if (static_cast<int>(gt.joints3d.size()) <= id) gt.joints3d.resize(id + 1);
        auto& seq = gt.joints3d[id];
        if (seq.size() <= f) seq.resize(f + 1);
        const JsonCursor joints = people.At(i)["joints"];
        if (joints.Size() != kNumJoints) joints.Fail("expected 18 joints");
        for (int k = 0; k < kNumJoints; ++k) {
          const auto v = joints.At(k).AsFixed<3>();
          seq[f].joints[k] = Eigen::Vector3d(v[0], v[1], v[2]);
          seq[f].valid[k] = true;
        }
      }
    }
  }
  gt.joints2d.resize(project.rig.cameras.size());
  for (size_t c = 0; c < project.rig.cameras.size(); ++c) {
    const fs::path j2 = dir / project.rig.cameras[c].name / "joints2d.json";
    if (!fs::exists(j2)) continue;
    const Json j = ReadJsonFile(j2);
    const JsonCursor root(j, j2.string());
    const JsonCursor frames = root["frames"];
    auto& cam = gt.joints2d[c];
    for (size_t f = 0; f < frames.Size(); ++f) {
      const JsonCursor fr = frames.At(f);
      const int frame = fr.GetInt("frame", static_cast<int>(f));
      if (frame < 0) continue;
      if (static_cast<int>(cam.size()) <= frame) cam.resize(frame + 1);
      const JsonCursor people = fr["people"];
      for (size_t i = 0; i < people.Size(); ++i) {
        const int id = people.At(i).GetInt("id", static_cast<int>(i));
        if (id < 0) continue;
        if (static_cast<int>(cam[frame].size()) <= id) cam[frame].resize(id + 1);
        const JsonCursor joints = people.At(i)["joints"];
        if (joints.Size() != kNumJoints) joints.Fail("expected 18 joints");
        for (int k = 0; k < kNumJoints; ++k) {
          const auto v = joints.At(k).AsDoubles();
          if (v.size() < 3) joints.At(k).Fail("expected [x, y, v]");
          if (v[2] >= 1) cam[frame][id].joints[k] = {Eigen::Vector2d(v[0], v[1]), v[2] >= 2 ? 1.0 : 0.5};
        }
      }
    }
  }
  return gt;
}

Pose2D PoseFromOpenPoseKeypoints(const std::vector<double>& kp) {
  Pose2D p;
  const bool body25 = kp.size() == 75;
  if (!body25 && kp.size() != 3 * kNumJoints)
    throw Error("pose_keypoints_2d has " + std::to_string(kp.size()) +
                " values; expected 54 (COCO-18) or 75 (BODY_25)");
  for (int j = 0; j < kNumJoints; ++j) {
    const int s = body25 ? kBody25ToCoco[j] : j;
    const double x = kp[3 * s], y = kp[3 * s + 1], c = kp[3 * s + 2];
    if (!(c > 0) || !std::isfinite(x) || !std::isfinite(y)) continue;
    p.joints[j] = {Eigen::Vector2d(x, y), std::min(c, 1.0)};
  }
  return p;
}

LoadedObservations LoadProjectObservations(const Project& project, const GroundTruth* gt,
                                           const GroundTruthAssociationOptions& assoc) {
  namespace fs = std::filesystem;
  LoadedObservations out;
  std::map<int, PersonObservations> people;
  const size_t num_cams = project.rig.cameras.size();
  const std::regex name_re(R"(.*_(\d+)_keypoints\.json$)");
  auto slot = [&](int id, int frame) -> MultiViewPose2D& {
    PersonObservations& p = people[id];
    p.person_id = id;
    if (static_cast<int>(p.frames.size()) <= frame) p.frames.resize(frame + 1, MultiViewPose2D(num_cams));
    return p.frames[frame];
  };
  int max_frame = -1;
  for (const DetectionSource& src : project.detections) {
    if (src.format != DetectionFormat::kOpenPoseJson) continue;
    const int cam = project.rig.Find(src.camera);
    if (cam < 0) throw Error(project.file.string() + ": detections name unknown camera '" + src.camera + "'");
    const fs::path dir = project.Resolve(src.path);
    if (!fs::is_directory(dir)) throw Error(dir.string() + ": detection directory does not exist");
    const VideoSource* video = project.VideoFor(src.camera);
    const int offset = video ? video->time_offset_frames : 0;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      std::smatch m;
      const std::string name = file.filename().string();
      if (!std::regex_match(name, m, name_re)) continue;
      const int frame = std::stoi(m[1].str()) - offset;
      if (frame < 0 || (project.frame_count > 0 && frame >= project.frame_count)) continue;
      const Json j = ReadJsonFile(file);
      const JsonCursor root(j, file.string());
      const JsonCursor ps = root["people"];
      ps.RequireArray();
      std::vector<Pose2D> poses;
      std::vector<int> ids;
      for (size_t i = 0; i < ps.Size(); ++i) {
        const JsonCursor pj = ps.At(i);
        int id = static_cast<int>(i);
        if (pj.Has("person_id")) {
          const Json& pid = pj["person_id"].raw();
          const Json& v = pid.is_array() && !pid.empty() ? pid[0] : pid;
          if (v.is_number_integer() && v.get<int>() >= 0) id = v.get<int>();
        }
        Pose2D pose;
        try {
          pose = PoseFromOpenPoseKeypoints(pj["pose_keypoints_2d"].AsDoubles());
        } catch (const Error& e) {
          if (std::string(e.what()).rfind(file.string(), 0) == 0) throw;
          pj["pose_keypoints_2d"].Fail(e.what());
        }
        poses.push_back(pose);
        ids.push_back(id);
      }
      const bool use_gt = gt && cam < static_cast<int>(gt->joints2d.size()) && !gt->joints2d[cam].empty();
      if (use_gt) {
        static const std::vector<Pose2D> kNone;
        const auto& gt_people = frame < static_cast<int>(gt->joints2d[cam].size()) ? gt->joints2d[cam][frame] : kNone;
        ids = AssociateWithGroundTruth(*project.rig.cameras[cam].model, poses, gt_people, assoc);
        for (size_t p = 0; p < gt_people.size(); ++p) slot(static_cast<int>(p), frame);
      }
      for (size_t i = 0; i < poses.size(); ++i) {
        if (ids[i] < 0) continue;
        MultiViewPose2D& views = slot(ids[i], frame);
        if (poses[i].NumPresent() > 0) views[cam] = poses[i];
      }
      max_frame = std::max(max_frame, frame);
      out.files++;
    }
  }
  out.frame_count = project.frame_count > 0 ? project.frame_count : max_frame + 1;
  for (auto& [id, p] : people) {
    p.frames.resize(out.frame_count, MultiViewPose2D(num_cams));
    out.people.push_back(std::move(p));
  }
  return out;
}

namespace {

// Whether some pixel within `r` pixels of (x, y) is inside `mask` (r = 0: the pixel
// itself).
bool NearMask(const WrappedMask& mask, double x, double y, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r && mask.Contains(x + dx, y + dy)) return true;
  return false;
}

// The near-mask radius of the second round: 2 px for a mask under 64 px tall, where
// a segmentation boundary that is off by a pixel or two (synth's openpose-like
// model: 1.5 px) takes a thin limb away; 0 (no second round) for larger masks. On
// every mask, each radius measured (2 / 4 px, 5 % of the height) cost single people
// on the 1920-column bed up to 91 mm (docs/fitting.md "Inputs and association").
int AttachRadius(const WrappedMask& mask) { return mask.crop.rows < 64 ? 2 : 0; }

}  // namespace

int AttachPosesToSegments(CameraDetections* detections, double min_confidence) {
  int attached = 0;
  for (FrameDetections& fd : detections->frames) {
    struct Pair {
      int inside, pose, segment;
    };
    std::vector<char> pose_used(fd.poses.size(), 0);
    // Round 0: joints on the mask's own pixels. Round 1, for the skeletons and
    // segments still unpaired: joints within AttachRadius of a small mask. A small
    // person's mask (a low-resolution video, a far person) loses its thin limbs to
    // the segmentation's boundary, and the wrists and ankles fall just outside.
    for (int round = 0; round < 2; ++round) {
      std::vector<Pair> pairs;
      for (size_t p = 0; p < fd.poses.size(); ++p) {
        if (pose_used[p]) continue;
        int present = 0;
        for (const auto& k : fd.poses[p].joints) present += k.present() && k.confidence >= min_confidence;
        for (size_t s = 0; s < fd.segments.size(); ++s) {
          const WrappedMask& mask = fd.segments[s].mask;
          if (fd.segments[s].pose || mask.empty()) continue;
          const int r = round == 0 ? 0 : AttachRadius(mask);
          if (round == 1 && r == 0) continue;
          int inside = 0;
          for (const auto& k : fd.poses[p].joints)
            if (k.present() && k.confidence >= min_confidence && NearMask(mask, k.px.x(), k.px.y(), r)) ++inside;
          if (inside >= 3 && 2 * inside > present)
            pairs.push_back({inside, static_cast<int>(p), static_cast<int>(s)});
        }
      }
      std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
        return a.inside != b.inside ? a.inside > b.inside
                                    : (a.pose != b.pose ? a.pose < b.pose : a.segment < b.segment);
      });
      for (const Pair& pr : pairs) {
        if (pose_used[pr.pose] || fd.segments[pr.segment].pose) continue;
        fd.segments[pr.segment].pose = fd.poses[pr.pose];
        pose_used[pr.pose] = 1;
        ++attached;
      }
    }
    std::vector<Pose2D> rest;
    for (size_t p = 0; p < fd.poses.size(); ++p)
      if (!pose_used[p]) rest.push_back(fd.poses[p]);
    fd.poses = std::move(rest);
  }
  return attached;
}

LoadedObservations ObservationsFromTracks(const Rig& rig, const ProjectSegments& segments, const TrackResult& tracks,
                                          const std::vector<Edit>* edits) {
  LoadedObservations out;
  const int nf = std::min<int>(segments.frame_count(), static_cast<int>(tracks.frames.size()));
  out.frame_count = nf;
  std::array<int, 2> cam{};
  for (int c = 0; c < 2; ++c) {
    cam[c] = rig.Find(segments.cameras[c]);
    if (cam[c] < 0) throw Error("tracked camera '" + segments.cameras[c] + "' is not in the rig");
  }
  std::map<int, PersonObservations> people;
  for (int f = 0; f < nf; ++f)
    for (const TrackedPerson& tp : tracks.frames[f].people) {
      for (int c = 0; c < 2; ++c) {
        const int s = tp.segment[c];
        const auto& segs = segments.detections[c].frames[f].segments;
        if (s < 0 || s >= static_cast<int>(segs.size()) || !segs[s].pose) continue;
        PersonObservations& po = people[tp.id];
        if (po.frames.empty()) {
          po.person_id = tp.id;
          po.frames.assign(nf, MultiViewPose2D(rig.cameras.size()));
        }
        po.frames[f][cam[c]] = *segs[s].pose;
      }
    }
  if (edits) {  // unassigned skeletons the user gave to a person (kPoseAttach)
    std::set<std::pair<int, int>> views;  // (camera, frame) with such edits, each resolved once
    for (const Edit& e : *edits) {
      if (e.kind != EditKind::kPoseAttach || e.frame < 0 || e.frame >= nf) continue;
      const int c = e.camera == segments.cameras[0] ? 0 : e.camera == segments.cameras[1] ? 1 : -1;
      if (c < 0 || !views.insert({c, e.frame}).second) continue;
      const auto& poses = segments.detections[c].frames[e.frame].poses;
      const auto& model = rig.cameras[cam[c]].model;
      const int width = model && model->kind() == CameraModelKind::kEquirect ? model->width() : 0;
      const std::vector<int> owner = PoseAttachments(*edits, e.camera, e.frame, poses, width);
      for (size_t i = 0; i < poses.size(); ++i) {
        if (owner[i] < 0) continue;
        PersonObservations& po = people[owner[i]];
        if (po.frames.empty()) {
          po.person_id = owner[i];
          po.frames.assign(nf, MultiViewPose2D(rig.cameras.size()));
        }
        po.frames[e.frame][cam[c]] = poses[i];
      }
    }
  }
  if (edits)  // the user's joint fixes (engine/session/joint_fixes.h)
    for (const Edit& e : JointFixEdits(*edits)) {
      const int ci = rig.Find(e.camera);
      if (ci < 0 || e.frame < 0 || e.frame >= nf || e.person < 0) continue;
      PersonObservations& po = people[e.person];
      if (po.frames.empty()) {
        po.person_id = e.person;
        po.frames.assign(nf, MultiViewPose2D(rig.cameras.size()));
      }
      auto& view = po.frames[e.frame][ci];
      Pose2D pose = view ? *view : Pose2D{};
      ApplyJointFixes(*edits, e.person, e.camera, e.frame, &pose);
      view = pose;
    }
  for (auto& [id, po] : people) out.people.push_back(std::move(po));
  return out;
}

}  // namespace panopose
