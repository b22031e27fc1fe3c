// The Player's timeline (PlayerPanel::DrawTimeline): transport controls, a frame
// ruler to scrub, and one lane per identity showing where the tracker has them
// (both cameras / one camera), where the user marked them occluded, and where edits
// name them. Clicking a lane jumps to that frame and selects the identity; dragging
// across a lane (or Shift + click) picks a frame range of that identity and offers
// "Mark occluded" for it (one undoable occluded edit). The tracker's automatic
// identity repairs (TrackFrame::repairs) are orange marks under both identities'
// lanes, described when hovered; the transport's repair buttons (Ctrl+Left / Right)
// step from one to the next.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <imgui.h>

#include "engine/track/tracker.h"
#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/player_panel.h"
#include "ui/tracking.h"

namespace panopose::ui {
namespace {

// Per identity, per frame: 0 absent, 1 one camera, 2 both cameras.
std::map<int, std::vector<char>> Lanes(const TrackResult& r) {
  std::map<int, std::vector<char>> lanes;
  const int n = static_cast<int>(r.frames.size());
  for (int f = 0; f < n; ++f)
    for (const TrackedPerson& p : r.frames[f].people) {
      auto& lane = lanes[p.id];
      if (lane.empty()) lane.assign(n, 0);
      lane[f] = static_cast<char>((p.segment[0] >= 0) + (p.segment[1] >= 0));
    }
  return lanes;
}

ScreenRect ItemRect() {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  return {a.x, a.y, b.x - a.x, b.y - a.y};
}

}  // namespace

void PlayerPanel::DrawTimeline(PanelContext& ctx, float height) {
  const AppState& s = ctx.state;
  PlayerSettings& p = ctx.view.player;
  const int n = s.FrameCount();
  // Transport.
  if (ImGui::Button("|<")) ctx.commands.Emplace<SetFrameCommand>(0);
  ImGui::SameLine();
  if (ImGui::Button("<")) ctx.commands.Emplace<SetFrameCommand>(s.frame - 1);
  ImGui::SameLine();
  if (ImGui::Button(p.playing ? "Pause" : "Play", ImVec2(64, 0))) p.playing = !p.playing;
  ImGui::SameLine();
  if (ImGui::Button(">")) ctx.commands.Emplace<SetFrameCommand>(s.frame + 1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) ctx.commands.Emplace<SetFrameCommand>(n - 1);
  ImGui::SameLine();
  // Automatic identity repairs: per identity the frames of those naming it, how many
  // there are, and a step to the previous / next one.
  std::map<int, std::vector<int>> repair_frames;
  int repair_count = 0;
  if (s.tracking.result)
    for (int f = 0; f < n && f < static_cast<int>(s.tracking.result->frames.size()); ++f)
      for (const TrackRepair& r : s.tracking.result->frames[f].repairs) {
        ++repair_count;
        for (int id : {r.a, r.b}) {
          auto& frames = repair_frames[id];
          if (frames.empty() || frames.back() != f) frames.push_back(f);
        }
      }
  if (repair_count > 0) {
    ImGui::PushID("repairs");
    if (ImGui::Button("<R")) Trigger(Action::kPrevRepair, ctx);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Previous automatic identity repair (%s)", ShortcutKeys(Action::kPrevRepair));
    repair_buttons_[0] = ItemRect();
    ImGui::SameLine(0, 2);
    if (ImGui::Button("R>")) Trigger(Action::kNextRepair, ctx);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Next automatic identity repair (%s). The tracker exchanged or moved identities in %d "
                        "place(s) on its own: check them.",
                        ShortcutKeys(Action::kNextRepair), repair_count);
    repair_buttons_[1] = ItemRect();
    ImGui::PopID();
    ImGui::SameLine();
  } else {
    repair_buttons_ = {};
  }
  int frame = s.frame;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##frame", &frame, 0, std::max(0, n - 1), "frame %d") && frame != s.frame)
    ctx.commands.Emplace<SetFrameCommand>(frame);

  // Lanes.
  std::map<int, std::vector<char>> lanes;
  if (s.tracking.result) lanes = Lanes(*s.tracking.result);
  const float label_w = 44.f, lane_h = 15.f, ruler_h = 18.f;
  ImGui::BeginChild("timeline_lanes", ImVec2(0, std::max(ruler_h + lane_h, height - ImGui::GetFrameHeightWithSpacing())),
                    false);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 o = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x - label_w - 4.f;
  const float x0 = o.x + label_w;
  auto fx = [&](double f) { return x0 + float(f / std::max(1, n)) * w; };
  // Ruler: ticks every 10 / 50 frames; drag to scrub.
  dl->AddRectFilled(ImVec2(x0, o.y), ImVec2(x0 + w, o.y + ruler_h), IM_COL32(36, 39, 45, 255));
  // About 40 minor ticks at most, on a 1-2-5 sequence; a labelled major tick every 5.
  int minor = 1;
  for (int step : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000})
    if (n / step <= 40) {
      minor = step;
      break;
    }
  const int major = minor * 5;
  for (int f = 0; f < n; f += minor) {
    const bool big = f % major == 0;
    dl->AddLine(ImVec2(fx(f), o.y + (big ? 2.f : 10.f)), ImVec2(fx(f), o.y + ruler_h), IM_COL32(120, 125, 135, 255));
    if (big) {
      char t[16];
      std::snprintf(t, sizeof t, "%d", f);
      dl->AddText(ImVec2(fx(f) + 3.f, o.y), IM_COL32(150, 155, 165, 255), t);
    }
  }
  ImGui::SetCursorScreenPos(ImVec2(x0, o.y));
  ImGui::InvisibleButton("##ruler", ImVec2(std::max(1.f, w), ruler_h));
  if (ImGui::IsItemActive() && n > 0) {
    const int f = std::clamp(int((ImGui::GetIO().MousePos.x - x0) / w * n), 0, n - 1);
    if (f != s.frame) ctx.commands.Emplace<SetFrameCommand>(f);
  }
  float y = o.y + ruler_h + 2.f;
  bool open_range_menu = false;
  lane_rects_.clear();
  if (lanes.empty()) {
    dl->AddText(ImVec2(x0 + 6.f, y), ImGui::GetColorU32(ImGuiCol_TextDisabled),
                s.tracking.result ? "nobody tracked" : "no tracking yet");
    y += lane_h;
  }
  for (const auto& [id, lane] : lanes) {
    char label[16];
    std::snprintf(label, sizeof label, "P%d", id);
    const bool selected = p.selection.person == id;
    if (selected) dl->AddRectFilled(ImVec2(o.x, y), ImVec2(x0 + w, y + lane_h), IM_COL32(255, 255, 255, 22));
    dl->AddText(ImVec2(o.x + 4.f, y - 1.f), PersonColor(id), label);
    dl->AddRectFilled(ImVec2(x0, y + 2.f), ImVec2(x0 + w, y + lane_h - 2.f), IM_COL32(30, 32, 37, 255));
    // Runs of equal state.
    for (int a = 0; a < n && a < static_cast<int>(lane.size());) {
      int b = a;
      while (b < static_cast<int>(lane.size()) && lane[b] == lane[a]) ++b;
      if (lane[a] > 0)
        dl->AddRectFilled(ImVec2(fx(a), y + 3.f), ImVec2(std::max(fx(b), fx(a) + 1.f), y + lane_h - 3.f),
                          PersonColor(id, lane[a] == 2 ? 0.95f : 0.45f));
      a = b;
    }
    // Edits naming this identity: occluded ranges hatched, others as ticks.
    for (const Edit& e : s.project->edits) {
      if (e.person != id && e.other_person != id) continue;
      if (e.kind == EditKind::kOccluded) {
        const float a = fx(e.frame), b = fx(e.frame_end + 1);
        dl->AddRect(ImVec2(a, y + 2.f), ImVec2(b, y + lane_h - 2.f), IM_COL32(230, 230, 230, 200));
        dl->PushClipRect(ImVec2(a, y + 2.f), ImVec2(b, y + lane_h - 2.f), true);
        for (float hx = a - lane_h; hx < b; hx += 6.f)
          dl->AddLine(ImVec2(hx, y + lane_h - 2.f), ImVec2(hx + lane_h - 4.f, y + 2.f), IM_COL32(230, 230, 230, 150));
        dl->PopClipRect();
      } else {
        const float ex = fx(e.frame + 0.5);
        dl->AddTriangleFilled(ImVec2(ex - 4.f, y), ImVec2(ex + 4.f, y), ImVec2(ex, y + 6.f), IM_COL32(255, 255, 255, 255));
      }
    }
    // Automatic repairs naming this identity: an orange mark under the lane, with a
    // dark rim so it shows on any identity's colour.
    const auto repairs_it = repair_frames.find(id);
    static const std::vector<int> kNoRepairs;
    const std::vector<int>& my_repairs = repairs_it == repair_frames.end() ? kNoRepairs : repairs_it->second;
    for (int f : my_repairs) {
      const float rx = fx(f + 0.5);
      const ImVec2 t0(rx - 4.5f, y + lane_h), t1(rx + 4.5f, y + lane_h), t2(rx, y + lane_h - 8.f);
      dl->AddTriangleFilled(t0, t1, t2, IM_COL32(255, 140, 30, 255));
      dl->AddTriangle(t0, t1, t2, IM_COL32(15, 15, 20, 255), 1.5f);
    }
    // The picked range of this identity.
    if (p.range.valid() && p.range.person == id) {
      const float a = fx(p.range.first), b = std::max(fx(p.range.last + 1), a + 2.f);
      dl->AddRectFilled(ImVec2(a, y + 1.f), ImVec2(b, y + lane_h - 1.f), IM_COL32(255, 210, 80, 70));
      dl->AddRect(ImVec2(a, y + 1.f), ImVec2(b, y + lane_h - 1.f), IM_COL32(255, 210, 80, 255), 0.f, 0, 1.5f);
    }
    lane_rects_[id] = {x0, y, w, lane_h};
    ImGui::SetCursorScreenPos(ImVec2(x0, y));
    ImGui::PushID(id);
    ImGui::InvisibleButton("##lane", ImVec2(std::max(1.f, w), lane_h));
    const ImGuiIO& io = ImGui::GetIO();
    const int f_mouse = n > 0 ? std::clamp(int((io.MousePos.x - x0) / w * n), 0, n - 1) : 0;
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && n > 0) {
      if (io.KeyShift) {  // Shift + click: from the current frame to here
        p.range = {id, std::min(s.frame, f_mouse), std::max(s.frame, f_mouse)};
        open_range_menu = true;
      } else {
        ctx.commands.Emplace<SetFrameCommand>(f_mouse);
        p.range = {};  // a click starts a new pick
        range_anchor_ = f_mouse;
        range_lane_ = id;
      }
      p.selection = {};
      p.selection.person = id;
    }
    // A drag across the lane picks [anchor, mouse].
    if (ImGui::IsItemActive() && range_lane_ == id && range_anchor_ >= 0 &&
        ImGui::IsMouseDragging(ImGuiMouseButton_Left, 4.f))
      p.range = {id, std::min(range_anchor_, f_mouse), std::max(range_anchor_, f_mouse)};
    if (ImGui::IsItemDeactivated() && range_lane_ == id) {
      if (p.range.person == id && io.MouseDragMaxDistanceSqr[0] >= 16.f) open_range_menu = true;
      range_anchor_ = range_lane_ = -1;
    }
    if (ImGui::IsItemHovered() && !ImGui::IsItemActive()) {
      // A repair within 3 px of the mouse is described; else the lane's help.
      int near = -1;
      for (int f : my_repairs)
        if (std::abs(fx(f + 0.5) - io.MousePos.x) <= 3.f + 0.5f * w / std::max(1, n)) near = f;
      if (near >= 0) {
        std::string text = "Frame " + std::to_string(near) + ": automatic identity repair";
        for (const TrackRepair& r : s.tracking.result->frames[near].repairs)
          if (r.a == id || r.b == id)
            text += "\n" + DescribeRepair(r, s.tracking.segments ? s.tracking.segments->cameras
                                                                 : std::array<std::string, 2>{});
        text += "\nClick to go there and check it; swap or reassign if it is wrong.";
        ImGui::SetTooltip("%s", text.c_str());
      } else {
        ImGui::SetTooltip(
            "P%d: click to jump there and select; drag (or Shift + click) to pick frames to mark occluded", id);
      }
    }
    ImGui::PopID();
    y += lane_h;
  }
  // The picked range's menu, at the mouse where the drag ended.
  if (open_range_menu) ImGui::OpenPopup("##range_menu");
  range_menu_open_ = false;
  if (ImGui::BeginPopup("##range_menu")) {
    range_menu_open_ = true;
    if (p.range.valid()) {
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(PersonColor(p.range.person)), "P%d", p.range.person);
      ImGui::SameLine();
      ImGui::Text("frames %d\xE2\x80\x93%d (%d frames)", p.range.first, p.range.last, p.range.last - p.range.first + 1);
      char label[64];
      std::snprintf(label, sizeof label, "Mark P%d occluded in these frames", p.range.person);
      if (ImGui::MenuItem(label, ShortcutKeys(Action::kOccludeSelection))) {
        Edit e;
        e.kind = EditKind::kOccluded;
        e.person = p.range.person;
        e.frame = p.range.first;
        e.frame_end = p.range.last;
        ctx.commands.Emplace<AddEditCommand>(e);
        p.range = {};
      }
      const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
      range_menu_item_ = {a.x, a.y, b.x - a.x, b.y - a.y};
      if (ImGui::MenuItem("Clear the range")) p.range = {};
    } else {
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  // Playhead.
  const float px = fx(s.frame + 0.5);
  dl->AddLine(ImVec2(px, o.y), ImVec2(px, y), IM_COL32(255, 210, 80, 255), 2.f);
  ImGui::SetCursorScreenPos(ImVec2(o.x, y));
  ImGui::Dummy(ImVec2(1, 2));
  ImGui::EndChild();
}

}  // namespace panopose::ui
