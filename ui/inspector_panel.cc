// The inspector: what the tracker and the fitter decided for the selected person,
// frame by frame. Read-only; the only thing it emits is "go to frame".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/fit/fit_results_io.h"
#include "engine/skeleton/skeleton_def.h"
#include "engine/track/temporal_cost.h"
#include "engine/track/tracker.h"
#include "ui/app_commands.h"
#include "ui/panels.h"

namespace panopose::ui {
namespace {

constexpr ImU32 kCamColour[2] = {IM_COL32(90, 190, 255, 255), IM_COL32(255, 170, 70, 255)};
constexpr ImU32 kPairColour = IM_COL32(170, 230, 120, 255);
constexpr ImU32 kResidualColour = IM_COL32(230, 120, 230, 255);

struct Series {
  const char* label;
  ImU32 colour;
  std::vector<float> values;  // per frame; < 0 = no value (drawn as a gap)
};

// A line plot over the whole sequence with gaps, a current-frame marker, an
// optional threshold line; a click moves to the clicked frame. Returns the hovered
// frame or -1.
int PlotOverFrames(PanelContext& ctx, const char* id, const std::vector<Series>& series, int frames,
                   float threshold, const char* unit) {
  const float width = std::max(100.f, ImGui::GetContentRegionAvail().x);
  const float height = 90.f;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(id, ImVec2(width, height));
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 p1(p0.x + width, p0.y + height);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, ImGui::GetColorU32(ImGuiCol_FrameBg));
  float vmax = threshold > 0 ? threshold * 1.5f : 0.f;
  for (const Series& s : series)
    for (float v : s.values) vmax = std::max(vmax, v);
  if (vmax <= 0) vmax = 1;
  const float n = static_cast<float>(std::max(1, frames - 1));
  auto X = [&](int f) { return p0.x + 2 + (width - 4) * f / n; };
  auto Y = [&](float v) { return p1.y - 2 - (height - 4) * std::min(v, vmax) / vmax; };
  if (threshold > 0)
    dl->AddLine(ImVec2(p0.x, Y(threshold)), ImVec2(p1.x, Y(threshold)), IM_COL32(255, 80, 80, 140));
  for (const Series& s : series)
    for (int f = 1; f < static_cast<int>(s.values.size()); ++f) {
      const float a = s.values[f - 1], b = s.values[f];
      if (a < 0 || b < 0) {
        if (b >= 0) dl->AddCircleFilled(ImVec2(X(f), Y(b)), 1.5f, s.colour);
        continue;
      }
      dl->AddLine(ImVec2(X(f - 1), Y(a)), ImVec2(X(f), Y(b)), s.colour, 1.5f);
    }
  const int cur = ctx.state.frame;
  dl->AddLine(ImVec2(X(cur), p0.y), ImVec2(X(cur), p1.y), IM_COL32(255, 220, 60, 220));
  char top[32];
  std::snprintf(top, sizeof top, "%.3g %s", vmax, unit);
  dl->AddText(ImVec2(p0.x + 4, p0.y + 2), ImGui::GetColorU32(ImGuiCol_TextDisabled), top);
  int hovered_frame = -1;
  if (hovered) {
    const float t = (ImGui::GetIO().MousePos.x - p0.x - 2) / (width - 4);
    hovered_frame = std::clamp(static_cast<int>(std::lround(t * n)), 0, frames - 1);
    std::string tip = "frame " + std::to_string(hovered_frame);
    for (const Series& s : series) {
      char line[64];
      const float v = hovered_frame < static_cast<int>(s.values.size()) ? s.values[hovered_frame] : -1.f;
      if (v >= 0) std::snprintf(line, sizeof line, "\n%s: %.3f", s.label, v);
      else std::snprintf(line, sizeof line, "\n%s: -", s.label);
      tip += line;
    }
    ImGui::SetTooltip("%s", tip.c_str());
    if (ImGui::IsItemClicked()) ctx.commands.Push(std::make_unique<SetFrameCommand>(hovered_frame));
  }
  // Legend.
  for (size_t i = 0; i < series.size(); ++i) {
    if (i) ImGui::SameLine();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(series[i].colour), "%s", series[i].label);
  }
  return hovered_frame;
}

const TrackedPerson* Find(const TrackFrame& f, int id) {
  for (const TrackedPerson& p : f.people)
    if (p.id == id) return &p;
  return nullptr;
}

}  // namespace

std::string InspectorFitFrameLine(const FitFrame& ff, int index) {
  std::string how;
  auto add = [&](const std::string& part) { how += (how.empty() ? "" : ", ") + part; };
  if (ff.backward) add("backward pass");
  if (ff.floor_legs) add(std::to_string(ff.floor_legs) + " leg(s) from the other pass, nearer the floor");
  if (std::abs(ff.floor_rebase_m) >= 0.005) {  // what "%+.2f" shows
    char buf[64];
    std::snprintf(buf, sizeof buf, "root target moved %+.2f m to the floor depth", ff.floor_rebase_m);
    add(buf);
  }
  if (ff.swapped_groups) add(std::to_string(ff.swapped_groups) + " left/right group(s) un-swapped");
  if (ff.mirrored_groups) add("mirrored skeleton");
  if (ff.turned) add("turned");
  if (ff.restarted) add("restarted from the triangulation");
  return "Frame " + std::to_string(index) + ": " + ToString(ff.status) + (how.empty() ? "" : "; " + how);
}

void InspectorPanel::Draw(PanelContext& ctx) {
  if (!ctx.view.show_inspector) return;
  const ImVec2 ds = ctx.layout.display_size;
  ImGui::SetNextWindowPos(ImVec2(ds.x - 16, 60), ImGuiCond_Appearing, ImVec2(1, 0));
  ImGui::SetNextWindowSize(ImVec2(500, std::min(720.f, ds.y - 120)), ImGuiCond_Appearing);
  const int person = ctx.view.player.selection.person;
  char title[64];
  if (person >= 0) std::snprintf(title, sizeof title, "Inspector \xE2\x80\x94 P%d###inspector", person);
  else std::snprintf(title, sizeof title, "Inspector###inspector");
  if (!ImGui::Begin(title, &ctx.view.show_inspector, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::End();
    return;
  }
  const AppState& s = ctx.state;
  const auto& result = s.tracking.result;
  if (!s.project) {
    ImGui::TextDisabled("No project.");
  } else if (person < 0) {
    ImGui::TextWrapped("Select a person in the Player (click a segment, or a lane of the timeline).");
  } else if (!result) {
    ImGui::TextDisabled("Tracking has not finished yet.");
  } else if (result->frames.empty()) {
    ImGui::TextDisabled("The project has no frames.");
  } else {
    const int frames = static_cast<int>(result->frames.size());
    // ---- tracking
    std::vector<Series> temporal = {{"eq. 6 F cam a", kCamColour[0], {}}, {"eq. 6 F cam b", kCamColour[1], {}}};
    std::vector<Series> pair = {{"eq. 3 C(i,j)", kPairColour, {}}};
    int seen[2] = {0, 0}, both = 0, first = -1, last = -1;
    for (int f = 0; f < frames; ++f) {
      const TrackedPerson* p = Find(result->frames[f], person);
      for (int c = 0; c < 2; ++c) temporal[c].values.push_back(p ? static_cast<float>(p->terms.temporal[c]) : -1.f);
      pair[0].values.push_back(p ? static_cast<float>(p->terms.pair) : -1.f);
      if (!p) continue;
      const bool a = p->segment[0] >= 0, b = p->segment[1] >= 0;
      seen[0] += a, seen[1] += b, both += a && b;
      if (a || b) {
        if (first < 0) first = f;
        last = f;
      }
    }
    if (ImGui::CollapsingHeader("Tracking", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::Text("Seen: cam a %d, cam b %d, both %d of %d frames; first %d, last %d", seen[0], seen[1], both,
                  frames, first, last);
      const double reject = TemporalRejectCost(s.project->settings.track);
      PlotOverFrames(ctx, "##temporal", temporal, frames, static_cast<float>(reject), "");
      ImGui::TextDisabled("red line: the rejection gate -ln(%.2g) = %.2f", s.project->settings.track.reject_threshold,
                          reject);
      PlotOverFrames(ctx, "##pair", pair, frames, 0.f, "");
      const int cur = std::clamp(s.frame, 0, frames - 1);
      if (const TrackedPerson* p = Find(result->frames[cur], person)) {
        const AssociationTerms& t = p->terms;
        ImGui::Text("segments: cam a %d, cam b %d (-1: not seen)", p->segment[0], p->segment[1]);
        if (ImGui::BeginTable("terms", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
          const std::string head = "frame " + std::to_string(cur);
          ImGui::TableSetupColumn(head.c_str());
          ImGui::TableSetupColumn("cam a");
          ImGui::TableSetupColumn("cam b");
          ImGui::TableHeadersRow();
          auto row = [](const char* name, const std::array<double, 2>& v) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(name);
            for (int c = 0; c < 2; ++c) {
              ImGui::TableSetColumnIndex(c + 1);
              if (v[c] >= 0) ImGui::Text("%.3f", v[c]);
              else ImGui::TextDisabled("-");
            }
          };
          row("F (eq. 6)", t.temporal);
          row("Phi_P col_reg(s_n, s_n-1)", t.app_prev);
          row("Phi_O col_reg(s_n, s_0)", t.app_first);
          row("D height", t.height);
          row("A azimuth", t.azimuth);
          ImGui::EndTable();
        }
        if (t.pair >= 0)
          ImGui::TextWrapped("eq. 3: C = %.3f (colour %.3f + scale %.3f + height agreement %.3f + visible extent %.3f)",
                             t.pair, t.pair_colour, t.pair_scale, t.pair_height, t.pair_extent);
        else
          ImGui::TextDisabled("eq. 3: not seen by both cameras (or no valid pair) at this frame");
        if (p->floor_valid) ImGui::Text("floor point (%.2f, %.2f) m", p->floor.x(), p->floor.y());
      } else {
        ImGui::TextDisabled("Not tracked at frame %d.", cur);
      }
    }
    // ---- fit
    const PersonFit* fit = nullptr;
    if (s.tracking.fits)
      for (const PersonFit& pf : s.tracking.fits->people)
        if (pf.person_id == person) fit = &pf;
    if (ImGui::CollapsingHeader("Skeleton fit", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (!fit || fit->frames.empty()) {
        ImGui::TextWrapped("No fitted skeleton for P%d (run `panopose fit` or `panopose run` on the project).",
                           person);
      } else {
        const PersonFitSummary& sum = fit->summary;
        ImGui::Text("fitted %d, single view %d, coasting %d, missing %d frames", sum.fitted, sum.single_view,
                    sum.coasting, sum.missing);
        if (sum.monocular)
          ImGui::TextWrapped("Seen by one camera only: depth from the floor, bone lengths scaled %.2f by the "
                             "apparent height.",
                             sum.height_scale);
        const int cur = std::clamp(s.frame, 0, static_cast<int>(fit->frames.size()) - 1);
        ImGui::TextWrapped("%s", InspectorFitFrameLine(fit->frames[cur], cur).c_str());
        std::vector<Series> res = {{"mean joint residual", kResidualColour, {}}};
        for (const FitFrame& ff : fit->frames) {
          double sumr = 0;
          int k = 0;
          for (double r : ff.residual_px)
            if (r >= 0) sumr += r, ++k;
          res[0].values.push_back(k ? static_cast<float>(sumr / k) : -1.f);
        }
        PlotOverFrames(ctx, "##residual", res, static_cast<int>(fit->frames.size()), 0.f, "px");
        if (ImGui::TreeNode("Per-joint residuals at this frame")) {
          const FitFrame& ff = fit->frames[cur];
          for (int j = 0; j < kNumJoints; ++j) {
            if (ff.residual_px[j] >= 0) ImGui::Text("%-10s %6.2f px", JointName(j), ff.residual_px[j]);
            else ImGui::TextDisabled("%-10s    -", JointName(j));
          }
          ImGui::TreePop();
        }
        if (ImGui::TreeNodeEx("Bone lengths", ImGuiTreeNodeFlags_DefaultOpen)) {
          if (ImGui::BeginTable("bones", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
            ImGui::TableSetupColumn("bone");
            ImGui::TableSetupColumn("length cm");
            ImGui::TableSetupColumn("std cm");
            ImGui::TableSetupColumn("frames");
            ImGui::TableHeadersRow();
            for (int b = 0; b < kNumBones; ++b) {
              const BoneLengthStats& st = fit->bones.bones[b];
              ImGui::TableNextRow();
              ImGui::TableSetColumnIndex(0);
              ImGui::Text("%s-%s", JointName(kBones[b].parent), JointName(kBones[b].child));
              ImGui::TableSetColumnIndex(1);
              ImGui::Text("%.1f%s%s%s", st.length_m * 100, st.estimated ? "" : " (fallback)",
                          st.data_override ? " (head fit)" : "", st.shoulder_span ? " (span)" : "");
              if (st.data_override && ImGui::IsItemHovered())
                ImGui::SetTooltip("From the rigid-head fit of the 2D face keypoints (standard error %.1f cm),\n"
                                  "blended with the prior; std and frames are the triangulation's.",
                                  st.data_se_m * 100);
              else if (st.shoulder_span && ImGui::IsItemHovered())
                ImGui::SetTooltip("Data: the bone's own triangulation and half the shoulder span (the neck is\n"
                                  "the shoulders' midpoint), standard error %.1f cm, blended with the prior.",
                                  st.data_se_m * 100);
              ImGui::TableSetColumnIndex(2);
              ImGui::Text("%.1f", st.std_m * 100);
              ImGui::TableSetColumnIndex(3);
              ImGui::Text("%d", st.count);
            }
            ImGui::EndTable();
          }
          ImGui::TreePop();
        }
      }
    }
  }
  ImGui::End();
}

}  // namespace panopose::ui
