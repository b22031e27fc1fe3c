#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "engine/fit/fit_inputs.h"
#include "engine/fit/fit_results_io.h"
#include "engine/skeleton/skeleton_def.h"
#include "engine/track/tracker.h"
#include "ui/actions.h"
#include "ui/line_renderer.h"
#include "ui/orbit_camera.h"
#include "ui/panels.h"
#include "ui/player_view.h"
#include "ui/render_target.h"

namespace panopose::ui {
namespace {

constexpr LineColor kGridMinor{0.28f, 0.30f, 0.34f, 0.7f};
constexpr LineColor kGridMajor{0.42f, 0.45f, 0.50f, 0.9f};
constexpr LineColor kInputCam{0.35f, 0.75f, 1.00f, 1.f};
constexpr LineColor kEvalCam{1.00f, 0.68f, 0.28f, 1.f};
constexpr LineColor kBaseline{0.35f, 0.75f, 1.00f, 0.45f};
// Ground truth: white, dashed bones and a small ring at every joint, so it never reads
// as one of the (coloured, solid) fitted identities.
constexpr LineColor kGroundTruth{0.96f, 0.96f, 0.96f, 0.95f};
constexpr double kDashM = 0.045, kGapM = 0.03;

void AddDashedLine(LineRenderer* lines, const Eigen::Vector3d& a, const Eigen::Vector3d& b, LineColor col) {
  const double len = (b - a).norm();
  if (len <= 0) return;
  const Eigen::Vector3d dir = (b - a) / len;
  for (double t = 0; t < len; t += kDashM + kGapM) lines->AddLine(a + t * dir, a + std::min(len, t + kDashM) * dir, col);
}

ImU32 ToImU32(LineColor c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a)); }

// The camera's forward direction in world: +X of the equirect body frame, +Z of the
// pinhole (OpenCV) frame.
Eigen::Vector3d Forward(const RigCamera& c) {
  const bool pinhole = c.model && c.model->kind() == CameraModelKind::kPinhole;
  return c.world_from_model.col(pinhole ? 2 : 0);
}

void BuildScene(const AppState& s, const ViewSettings& v, LineRenderer* lines) {
  lines->Clear();
  if (v.show_grid) lines->AddFloorGrid(10.0, 0.5, 2, kGridMinor, kGridMajor);
  lines->AddLine({0, 0, 0.001}, {1, 0, 0.001}, {0.95f, 0.30f, 0.30f, 1.f});
  lines->AddLine({0, 0, 0.001}, {0, 1, 0.001}, {0.40f, 0.90f, 0.40f, 1.f});
  lines->AddLine({0, 0, 0.001}, {0, 0, 1}, {0.40f, 0.55f, 1.00f, 1.f});
  if (!s.project) return;
  const Rig& rig = s.project->rig;
  for (const RigCamera& c : rig.cameras) {
    const LineColor col = c.role == CameraRole::kInput ? kInputCam : kEvalCam;
    const Eigen::Vector3d foot(c.position.x(), c.position.y(), 0.0);
    lines->AddLine(foot, c.position, col);                        // tripod
    lines->AddCircle(c.position, 0.18, 24, col);                  // 360° body
    lines->AddCircle(foot, 0.30, 24, {col.r, col.g, col.b, 0.5f});  // footprint
    Eigen::Vector3d f = Forward(c);
    lines->AddLine(c.position, c.position + 0.6 * f, col);  // facing
  }
  const std::vector<int> in = rig.InputCameras();
  for (size_t i = 0; i + 1 < in.size(); ++i)
    lines->AddLine(rig.cameras[in[i]].position, rig.cameras[in[i + 1]].position, kBaseline);
  // Fitted skeletons (results.skeletons) at the current frame in identity colours,
  // with the neck's trail over the player's trail length; coasting / single-view
  // frames are drawn fainter.
  const auto& fits = s.tracking.fits;
  if (fits && v.player.overlays.skeleton)
    for (const PersonFit& pf : fits->people) {
      if (s.frame < 0 || s.frame >= static_cast<int>(pf.frames.size())) continue;
      const FitFrame& ff = pf.frames[s.frame];
      const ImVec4 c = ImGui::ColorConvertU32ToFloat4(PersonColor(pf.person_id));
      const float a = ff.status == FitStatus::kFitted ? 1.f : 0.45f;
      const LineColor col{c.x, c.y, c.z, a};
      if (ff.status != FitStatus::kMissing)
        for (const Bone& b : kBones) {
          if (!ff.pose.valid[b.parent] || !ff.pose.valid[b.child]) continue;
          lines->AddLine(ff.pose.joints[b.parent], ff.pose.joints[b.child], col);
        }
      if (!v.player.overlays.trail) continue;
      const int first = std::max(0, s.frame - v.player.trail_frames);
      const LineColor trail{c.x, c.y, c.z, 0.4f};
      for (int f = first; f < s.frame; ++f) {
        const FitFrame& f0 = pf.frames[f];
        const FitFrame& f1 = pf.frames[f + 1];
        if (f0.status == FitStatus::kMissing || f1.status == FitStatus::kMissing) continue;
        if (!f0.pose.valid[kNeck] || !f1.pose.valid[kNeck]) continue;
        lines->AddLine(f0.pose.joints[kNeck], f1.pose.joints[kNeck], trail);
      }
    }
  // Ground-truth skeletons at the current frame (the project's ground_truth directory,
  // e.g. from `panopose synth`; their ids are the simulation's, not track ids).
  const auto& gt = s.tracking.ground_truth;
  if (gt && v.show_ground_truth)
    for (const auto& seq : gt->joints3d) {
      if (s.frame < 0 || s.frame >= static_cast<int>(seq.size())) continue;
      const Pose3D& pose = seq[s.frame];
      for (const Bone& b : kBones)
        if (pose.valid[b.parent] && pose.valid[b.child])
          AddDashedLine(lines, pose.joints[b.parent], pose.joints[b.child], kGroundTruth);
      for (int j = 0; j < kNumJoints; ++j)
        if (pose.valid[j]) lines->AddCircle(pose.joints[j], 0.025, 8, kGroundTruth);
    }
  // Tracked people at the current frame: a floor circle and a 1.7 m post at the
  // tracker's floor point, in the identity's colour.
  const auto& result = s.tracking.result;
  if (result && s.frame >= 0 && s.frame < static_cast<int>(result->frames.size()))
    for (const TrackedPerson& p : result->frames[s.frame].people) {
      if (!p.floor_valid) continue;
      const ImVec4 c = ImGui::ColorConvertU32ToFloat4(PersonColor(p.id));
      const LineColor col{c.x, c.y, c.z, 1.f};
      const Eigen::Vector3d foot(p.floor.x(), p.floor.y(), 0.0);
      lines->AddCircle(foot, 0.25, 24, col);
      lines->AddLine(foot, foot + Eigen::Vector3d(0, 0, 1.7), col);
    }
}

}  // namespace

View3DPanel::View3DPanel() = default;
View3DPanel::~View3DPanel() = default;

void View3DPanel::Draw(PanelContext& ctx) {
  const ImVec2 size = ImGui::GetContentRegionAvail();
  if (size.x < 8 || size.y < 8) return;
  if (!lines_) {
    lines_ = std::make_unique<LineRenderer>();
    target_ = std::make_unique<RenderTarget>();
  }
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  const int w = std::max(1, static_cast<int>(size.x * scale.x));
  const int h = std::max(1, static_cast<int>(size.y * scale.y));
  target_->Resize(w, h);

  // Interaction first, so this frame already shows its effect.
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("view3d", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  OrbitView& orbit = ctx.view.orbit;
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.f))
      OrbitRotate(&orbit, io.MouseDelta.x, io.MouseDelta.y);
    else if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.f) ||
             ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.f))
      OrbitPan(&orbit, io.MouseDelta.x, io.MouseDelta.y, size.y);
  }
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0.f) OrbitZoom(&orbit, io.MouseWheel);
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) orbit = OrbitView{};
  }

  const Eigen::Matrix4d clip_from_world =
      PerspectiveMatrix(45.0, size.x / size.y, 0.05, 200.0) * OrbitViewMatrix(orbit);
  clip_from_world_ = clip_from_world;
  origin_ = Eigen::Vector2d(p0.x, p0.y);
  size_ = Eigen::Vector2d(size.x, size.y);
  BuildScene(ctx.state, ctx.view, lines_.get());
  target_->Bind();
  glClearColor(0.105f, 0.115f, 0.135f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  lines_->Draw(clip_from_world.cast<float>());
  target_->Unbind();

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  // The texture's first row is the bottom one: flip v.
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(target_->texture())), p0, p1,
               ImVec2(0, 1), ImVec2(1, 0));

  // Labels and hints drawn by ImGui over the image.
  const Eigen::Vector2d vp(size.x, size.y);
  if (ctx.state.project && ctx.view.show_camera_labels) {
    for (const RigCamera& c : ctx.state.project->rig.cameras) {
      Eigen::Vector2d px;
      if (!ProjectToViewport(clip_from_world, c.position + Eigen::Vector3d(0, 0, 0.3), vp, &px))
        continue;
      const LineColor col = c.role == CameraRole::kInput ? kInputCam : kEvalCam;
      const ImVec2 ts = ImGui::CalcTextSize(c.name.c_str());
      dl->AddText(ImVec2(p0.x + float(px.x()) - ts.x * 0.5f, p0.y + float(px.y()) - ts.y),
                  ToImU32(col), c.name.c_str());
    }
  }
  // Identity labels: above the tracked floor post, else (a person seen by one camera
  // has no floor point) above the fitted skeleton's head; stacked where they overlap.
  struct Label {
    int id;
    std::string text;
  };
  std::vector<Label> labels;
  std::vector<ScreenRect> boxes;
  std::set<int> labelled;
  auto add_label = [&](int id, const Eigen::Vector3d& at) {
    Eigen::Vector2d px;
    if (labelled.count(id) || !ProjectToViewport(clip_from_world, at, vp, &px)) return;
    labelled.insert(id);
    Label l{id, "P" + std::to_string(id)};
    const ImVec2 ts = ImGui::CalcTextSize(l.text.c_str());
    boxes.push_back({p0.x + float(px.x()) - ts.x * 0.5f, p0.y + float(px.y()) - ts.y, ts.x, ts.y});
    labels.push_back(std::move(l));
  };
  const auto& result = ctx.state.tracking.result;
  const int frame = ctx.state.frame;
  if (result && frame >= 0 && frame < static_cast<int>(result->frames.size()))
    for (const TrackedPerson& p : result->frames[frame].people)
      if (p.floor_valid) add_label(p.id, Eigen::Vector3d(p.floor.x(), p.floor.y(), 1.85));
  const auto& fits = ctx.state.tracking.fits;
  if (fits && ctx.view.player.overlays.skeleton)
    for (const PersonFit& pf : fits->people) {
      if (frame < 0 || frame >= static_cast<int>(pf.frames.size())) continue;
      const FitFrame& ff = pf.frames[frame];
      if (ff.status == FitStatus::kMissing) continue;
      int top = -1;
      for (int j = 0; j < kNumJoints; ++j)
        if (ff.pose.valid[j] && (top < 0 || ff.pose.joints[j].z() > ff.pose.joints[top].z())) top = j;
      if (top >= 0) add_label(pf.person_id, ff.pose.joints[top] + Eigen::Vector3d(0, 0, 0.25));
    }
  const std::vector<float> tops = StackLabels(boxes);
  for (size_t i = 0; i < labels.size(); ++i)
    dl->AddText(ImVec2(boxes[i].x, tops[i]), PersonColor(labels[i].id), labels[i].text.c_str());
  const ImU32 hint = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  const char* title =
      !ctx.state.project ? "No project: floor grid only"
      : ctx.state.tracking.fits
          ? "Rig (input cameras blue, evaluation orange), fitted skeletons and tracked floor points"
      : result ? "Rig (input cameras blue, evaluation orange) and tracked floor points"
               : "Rig (input cameras blue, evaluation orange)";
  dl->AddText(ImVec2(p0.x + 10, p0.y + 8), ImGui::GetColorU32(ImGuiCol_Text), title);
  if (ctx.state.tracking.ground_truth) {
    const std::string gt_line = std::string("Ground truth: white dashed skeletons (") +
                                ShortcutKeys(Action::kToggleGroundTruth) + " shows / hides)";
    dl->AddText(ImVec2(p0.x + 10, p0.y + 8 + ImGui::GetTextLineHeightWithSpacing()), ToImU32(kGroundTruth),
                gt_line.c_str());
  }
  dl->AddText(ImVec2(p0.x + 10, p1.y - ImGui::GetTextLineHeight() - 8), hint,
              "Left drag: orbit   Right drag: pan   Wheel: zoom   Double click: reset   "
              "Grid: 1 m");
}

bool View3DPanel::ProjectToScreen(const Eigen::Vector3d& world, Eigen::Vector2d* screen) const {
  if (size_.x() <= 0 || !ProjectToViewport(clip_from_world_, world, size_, screen)) return false;
  *screen += origin_;
  return true;
}

}  // namespace panopose::ui
