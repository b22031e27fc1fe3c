#include "ui/player_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <system_error>

#include <imgui.h>
#include <opencv2/imgproc.hpp>

#include "engine/fit/fit_inputs.h"
#include "engine/fit/fit_results_io.h"
#include "engine/io/segments_project.h"
#include "engine/session/joint_fixes.h"
#include "engine/skeleton/skeleton_def.h"
#include "engine/track/tracker.h"
#include "ui/app_commands.h"
#include "ui/tracking.h"
#include "ui/video_texture.h"

namespace panopose::ui {
namespace fs = std::filesystem;
namespace {

const ImVec4 kDim(0.62f, 0.64f, 0.68f, 1.f);
const ImVec4 kWarnColor(1.f, 0.62f, 0.30f, 1.f);

// The cameras the player shows: the tracker's two when tracking is loaded, else the
// first two input cameras with a video, else any two videos.
std::vector<std::string> PlayerCameras(const AppState& s) {
  std::vector<std::string> out;
  if (s.tracking.segments) {
    for (const auto& c : s.tracking.segments->cameras) out.push_back(c);
    return out;
  }
  const Project& p = *s.project;
  for (int ci : p.rig.InputCameras())
    if (p.VideoFor(p.rig.cameras[ci].name) && out.size() < 2) out.push_back(p.rig.cameras[ci].name);
  for (const auto& v : p.videos)
    if (out.size() < 2 && std::find(out.begin(), out.end(), v.camera) == out.end()) out.push_back(v.camera);
  return out;
}

const FrameDetections* Detections(const AppState& s, int tc, int frame) {
  if (tc < 0 || !s.tracking.segments) return nullptr;
  const auto& frames = s.tracking.segments->detections[tc].frames;
  if (frame < 0 || frame >= static_cast<int>(frames.size())) return nullptr;
  return &frames[frame];
}

// Track id of segment `seg` of tracker camera `tc` at `frame`; -1 when untracked.
int PersonOf(const AppState& s, int tc, int frame, int seg) {
  if (tc < 0 || !s.tracking.result) return -1;
  const auto& frames = s.tracking.result->frames;
  if (frame < 0 || frame >= static_cast<int>(frames.size())) return -1;
  const auto& sp = frames[frame].segment_person[tc];
  return seg >= 0 && seg < static_cast<int>(sp.size()) ? sp[seg] : -1;
}

// The person each unassigned skeleton of (tc, frame) was given to by a kPoseAttach
// edit (-1: none), as the fit's input (ObservationsFromTracks) sees it.
std::vector<int> AttachedOwners(const AppState& s, int tc, int frame, const FrameDetections& det, int width) {
  if (tc < 0 || !s.tracking.segments || !s.project) return std::vector<int>(det.poses.size(), -1);
  return PoseAttachments(s.project->edits, s.tracking.segments->cameras[tc], frame, det.poses, width);
}
// Whether `person` has an attached skeleton there (it replaces their segment's).
bool HasAttached(const std::vector<int>& owners, int person) {
  return person >= 0 && std::find(owners.begin(), owners.end(), person) != owners.end();
}

void Polyline(ImDrawList* dl, const ViewMapping& m, const std::vector<ImVec2>& pts, int shift, ImU32 col,
              float thickness, bool closed) {
  std::vector<ImVec2> s;
  s.reserve(pts.size());
  for (const ImVec2& p : pts) s.emplace_back(m.ScreenX(p.x, shift), m.ScreenY(p.y));
  dl->AddPolyline(s.data(), static_cast<int>(s.size()), col, closed ? ImDrawFlags_Closed : 0, thickness);
}

}  // namespace

ImU32 PersonColor(int id, float alpha) {
  if (id < 0) return ImGui::ColorConvertFloat4ToU32(ImVec4(0.7f, 0.7f, 0.7f, alpha));
  const float hue = std::fmod(0.08f + 0.618034f * float(id), 1.f);
  float r, g, b;
  ImGui::ColorConvertHSVtoRGB(hue, 0.70f, 1.0f, r, g, b);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, alpha));
}

PlayerPanel::PlayerPanel() = default;
PlayerPanel::~PlayerPanel() = default;

bool PlayerPanel::FrameReady(int frame) const {
  for (size_t v = 0; v < cameras_.size() && v < 2; ++v)
    if (video_stream_.size() > v && video_stream_[v] >= 0 && shown_frame_[v] != frame) return false;
  return true;
}

int PlayerPanel::TrackerCamera(const PanelContext& ctx, int view) const {
  if (!ctx.state.tracking.segments || view >= static_cast<int>(cameras_.size())) return -1;
  const auto& c = ctx.state.tracking.segments->cameras;
  for (int i = 0; i < 2; ++i)
    if (c[i] == cameras_[view]) return i;
  return -1;
}

void PlayerPanel::SyncVideos(const PanelContext& ctx) {
  const AppState& s = ctx.state;
  cameras_ = PlayerCameras(s);
  std::string key;
  Project shown;  // a copy with only the shown cameras' videos
  shown.file = s.project->file;
  for (const auto& cam : cameras_)
    if (const VideoSource* v = s.project->VideoFor(cam)) {
      shown.videos.push_back(*v);
      key += cam + "|" + s.project->Resolve(v->path).string() + "|" + std::to_string(v->time_offset_frames) + ";";
    }
  if (s.project_generation == video_generation_ && key == video_key_) return;
  video_generation_ = s.project_generation;
  video_key_ = key;
  videos_.reset();
  video_error_.clear();
  video_stream_.assign(cameras_.size(), -1);
  shown_frame_ = {-1, -1};
  shown_image_ = {};
  focus_frame_ = -1;
  bool all_exist = !shown.videos.empty();
  for (const auto& v : shown.videos) {
    std::error_code ec;
    if (!fs::exists(s.project->Resolve(v.path), ec)) all_exist = false;
  }
  if (!all_exist) {
    if (!shown.videos.empty()) video_error_ = "video file missing";
    return;
  }
  try {
    // Resolve relative paths now: the copy has the project's file, so Resolve matches.
    SyncedVideosOptions o;
    o.cache_bytes = size_t(256) << 20;
    videos_ = std::make_unique<SyncedVideos>(shown, o);
    for (size_t v = 0; v < cameras_.size(); ++v)
      for (int st = 0; st < videos_->num_streams(); ++st)
        if (videos_->camera(st) == cameras_[v]) video_stream_[v] = st;
  } catch (const std::exception& e) {
    video_error_ = e.what();
    videos_.reset();
  }
}

void PlayerPanel::UpdateTextures(const PanelContext& ctx) {
  if (!videos_) return;
  const int frame = ctx.state.frame;
  if (frame != focus_frame_) {
    videos_->SetFocus(frame, frame >= focus_frame_ ? +1 : -1);
    focus_frame_ = frame;
  }
  for (size_t v = 0; v < cameras_.size() && v < 2; ++v) {
    const int st = video_stream_[v];
    if (st < 0 || shown_frame_[v] == frame) continue;
    // Never block the interactive draw on a seek; scripted (deterministic) runs wait so
    // that every captured frame is the requested one.
    FramePtr img = ctx.view.deterministic ? videos_->Get(st, frame) : videos_->TryGet(st, frame);
    if (!img || img->empty()) continue;
    if (!textures_[v]) textures_[v] = std::make_unique<VideoTexture>();
    textures_[v]->Upload(*img);
    shown_frame_[v] = frame;
    shown_image_[v] = img;
  }
}

void PlayerPanel::AdvancePlayback(PanelContext& ctx) {
  PlayerSettings& p = ctx.view.player;
  const int n = ctx.state.FrameCount();
  if (!p.playing || n <= 0) {
    p.play_clock = 0;
    return;
  }
  const double period = 1.0 / std::max(1.0, ctx.state.project->fps);
  p.play_clock += ImGui::GetIO().DeltaTime;
  if (!FrameReady(ctx.state.frame)) {  // frame-accurate: wait for the decoder
    p.play_clock = std::min(p.play_clock, period);
    return;
  }
  if (p.play_clock < period) return;
  p.play_clock = std::min(p.play_clock - period, period);
  if (ctx.state.frame + 1 >= n) {
    p.playing = false;
    return;
  }
  ctx.commands.Emplace<SetFrameCommand>(ctx.state.frame + 1);
}

void PlayerPanel::DrawToolbar(PanelContext& ctx) {
  PlayerSettings& p = ctx.view.player;
  OverlayToggles& o = p.overlays;
  ImGui::Checkbox("Stacked", &p.stacked);
  ImGui::SameLine(0, 18);
  ImGui::TextColored(kDim, "Overlays");
  ImGui::SameLine();
  ImGui::Checkbox("Outlines", &o.outlines);
  ImGui::SameLine();
  ImGui::Checkbox("Fills", &o.fills);
  ImGui::SameLine();
  ImGui::Checkbox("Labels", &o.labels);
  ImGui::SameLine();
  ImGui::Checkbox("Joints", &o.joints);
  ImGui::SameLine();
  ImGui::Checkbox("Move joints", &p.move_joints);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("J: drag a person's 2D joint to fix it (a joint_fix edit; Ctrl + drag works without it);\n"
                      "Delete: mark the joint under the mouse wrong / missing (the fit ignores it)");
  ImGui::SameLine();
  ImGui::Checkbox("Trail", &o.trail);
  if (ctx.state.tracking.fits) {
    ImGui::SameLine();
    ImGui::Checkbox("Fitted skeleton", &o.skeleton);
  }
  ImGui::SameLine(0, 18);
  const TrackingData& t = ctx.state.tracking;
  if (!t.error.empty()) ImGui::TextColored(kWarnColor, "Tracking unavailable: %s", t.error.c_str());
  else if (!t.result) ImGui::TextColored(kDim, ctx.state.project->detections.empty() ? "No detections" : "Tracking\xE2\x80\xA6");
  else {
    std::set<int> ids;
    for (const auto& f : t.result->frames)
      for (const auto& q : f.people) ids.insert(q.id);
    const bool refitting = t.fits && ctx.view.auto_refit && t.fits_edits_version != ctx.state.edits_version;
    ImGui::TextColored(kDim, "%zu identities%s%s", ids.size(),
                       t.Current(ctx.state.edits_version) ? "" : "  (re-tracking\xE2\x80\xA6)",
                       refitting ? "  (re-fitting\xE2\x80\xA6)" : "");
  }
}

Pose2D PlayerPanel::ShownPose(const AppState& s, int tc, int seg, const Pose2D& pose, int person,
                              std::array<bool, kNumJoints>* fixed, std::array<bool, kNumJoints>* deleted) const {
  Pose2D out = pose;
  if (fixed) fixed->fill(false);
  if (deleted) deleted->fill(false);
  if (person < 0 || tc < 0 || !s.tracking.segments) return out;
  const std::string& cam = s.tracking.segments->cameras[tc];
  if (fixed || deleted) {
    std::array<bool, kNumJoints> moved{}, removed{};
    JointFixState(s.project->edits, person, cam, s.frame, &moved, &removed);
    if (fixed) *fixed = moved;
    if (deleted) *deleted = removed;
  }
  ApplyJointFixes(s.project->edits, person, cam, s.frame, &out);
  if (drag_.active && drag_.tracker_camera == tc && drag_.person == person && drag_.frame == s.frame) {
    out.joints[drag_.joint] = {Eigen::Vector2d(drag_.x, drag_.y), 1.0};
    if (fixed) (*fixed)[drag_.joint] = true;
    if (deleted) (*deleted)[drag_.joint] = false;
  }
  (void)seg;
  return out;
}

PlayerPanel::JointDrag PlayerPanel::NearestJoint(const PanelContext& ctx, int view, const ViewMapping& m,
                                                 ImVec2 mouse) const {
  const int tc = TrackerCamera(ctx, view);
  const FrameDetections* det = Detections(ctx.state, tc, ctx.state.frame);
  float best_d2 = 10.f * 10.f;
  JointDrag best;
  if (!det) return best;
  const std::vector<int> owners = AttachedOwners(ctx.state, tc, ctx.state.frame, *det, m.image_w());
  auto consider = [&](const Pose2D& pose, int person) {
    for (int j = 0; j < kNumJoints; ++j) {
      const Keypoint2D& kp = pose.joints[j];
      if (!kp.present()) continue;
      for (int k : m.Shifts(kp.px.x(), kp.px.x())) {
        const float dx = m.ScreenX(kp.px.x(), k) - mouse.x, dy = m.ScreenY(kp.px.y()) - mouse.y;
        if (dx * dx + dy * dy >= best_d2) continue;
        best_d2 = dx * dx + dy * dy;
        best = {true, view, tc, person, j, ctx.state.frame, kp.px.x(), kp.px.y()};
      }
    }
  };
  for (size_t i = 0; i < det->segments.size(); ++i) {
    const Segment& seg = det->segments[i];
    const int person = PersonOf(ctx.state, tc, ctx.state.frame, static_cast<int>(i));
    if (!seg.pose || person < 0 || seg.mask.empty() || HasAttached(owners, person)) continue;
    consider(ShownPose(ctx.state, tc, static_cast<int>(i), *seg.pose, person), person);
  }
  for (size_t i = 0; i < det->poses.size(); ++i)
    if (owners[i] >= 0) consider(ShownPose(ctx.state, tc, -1, det->poses[i], owners[i]), owners[i]);
  return best;
}

SkeletonRef PlayerPanel::NearestUnassigned(const PanelContext& ctx, int view, const ViewMapping& m,
                                           ImVec2 mouse) const {
  const int tc = TrackerCamera(ctx, view);
  const FrameDetections* det = Detections(ctx.state, tc, ctx.state.frame);
  SkeletonRef best;
  if (!det) return best;
  const std::vector<int> owners = AttachedOwners(ctx.state, tc, ctx.state.frame, *det, m.image_w());
  float best_d2 = 10.f * 10.f;
  for (size_t i = 0; i < det->poses.size(); ++i) {
    if (owners[i] >= 0) continue;
    for (const Keypoint2D& kp : det->poses[i].joints) {
      if (!kp.present()) continue;
      for (int k : m.Shifts(kp.px.x(), kp.px.x())) {
        const float dx = m.ScreenX(kp.px.x(), k) - mouse.x, dy = m.ScreenY(kp.px.y()) - mouse.y;
        if (dx * dx + dy * dy >= best_d2) continue;
        best_d2 = dx * dx + dy * dy;
        best = {view, ctx.state.tracking.segments->cameras[tc], ctx.state.frame, static_cast<int>(i), m.image_w(),
                det->poses[i]};
      }
    }
  }
  return best;
}

void PlayerPanel::DrawOverlays(const PanelContext& ctx, int view, const ViewMapping& m, ImDrawList* dl) {
  const AppState& s = ctx.state;
  const OverlayToggles& o = ctx.view.player.overlays;
  const PlayerSelection& sel = ctx.view.player.selection;
  const JointRef& hover = ctx.view.player.hover_joint;
  const int tc = TrackerCamera(ctx, view);
  const int frame = s.frame;
  const FrameDetections* det = Detections(s, tc, frame);
  if (!det) return;
  const int W = m.image_w();

  // Outlines of this frame's segments (cached per frame).
  if (outline_frame_[view] != frame || outline_source_ != s.tracking.segments.get()) {
    outlines_[view].assign(det->segments.size(), {});
    for (size_t i = 0; i < det->segments.size(); ++i) {
      const WrappedMask& mk = det->segments[i].mask;
      if (mk.empty()) continue;
      cv::Mat1b crop = mk.crop.clone();
      cv::Mat1b padded;
      cv::copyMakeBorder(crop, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(padded, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (const auto& c : contours) {
        if (c.size() < 3) continue;
        std::vector<ImVec2> poly;
        for (const cv::Point& q : c) poly.emplace_back(float(mk.x0 + q.x - 1 + 0.5f), float(mk.y0 + q.y - 1 + 0.5f));
        outlines_[view][i].polygons.push_back(std::move(poly));
      }
    }
    outline_frame_[view] = frame;
    outline_source_ = s.tracking.segments.get();
  }

  const float scale = m.scale();
  const std::vector<int> owners = AttachedOwners(s, tc, frame, *det, W);
  struct PendingLabel {
    int person = -1;
    std::string text;
    ImVec2 anchor;  // top centre of the segment (screen)
    ScreenRect box;  // where the label would go on its own
  };
  std::vector<PendingLabel> labels;
  for (size_t i = 0; i < det->segments.size(); ++i) {
    const Segment& seg = det->segments[i];
    const WrappedMask& mk = seg.mask;
    if (mk.empty()) continue;
    const int person = PersonOf(s, tc, frame, static_cast<int>(i));
    const bool selected = sel.camera == tc && sel.segment == static_cast<int>(i) && sel.frame == frame;
    const bool person_selected = person >= 0 && person == sel.person;
    const std::vector<int> shifts = m.Shifts(mk.x0, mk.x0 + mk.crop.cols);
    for (int k : shifts) {
      if (o.fills) {
        const ImU32 fill = PersonColor(person, person_selected ? 0.42f : 0.26f);
        const int step = std::max(1, int(std::floor(1.0f / std::max(scale, 1e-3f))));
        for (int r = 0; r < mk.crop.rows; r += step) {
          const uchar* row = mk.crop.ptr<uchar>(r);
          int c = 0;
          while (c < mk.crop.cols) {
            while (c < mk.crop.cols && !row[c]) ++c;
            const int a = c;
            while (c < mk.crop.cols && row[c]) ++c;
            if (c > a)
              dl->AddRectFilled(ImVec2(m.ScreenX(mk.x0 + a, k), m.ScreenY(mk.y0 + r)),
                                ImVec2(m.ScreenX(mk.x0 + c, k), m.ScreenY(mk.y0 + std::min(r + step, mk.crop.rows))),
                                fill);
          }
        }
      }
      if (o.outlines || selected) {
        for (const auto& poly : outlines_[view][i].polygons) {
          if (selected) Polyline(dl, m, poly, k, IM_COL32(255, 255, 255, 255), 3.5f, true);
          Polyline(dl, m, poly, k, PersonColor(person), selected ? 1.5f : 1.5f, true);
        }
      }
      if (o.joints) {
        std::array<bool, kNumJoints> fixed{};
        auto draw_pose = [&](const Pose2D& pose, ImU32 col) {
          for (const Bone& b : kBones) {
            const Keypoint2D& pa = pose.joints[b.parent];
            const Keypoint2D& pb = pose.joints[b.child];
            if (!pa.present() || !pb.present()) continue;
            const double xa = UnwrapNear(pa.px.x(), mk.x0 + 0.5 * mk.crop.cols, W);
            const double xb = UnwrapNear(pb.px.x(), xa, W);
            dl->AddLine(ImVec2(m.ScreenX(xa, k), m.ScreenY(pa.px.y())), ImVec2(m.ScreenX(xb, k), m.ScreenY(pb.px.y())),
                        col, 2.f);
          }
          for (int ji = 0; ji < kNumJoints; ++ji) {
            const Keypoint2D& j = pose.joints[ji];
            if (!j.present()) continue;
            const double x = UnwrapNear(j.px.x(), mk.x0 + 0.5 * mk.crop.cols, W);
            const ImVec2 c(m.ScreenX(x, k), m.ScreenY(j.px.y()));
            dl->AddCircleFilled(c, 3.f, IM_COL32(255, 255, 255, 230));
            dl->AddCircle(c, 3.f, col, 0, 1.5f);
            if (fixed[ji]) dl->AddCircle(c, 6.f, IM_COL32(255, 220, 40, 255), 0, 2.f);  // a joint_fix
            if (hover.valid() && hover.view == view && hover.person == person && hover.joint == ji &&
                hover.frame == frame)
              dl->AddCircle(c, 8.f, IM_COL32(255, 255, 255, 255), 0, 1.5f);  // under the mouse
          }
        };
        std::array<bool, kNumJoints> deleted{};
        if (seg.pose && !HasAttached(owners, person)) {
          draw_pose(ShownPose(s, tc, static_cast<int>(i), *seg.pose, person, &fixed, &deleted), PersonColor(person));
          // Deleted joints (wrong / missing): a red cross where the detector put them.
          for (int ji = 0; ji < kNumJoints; ++ji) {
            const Keypoint2D& j = seg.pose->joints[ji];
            if (!deleted[ji] || !j.present()) continue;
            const double x = UnwrapNear(j.px.x(), mk.x0 + 0.5 * mk.crop.cols, W);
            const ImVec2 c(m.ScreenX(x, k), m.ScreenY(j.px.y()));
            const ImU32 red = IM_COL32(255, 60, 50, 255), dark = IM_COL32(20, 20, 20, 220);
            for (const auto& [col, t] : {std::pair<ImU32, float>{dark, 4.5f}, {red, 2.5f}}) {
              dl->AddLine(ImVec2(c.x - 6.f, c.y - 6.f), ImVec2(c.x + 6.f, c.y + 6.f), col, t);
              dl->AddLine(ImVec2(c.x - 6.f, c.y + 6.f), ImVec2(c.x + 6.f, c.y - 6.f), col, t);
            }
          }
        }
      }
      if (o.labels) {
        PendingLabel l;
        l.person = person;
        if (person >= 0) l.text = "P" + std::to_string(person);
        else l.text = "?";
        const ImVec2 ts = ImGui::CalcTextSize(l.text.c_str());
        l.anchor = ImVec2(m.ScreenX(mk.x0 + 0.5 * mk.crop.cols, k), m.ScreenY(mk.y0));
        l.box = {l.anchor.x - 0.5f * ts.x - 4.f, l.anchor.y - ts.y - 6.f, ts.x + 8.f, ts.y + 2.f};
        labels.push_back(std::move(l));
      }
    }
  }
  // Labels last, stacked where they would overlap (people side by side at one
  // azimuth), each moved one with a leader line to its segment.
  if (!labels.empty()) {
    std::vector<ScreenRect> boxes;
    for (const PendingLabel& l : labels) boxes.push_back(l.box);
    const std::vector<float> tops = StackLabels(boxes);
    for (size_t i = 0; i < labels.size(); ++i) {
      const PendingLabel& l = labels[i];
      const ImU32 col = PersonColor(l.person);
      const ImVec2 a(l.box.x, tops[i]), b(l.box.x + l.box.w, tops[i] + l.box.h);
      if (tops[i] < l.box.y - 0.5f) dl->AddLine(ImVec2(l.anchor.x, b.y), ImVec2(l.anchor.x, l.anchor.y - 2.f), col, 1.f);
      dl->AddRectFilled(a, b, IM_COL32(20, 22, 26, 200), 3.f);
      dl->AddRect(a, b, col, 3.f);
      dl->AddText(ImVec2(a.x + 4.f, a.y + 1.f), col, l.text.c_str());
    }
  }

  // Fitted 3D skeletons reprojected into this camera (white, outlined in the
  // identity's colour), each bone unwrapped so that it crosses the seam correctly.
  if (o.skeleton && s.tracking.fits) {
    const int ci = s.project->rig.Find(cameras_[view]);
    if (ci >= 0) {
      const RigCamera& cam = s.project->rig.cameras[ci];
      for (const PersonFit& pf : s.tracking.fits->people) {
        if (frame >= static_cast<int>(pf.frames.size()) || pf.frames[frame].status == FitStatus::kMissing) continue;
        const Pose3D& pose = pf.frames[frame].pose;
        std::array<std::optional<Eigen::Vector2d>, kNumJoints> px;
        for (int j = 0; j < kNumJoints; ++j)
          if (pose.valid[j]) px[j] = cam.ProjectWorld(pose.joints[j]);
        if (!px[kNeck]) continue;
        const double ref = px[kNeck]->x();
        for (int k : m.Shifts(ref - 0.25 * W, ref + 0.25 * W))
          for (const Bone& b : kBones) {
            if (!px[b.parent] || !px[b.child]) continue;
            const double xa = UnwrapNear(px[b.parent]->x(), ref, W), xb = UnwrapNear(px[b.child]->x(), xa, W);
            const ImVec2 a(m.ScreenX(xa, k), m.ScreenY(px[b.parent]->y()));
            const ImVec2 c(m.ScreenX(xb, k), m.ScreenY(px[b.child]->y()));
            dl->AddLine(a, c, PersonColor(pf.person_id), 4.f);
            dl->AddLine(a, c, IM_COL32(255, 255, 255, 235), 1.5f);
          }
      }
    }
  }

  // The ground truth's 2D joints in this camera (white dashed bones, hollow joints;
  // the simulation's ids), for checking detections, tracks and fits against it.
  if (o.ground_truth && s.tracking.ground_truth) {
    const GroundTruth& gt = *s.tracking.ground_truth;
    const int ci = s.project->rig.Find(cameras_[view]);
    if (ci >= 0 && ci < static_cast<int>(gt.joints2d.size()) && frame < static_cast<int>(gt.joints2d[ci].size()))
      for (const Pose2D& pose : gt.joints2d[ci][frame]) {
        int ref = -1;
        for (int j = 0; j < kNumJoints && ref < 0; ++j)
          if (pose.joints[j].present()) ref = j;
        if (ref < 0) continue;
        const double rx = pose.joints[ref].px.x();
        for (int k : m.Shifts(rx - 0.25 * W, rx + 0.25 * W)) {
          for (const Bone& b : kBones) {
            const Keypoint2D& pa = pose.joints[b.parent];
            const Keypoint2D& pb = pose.joints[b.child];
            if (!pa.present() || !pb.present()) continue;
            const double xa = UnwrapNear(pa.px.x(), rx, W), xb = UnwrapNear(pb.px.x(), xa, W);
            const ImVec2 a(m.ScreenX(xa, k), m.ScreenY(pa.px.y())), c(m.ScreenX(xb, k), m.ScreenY(pb.px.y()));
            const float len = std::hypot(c.x - a.x, c.y - a.y);
            const int dashes = std::max(1, static_cast<int>(len / 6.f));
            for (int d = 0; d < dashes; d += 2) {
              const float t0 = float(d) / dashes, t1 = std::min(1.f, float(d + 1) / dashes);
              dl->AddLine(ImVec2(a.x + (c.x - a.x) * t0, a.y + (c.y - a.y) * t0),
                          ImVec2(a.x + (c.x - a.x) * t1, a.y + (c.y - a.y) * t1), IM_COL32(255, 255, 255, 230), 1.5f);
            }
          }
          for (const Keypoint2D& j : pose.joints)
            if (j.present())
              dl->AddCircle(ImVec2(m.ScreenX(UnwrapNear(j.px.x(), rx, W), k), m.ScreenY(j.px.y())), 3.5f,
                            IM_COL32(255, 255, 255, 230), 0, 1.f);
        }
      }
  }

  // Unassigned 2D skeletons: grey, or in the person's colour once an edit gave them to
  // someone (kPoseAttach; then their joints are moved like that person's). The one
  // under the mouse in Move joints mode (A attaches it) is drawn brighter.
  if (o.joints) {
    const SkeletonRef& hs = ctx.view.player.hover_skeleton;
    for (size_t i = 0; i < det->poses.size(); ++i) {
      const int owner = owners[i];
      std::array<bool, kNumJoints> fixed{};
      const Pose2D pose = owner >= 0 ? ShownPose(s, tc, -1, det->poses[i], owner, &fixed) : det->poses[i];
      const bool hovered = owner < 0 && hs.valid() && hs.view == view && hs.frame == frame &&
                           hs.index == static_cast<int>(i);
      const ImU32 col = owner >= 0 ? PersonColor(owner) : hovered ? IM_COL32(255, 255, 255, 230) : IM_COL32(190, 190, 190, 160);
      for (int k : m.Shifts(0, W)) {
        for (const Bone& b : kBones) {
          const Keypoint2D& pa = pose.joints[b.parent];
          const Keypoint2D& pb = pose.joints[b.child];
          if (!pa.present() || !pb.present()) continue;
          const double xb = UnwrapNear(pb.px.x(), pa.px.x(), W);
          dl->AddLine(ImVec2(m.ScreenX(pa.px.x(), k), m.ScreenY(pa.px.y())),
                      ImVec2(m.ScreenX(xb, k), m.ScreenY(pb.px.y())), col, owner >= 0 || hovered ? 2.f : 1.5f);
        }
        if (owner < 0) continue;
        for (int ji = 0; ji < kNumJoints; ++ji) {
          const Keypoint2D& j = pose.joints[ji];
          if (!j.present()) continue;
          const ImVec2 c(m.ScreenX(j.px.x(), k), m.ScreenY(j.px.y()));
          dl->AddCircleFilled(c, 3.f, IM_COL32(255, 255, 255, 230));
          dl->AddCircle(c, 3.f, col, 0, 1.5f);
          if (fixed[ji]) dl->AddCircle(c, 6.f, IM_COL32(255, 220, 40, 255), 0, 2.f);
          if (hover.valid() && hover.view == view && hover.person == owner && hover.joint == ji && hover.frame == frame)
            dl->AddCircle(c, 8.f, IM_COL32(255, 255, 255, 255), 0, 1.5f);
        }
      }
    }
  }

  // The selected person's trail: foot point (bottom centre of the segment box) over the
  // last trail_frames frames, unwrapped frame to frame.
  if (o.trail && sel.person >= 0 && s.tracking.result) {
    std::vector<ImVec2> pts;
    double prev_x = 0;
    const int first = std::max(0, frame - ctx.view.player.trail_frames);
    for (int f = first; f <= frame; ++f) {
      const FrameDetections* d = Detections(s, tc, f);
      if (!d || f >= static_cast<int>(s.tracking.result->frames.size())) continue;
      const auto& sp = s.tracking.result->frames[f].segment_person[tc];
      for (size_t i = 0; i < sp.size() && i < d->segments.size(); ++i) {
        if (sp[i] != sel.person || d->segments[i].mask.empty()) continue;
        const WrappedMask& mk = d->segments[i].mask;
        double x = mk.x0 + 0.5 * mk.crop.cols;
        if (!pts.empty()) x = UnwrapNear(x, prev_x, W);
        prev_x = x;
        pts.emplace_back(float(x), float(mk.y0 + mk.crop.rows));
        break;
      }
    }
    if (pts.size() >= 2) {
      float lo = pts[0].x, hi = pts[0].x;
      for (const auto& q : pts) lo = std::min(lo, q.x), hi = std::max(hi, q.x);
      for (int k : m.Shifts(lo, hi)) {
        Polyline(dl, m, pts, k, IM_COL32(20, 20, 20, 200), 4.f, false);
        Polyline(dl, m, pts, k, PersonColor(sel.person), 2.f, false);
      }
    }
  }
}

void PlayerPanel::HandleViewInput(PanelContext& ctx, int view, const ViewMapping& m) {
  ImGuiIO& io = ImGui::GetIO();
  PlayerViewState& v = ctx.view.player.views[view];
  const ScreenRect& r = m.rect();
  const float span = m.u1() - m.u0();
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  if (hovered && io.MouseWheel != 0.f) {
    const float t = (io.MousePos.x - r.x) / r.w, tv = (io.MousePos.y - r.y) / r.h;
    const float u_mouse = m.u0() + t * span, v_mouse = m.v0() + tv * (m.v1() - m.v0());
    v.zoom = std::clamp(v.zoom * std::pow(1.25f, io.MouseWheel), 1.f, 16.f);
    const float ns = 1.f / v.zoom;
    v.pan_x = u_mouse - t * ns + 0.5f * ns - 0.5f - v.roll;
    v.pan_y = std::clamp(v_mouse - tv * ns + 0.5f * ns - 0.5f, -0.5f, 0.5f);
    if (v.zoom == 1.f) v.pan_x = v.pan_y = 0.f;
  }
  if (active && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 1.f) && io.KeyShift) {
    v.roll -= io.MouseDelta.x / r.w * span;
    v.roll -= std::floor(v.roll);
  }
  for (int b : {ImGuiMouseButton_Right, ImGuiMouseButton_Middle})
    if (active && ImGui::IsMouseDragging(b, 1.f)) {
      v.pan_x -= io.MouseDelta.x / r.w * span;
      v.pan_y = std::clamp(v.pan_y - io.MouseDelta.y / r.h * (m.v1() - m.v0()), -0.5f, 0.5f);
    }
  // Move joints (J mode, or Ctrl): a left press near a tracked person's 2D joint grabs
  // it; the drag moves it (wrap-aware: the image x under the mouse, through roll,
  // zoom and pan); the release adds one joint_fix edit.
  const bool joint_mode = ctx.view.player.move_joints || io.KeyCtrl;
  // Only on the tracking of the current edit list: the edit names that result's id.
  const bool can_grab = joint_mode && ctx.view.player.overlays.joints &&
                        ctx.state.tracking.Current(ctx.state.edits_version);
  if (hovered && can_grab && !io.KeyShift && ImGui::IsMouseClicked(ImGuiMouseButton_Left))
    drag_ = NearestJoint(ctx, view, m, io.MousePos);
  // The joint under the mouse (Delete marks it wrong / missing; the overlay rings it).
  JointRef& hover = ctx.view.player.hover_joint;
  if (hover.view == view) hover = {};
  SkeletonRef& hover_skeleton = ctx.view.player.hover_skeleton;
  if (hover_skeleton.view == view) hover_skeleton = {};
  if (hovered && can_grab && !drag_.active && !io.KeyShift) {
    const JointDrag near = NearestJoint(ctx, view, m, io.MousePos);
    if (near.active)
      hover = {view, ctx.state.tracking.segments->cameras[near.tracker_camera], near.person, near.joint, near.frame};
    else
      hover_skeleton = NearestUnassigned(ctx, view, m, io.MousePos);
  }
  bool joint_released = false;
  if (drag_.active && drag_.view == view) {
    if (drag_.frame != ctx.state.frame) {
      drag_ = {};  // the frame changed under the drag: nothing to fix
    } else if (ImGui::IsMouseDown(ImGuiMouseButton_Left) || ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      if (io.MouseDragMaxDistanceSqr[0] >= 4.f) {
        drag_.x = m.ImageX(io.MousePos.x);
        drag_.y = std::clamp(m.ImageY(io.MousePos.y), 0.0, double(m.image_h() - 1));
      }
      if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        if (io.MouseDragMaxDistanceSqr[0] >= 4.f)
          ctx.commands.Emplace<AddEditCommand>(MakeJointFix(drag_.person,
                                                            ctx.state.tracking.segments->cameras[drag_.tracker_camera],
                                                            drag_.frame, drag_.joint, drag_.x, drag_.y, m.image_w()));
        joint_released = io.MouseDragMaxDistanceSqr[0] >= 4.f;
        drag_ = {};
      }
    } else {
      drag_ = {};
    }
  }
  // A click (no drag) selects the segment under the mouse.
  if (hovered && !joint_released && ImGui::IsMouseReleased(ImGuiMouseButton_Left) && !io.KeyShift &&
      io.MouseDragMaxDistanceSqr[0] < 9.f) {
    PlayerSelection& sel = ctx.view.player.selection;
    const int tc = TrackerCamera(ctx, view);
    const FrameDetections* det = Detections(ctx.state, tc, ctx.state.frame);
    const double x = m.ImageX(io.MousePos.x), y = m.ImageY(io.MousePos.y);
    int best = -1, best_area = 0;
    if (det)
      for (size_t i = 0; i < det->segments.size(); ++i) {
        const WrappedMask& mk = det->segments[i].mask;
        if (mk.empty() || !mk.Contains(x, y)) continue;
        const int area = mk.Area();
        if (best < 0 || area < best_area) best = static_cast<int>(i), best_area = area;
      }
    if (best >= 0) {
      sel = {tc, best, ctx.state.frame, PersonOf(ctx.state, tc, ctx.state.frame, best)};
      if (sel.person >= 0) ctx.view.player.target_person = sel.person;
    } else {
      sel = {};
    }
  }
}

void PlayerPanel::DrawView(PanelContext& ctx, int view, ScreenRect avail) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const std::string& cam = cameras_[view];
  int w = 0, h = 0;
  if (const int ci = ctx.state.project->rig.Find(cam); ci >= 0 && ctx.state.project->rig.cameras[ci].model) {
    w = ctx.state.project->rig.cameras[ci].model->width();
    h = ctx.state.project->rig.cameras[ci].model->height();
  }
  if (textures_[view] && textures_[view]->width() > 0) {
    w = textures_[view]->width();
    h = textures_[view]->height();
  }
  if (w <= 0 || h <= 0) w = 2, h = 1;
  // Header line: camera name, roll, zoom, reset.
  const float header_h = ImGui::GetFrameHeight();
  PlayerViewState& v = ctx.view.player.views[view];
  ImGui::SetCursorScreenPos(ImVec2(avail.x, avail.y));
  ImGui::PushID(view);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(cam.c_str());
  ImGui::SameLine();
  ImGui::TextColored(kDim, "roll %3.0f\xC2\xB0  zoom %.1f\xC3\x97", v.roll * 360.f, v.zoom);
  ImGui::SameLine();
  if (ImGui::SmallButton("Reset view")) v = {};
  if (shown_frame_[view] >= 0 && shown_frame_[view] != ctx.state.frame) {
    ImGui::SameLine();
    ImGui::TextColored(kDim, "decoding\xE2\x80\xA6");
  }
  ScreenRect rect = FitRect(w, h, {avail.x, avail.y + header_h + 2.f, avail.w, avail.h - header_h - 2.f});
  rect.y = avail.y + header_h + 2.f;  // top-aligned: spare height goes to the timeline
  rects_[view] = rect;
  const ViewMapping m(w, h, rect, v);
  ImGui::SetCursorScreenPos(ImVec2(rect.x, rect.y));
  dl->AddRectFilled(ImVec2(rect.x, rect.y), ImVec2(rect.x + rect.w, rect.y + rect.h), IM_COL32(12, 13, 15, 255));
  if (textures_[view] && shown_frame_[view] >= 0) {
    const ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(textures_[view]->texture()));
    dl->AddImage(tex, ImVec2(rect.x, rect.y), ImVec2(rect.x + rect.w, rect.y + rect.h), ImVec2(m.u0(), m.v0()),
                 ImVec2(m.u1(), m.v1()));
  } else {
    const char* msg = video_error_.empty() ? (videos_ ? "decoding\xE2\x80\xA6" : "no video") : video_error_.c_str();
    const ImVec2 ts = ImGui::CalcTextSize(msg);
    dl->AddText(ImVec2(rect.x + 0.5f * (rect.w - ts.x), rect.y + 0.5f * (rect.h - ts.y)),
                ImGui::GetColorU32(ImGuiCol_TextDisabled), msg);
  }
  dl->PushClipRect(ImVec2(rect.x, rect.y), ImVec2(rect.x + rect.w, rect.y + rect.h), true);
  DrawOverlays(ctx, view, m, dl);
  dl->PopClipRect();
  ImGui::InvisibleButton("##view", ImVec2(std::max(1.f, rect.w), std::max(1.f, rect.h)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  HandleViewInput(ctx, view, m);
  ImGui::PopID();
}

void PlayerPanel::DrawEditBar(PanelContext& ctx) {
  PlayerSettings& p = ctx.view.player;
  PlayerSelection& sel = p.selection;
  const AppState& s = ctx.state;
  const bool has_seg = sel.camera >= 0 && sel.segment >= 0 && sel.frame == s.frame && s.tracking.segments;
  const bool has_person = sel.person >= 0;
  // Row 1: the selection and the edit parameters.
  ImGui::AlignTextToFramePadding();
  if (has_seg) {
    ImGui::Text("Selected: %s segment %d at frame %d", s.tracking.segments->cameras[sel.camera].c_str(), sel.segment,
                sel.frame);
    ImGui::SameLine();
    if (has_person) ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(PersonColor(sel.person)), "P%d", sel.person);
    else ImGui::TextColored(kDim, "(untracked)");
  } else if (has_person) {
    ImGui::Text("Selected:");
    ImGui::SameLine();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(PersonColor(sel.person)), "P%d", sel.person);
  } else {
    ImGui::TextColored(kDim, "Click a person in a view (or a timeline lane) to select them");
  }
  auto field = [](const char* label, const char* id, int* v, int min_value) {
    ImGui::SameLine(0, 18);
    ImGui::TextUnformatted(label);
    ImGui::SameLine(0, 4);
    ImGui::SetNextItemWidth(48);
    ImGui::InputInt(id, v, 0, 0);
    *v = std::max(min_value, *v);
  };
  ImGui::SameLine(0, 30);
  ImGui::TextColored(kDim, "Edit parameters:");
  field("P", "##target", &p.target_person, 0);
  field("other P", "##other", &p.other_person, 0);
  field("frames", "##occl", &p.occluded_frames, 1);

  // Row 2: one button per edit kind, each saying what it will do.
  auto emit = [&](EditKind kind) {
    if (auto e = EditFromSelection(kind, s, p)) ctx.commands.Emplace<AddEditCommand>(*e);
  };
  auto button = [&](const char* label, EditKind kind, const char* tip) {
    const bool ok = EditFromSelection(kind, s, p).has_value();
    ImGui::BeginDisabled(!ok);
    if (ImGui::Button(label)) emit(kind);
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", tip);
    ImGui::SameLine();
  };
  char l[6][64];
  std::snprintf(l[0], sizeof l[0], "Seed as P%d###seed", p.target_person);
  std::snprintf(l[1], sizeof l[1], "Reassign to P%d from here###reassign", p.target_person);
  std::snprintf(l[2], sizeof l[2], "Swap with P%d from here###swap", p.other_person);
  std::snprintf(l[3], sizeof l[3], "Split here, rest \xE2\x86\x92 P%d###split", p.other_person);
  std::snprintf(l[4], sizeof l[4], "Merge into P%d###merge", p.target_person);
  const bool use_range = p.range.valid() && p.range.person == sel.person;
  if (use_range)
    std::snprintf(l[5], sizeof l[5], "Occluded in frames %d\xE2\x80\x93%d###occluded", p.range.first, p.range.last);
  else
    std::snprintf(l[5], sizeof l[5], "Occluded for %d frames###occluded", p.occluded_frames);
  button(l[0], EditKind::kSeed, "S: this segment at this frame is person P (and their first appearance)");
  button(l[1], EditKind::kReassign, "R: from this frame on, the track through this segment is person P");
  button(l[2], EditKind::kSwap, "W: the selected person and the other id exchange identities from this frame");
  button(l[3], EditKind::kSplit, "X: the selected person's track from this frame on becomes the other id");
  button(l[4], EditKind::kMerge, "M: the selected person is person P (from this frame on)");
  button(l[5], EditKind::kOccluded,
         use_range ? "O: the selected person is absent (both cameras) over the frames picked on the timeline"
                   : "O: the selected person is absent (both cameras) for the next N frames "
                     "(or drag across their timeline lane to pick the frames)");
  ImGui::NewLine();
}

void PlayerPanel::Draw(PanelContext& ctx) {
  if (!ctx.state.HasProject()) {
    ImGui::TextDisabled("No project open.");
    return;
  }
  if (ctx.state.project_generation != picks_generation_) {  // another project: its ids are others
    picks_generation_ = ctx.state.project_generation;
    ctx.view.player.range = {};
    ctx.view.player.hover_joint = {};
    range_anchor_ = range_lane_ = -1;
  }
  SyncVideos(ctx);
  UpdateTextures(ctx);
  // A selected segment's identity follows the latest tracking result (e.g. after a
  // re-track), and a selection from another frame is only a person.
  PlayerSelection& sel = ctx.view.player.selection;
  if (sel.segment >= 0 && sel.frame == ctx.state.frame && ctx.state.tracking.result)
    sel.person = PersonOf(ctx.state, sel.camera, sel.frame, sel.segment);
  AdvancePlayback(ctx);
  if (cameras_.empty()) {
    ImGui::TextDisabled("This project has no videos yet.");
    return;
  }
  DrawToolbar(ctx);
  const int n_lanes = [&] {
    std::set<int> ids;
    if (ctx.state.tracking.result)
      for (const auto& f : ctx.state.tracking.result->frames)
        for (const auto& q : f.people) ids.insert(q.id);
    return static_cast<int>(ids.size());
  }();
  const float lane_h = 15.f;
  const float timeline_min_h = ImGui::GetFrameHeightWithSpacing() + 22.f + std::clamp(n_lanes, 1, 8) * lane_h + 8.f;
  const float edit_h = 2 * ImGui::GetFrameHeightWithSpacing();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float views_h = std::max(60.f, avail.y - timeline_min_h - edit_h - 6.f);
  const int n_views = std::min<int>(2, static_cast<int>(cameras_.size()));
  const float gap = 6.f;
  for (int v = 0; v < n_views; ++v) {
    ScreenRect r;
    if (ctx.view.player.stacked || n_views == 1)
      r = {origin.x, origin.y + v * (views_h + gap) / n_views, avail.x, (views_h - gap * (n_views - 1)) / n_views};
    else
      r = {origin.x + v * (avail.x + gap) / n_views, origin.y, (avail.x - gap * (n_views - 1)) / n_views, views_h};
    DrawView(ctx, v, r);
  }
  float bottom = origin.y;
  for (int v = 0; v < n_views; ++v) bottom = std::max(bottom, rects_[v].y + rects_[v].h);
  ImGui::SetCursorScreenPos(ImVec2(origin.x, bottom + 6.f));
  DrawEditBar(ctx);
  DrawTimeline(ctx, std::max(timeline_min_h, ImGui::GetContentRegionAvail().y));
}

}  // namespace panopose::ui
