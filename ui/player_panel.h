// The Player tab: both input cameras' equirect frames (stacked or side by side),
// frame-synchronised through SyncedVideos (decoding on worker threads; the draw never
// waits for a seek, except in deterministic mode), per-view roll/zoom/pan, wrap-aware
// overlays (segments, identities, 2D joints, trail), the edit bar and the timeline.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/data/pose2d.h"
#include "engine/video/synced_videos.h"
#include "ui/panel.h"
#include "ui/player_view.h"

namespace panopose::ui {

class VideoTexture;

// A distinct, stable colour per identity (id < 0: grey).
ImU32 PersonColor(int id, float alpha = 1.f);

class PlayerPanel : public Panel {
 public:
  PlayerPanel();
  ~PlayerPanel() override;
  const char* Name() const override { return "Player"; }
  void Draw(PanelContext& ctx) override;  // draws into the current ImGui window

  // The cameras shown (tracker order when tracking is loaded), for tests.
  const std::vector<std::string>& cameras() const { return cameras_; }
  // Project frame each view's texture holds (-1: nothing yet).
  int shown_frame(int view) const { return shown_frame_[view]; }
  // The screen rectangle of each view in the last frame, for tests.
  ScreenRect view_rect(int view) const { return rects_[view]; }
  // Whether both views show the current frame (playback advances only then).
  bool FrameReady(int frame) const;

  // A 2D joint being dragged (Move joints mode or Ctrl + left drag); released, it
  // becomes one joint_fix edit.
  struct JointDrag {
    bool active = false;
    int view = -1, tracker_camera = -1, person = -1, joint = -1, frame = -1;
    double x = 0, y = 0;  // source pixels, x in [0, width)
  };
  const JointDrag& joint_drag() const { return drag_; }
  // The timeline's range menu (after a drag across a lane): whether it was shown in
  // the last frame and its "Mark occluded" item, for tests.
  bool range_menu_open() const { return range_menu_open_; }
  // Timeline lane of identity `id` in the last frame (w = 0 when not shown); frame f
  // spans [x + f / n * w, x + (f + 1) / n * w) of n frames.
  ScreenRect lane_rect(int id) const {
    const auto it = lane_rects_.find(id);
    return it == lane_rects_.end() ? ScreenRect{} : it->second;
  }
  ScreenRect range_menu_item() const { return range_menu_item_; }
  // The transport's previous / next automatic repair buttons in the last frame (w = 0
  // when the tracking has no repair), for tests.
  ScreenRect repair_button(int next) const { return repair_buttons_[next ? 1 : 0]; }

 private:
  void SyncVideos(const PanelContext& ctx);
  void UpdateTextures(const PanelContext& ctx);
  void DrawToolbar(PanelContext& ctx);
  void DrawView(PanelContext& ctx, int view, ScreenRect avail);
  void DrawOverlays(const PanelContext& ctx, int view, const ViewMapping& m, ImDrawList* dl);
  void HandleViewInput(PanelContext& ctx, int view, const ViewMapping& m);
  void DrawEditBar(PanelContext& ctx);
  void DrawTimeline(PanelContext& ctx, float height);
  void AdvancePlayback(PanelContext& ctx);
  int TrackerCamera(const PanelContext& ctx, int view) const;
  // Segment `seg`'s 2D skeleton as shown: joint fixes applied, a dragged joint at the
  // mouse. `fixed` (optional) gets which joints a joint_fix edit moves, `deleted`
  // which ones a delete-joint edit removes.
  Pose2D ShownPose(const AppState& s, int tc, int seg, const Pose2D& pose, int person,
                   std::array<bool, kNumJoints>* fixed = nullptr,
                   std::array<bool, kNumJoints>* deleted = nullptr) const;
  // The tracked person's shown joint nearest to `mouse` within 10 screen pixels in
  // `view` at the current frame (active false when none).
  JointDrag NearestJoint(const PanelContext& ctx, int view, const ViewMapping& m, ImVec2 mouse) const;
  // The unassigned (grey) skeleton with a joint within 10 screen px of the mouse.
  SkeletonRef NearestUnassigned(const PanelContext& ctx, int view, const ViewMapping& m, ImVec2 mouse) const;

  JointDrag drag_;
  // Timeline range picking: the frame and lane where the press started.
  int range_anchor_ = -1, range_lane_ = -1;
  long picks_generation_ = -1;  // project generation the range and hovered joint belong to
  bool range_menu_open_ = false;
  ScreenRect range_menu_item_{};
  std::map<int, ScreenRect> lane_rects_;
  std::array<ScreenRect, 2> repair_buttons_{};

  std::vector<std::string> cameras_;  // one per view (at most 2)
  long video_generation_ = -1;
  std::string video_key_;
  std::unique_ptr<SyncedVideos> videos_;
  std::vector<int> video_stream_;  // per view: stream in videos_, -1 none
  std::string video_error_;
  std::array<std::unique_ptr<VideoTexture>, 2> textures_;
  std::array<int, 2> shown_frame_{-1, -1};
  std::array<FramePtr, 2> shown_image_;
  std::array<ScreenRect, 2> rects_{};
  int focus_frame_ = -1;
  int last_frame_ = 0;

  // Outlines of the current frame's segments, per view: polygons in unwrapped pixels.
  struct Outline {
    std::vector<std::vector<ImVec2>> polygons;
  };
  std::array<std::vector<Outline>, 2> outlines_;
  std::array<int, 2> outline_frame_{-1, -1};
  const void* outline_source_ = nullptr;
};

}  // namespace panopose::ui
