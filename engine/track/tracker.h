// Multi-person tracking across a stereo pair of 360 cameras (paper section 3.2):
// per camera inter-frame association with eq. 6, inter-camera pairing with eq. 3,
// the agreement step between the two matching sets, and a triangulation validity
// check; user edits (session/edit.h) are hard constraints.
//
// Re-tracking after an edit costs time proportional to the frames after it: the
// tracker keeps its state before every frame and resumes from the earliest frame
// where the edit list changed.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/camera/rig.h"
#include "engine/match/segment_features.h"
#include "engine/match/stereo_match.h"
#include "engine/session/edit.h"
#include "engine/session/settings.h"
#include "engine/track/floor_filter.h"
#include "engine/track/temporal_cost.h"

namespace panopose {

struct TrackerOptions {
  AppearanceSettings appearance;
  MatchSettings match;
  TrackSettings track;
  double fps = 30.0;
  // Ablation and interpretation switches (all true/ours by default).
  bool agreement = true;            // the agreement step between the matching sets
  bool triangulation_check = true;  // reject pairs whose floor point is impossible
  bool world_prediction = true;     // predict an unseen camera's azimuth from the floor track
  // Consolidation (ours, docs/tracking.md): two tracks each seen in one camera only,
  // on the two segments of one inter-camera pair, see the same person; the one
  // predicted nearer the pair's floor point (and of the right size) takes the pair,
  // the other is unseen. Runs only while re-identification's calibration is on.
  bool consolidate = true;
  // Merged segments (ours, docs/tracking.md): a segment that several tracks could be
  // on (two people at one azimuth of a camera, their masks merged) has the nearer
  // person's height; when its owner's predicted height misses it and another
  // candidate's fits, that candidate takes it and the owner is occluded in that camera.
  bool merged_segments = true;
  // Partial segments in the recovery pass (ours, docs/tracking.md): D and A of eq. 6
  // are fractions of the predicted height, so for a sliver of a person emerging from
  // behind an occluder (a few pixels tall, and so is the prediction of a track that
  // followed it) a few pixels of offset looked like a jump. For a segment shorter
  // than partial_max x the height a 1.7 m person has at the track's last floor
  // distance, they are normalised by at least partial_floor x that height (0 = off).
  double partial_floor = 0.5;
  double partial_max = 0.3;
  // Re-identification (ours, docs/tracking.md): the full colour model of eq. 3
  // (col_glo + col_reg + col_loc) against each track's first appearance, used where
  // eq. 6 has only position to go on: a recovered or adopted segment must look like
  // this track (col <= track.reid_gate, and no other track's first appearance closer
  // by track.reid_margin), and a pair that would start a new person first goes to a
  // lost track that it looks like and that could have walked there.
  bool reid = true;
  // Births from one camera (ours, tried, OFF: it lost 35 points on the synth
  // outdoor-6 preset, docs/tracking.md): a segment that no track took and that pairs
  // with nothing in the other camera starts a tentative track (a person only one
  // camera sees); it is confirmed after confirm_frames sightings or a two-camera
  // pair, and dropped when it misses more than confirm_frames frames before that.
  bool single_camera_births = false;
  int confirm_frames = 3;
  // Floor filter (ours, docs/tracking.md "Floor filter"): a person's floor velocity
  // from a constant-velocity Kalman filter over the triangulated points (each with
  // the covariance its two rays' geometry gives), and in one-camera frames the floor
  // point from the filter's update with that camera's ray, instead of a halving
  // average of frame-to-frame differences and the prediction dropped onto the ray.
  bool floor_filter = true;
  double floor_accel_sd_mps2 = 1.0;      // process noise (white acceleration)
  double floor_azimuth_sd_rad = 0.015;   // a segment centroid's azimuth noise
  double floor_initial_speed_sd_mps = 1.0;
  MatchInterpretation match_interp;
  TrackInterpretation track_interp;
  // Backward fill (ours, docs/tracking.md "Backward fill"): the same tracker, run
  // once over the time-reversed sequence (no edits), meets every person from the
  // end of the clip; its tracks are mapped one-to-one onto this run's by the
  // segments both give the same track (at least backward_fill_min_overlap), and a
  // segment this run left untracked takes the mapped id of the backward track on it,
  // unless that person already has a segment in that camera or an edit marks them
  // occluded there. Forward assignments are never changed.
  bool backward_fill = true;
  int backward_fill_min_overlap = 10;
  // Segments smaller than this (pixels) are not filled: the evaluation's own count of
  // a visible person (TrackEvalInput: >= 60 mask pixels) — an id on a sliver nobody
  // could see would be a false positive.
  int backward_fill_min_area = 60;
  // Swap repair (ours, docs/tracking.md "Swap repair"): two people at nearly one
  // azimuth of a camera (one behind the other, or walking side by side along its
  // line of sight) can trade labels in that camera only, and eq. 6 then follows the
  // traded labels (it cannot see the trade: positions coincide, clothes look alike).
  // Eq. 3 still sees it: each track's pair of segments is two people, and the pair
  // costs with that camera's segments exchanged are lower. Per pair of tracks seen in
  // both cameras, a leaky vote (score = swap_repair_decay x score + 1 when the
  // exchanged pairs cost less, - 1 when not) that reaches swap_repair_threshold
  // exchanges the two tracks' segments and per-camera history (not their first
  // appearance) in the camera where the two were angularly closest while the votes
  // came in. Segments forced by an edit are never exchanged.
  // swap_separation_since_doubt: "while the votes came in" starts at the pair's last
  // frame with no evidence for the exchange (score 0), so the camera is where the two
  // were closest since the labels were last right, not since the pair was first seen
  // (the trade happens after that frame; an older near-coincidence in the other
  // camera is not where it happened).
  // The same vote moves one segment (swap_repair_transfer): track t seen in both
  // cameras, track u only in camera c, and eq. 3 prefers u's segment with t's
  // segment of the other camera to t's own pair. The two people are at one azimuth
  // of that other camera, which sees only one of them, and t followed the visible
  // one when it was the other person; u takes the segment and its history there.
  bool swap_repair = true;
  bool swap_repair_transfer = true;
  double swap_repair_decay = 0.95;
  double swap_repair_threshold = 10.0;
  bool swap_separation_since_doubt = true;
  // A seed edit in one camera also names the person's segment in the other camera:
  // its partner in that frame's inter-camera matching set (as at a birth). Without
  // it the named track keeps whatever the other camera's matching gave it, often
  // another person's. A reassign corrects only the camera it names.
  bool seed_partner = true;
  // Velocity restart (ours, docs/tracking.md "Velocity restart and re-adoption"): a
  // camera's sighting whose position eq. 6's first pass would not accept as the
  // track's continuation (Phi_D D + Phi_A A over track.position_gate, e.g. a segment
  // that came from the inter-camera pairing or the recovery pass after a partial
  // sighting) does not feed the constant-velocity prediction of azimuth and height:
  // the next frame predicts no motion from it.
  bool restart_velocity = true;
  // Re-adoption (ours, same section): when the triangulation check drops one camera's
  // segment of a track, the kept segment's inter-camera partner takes its place if no
  // track holds it and the pair is valid. A track younger than readopt_young_frames
  // may take a pair far from its predicted floor point: that point came from the
  // pairing now in doubt (a first frame with two people merged in one camera), and
  // its floor filter restarts there.
  bool readopt_partner = true;
  int readopt_young_frames = 30;
  // Re-adoption never takes back the segment the check just dropped (session 31). A
  // segment adopted in step 5 is the kept segment's partner itself, so without this
  // the drop was undone, and for a young track its floor point restarted at the pair
  // the check had just rejected (outdoor-2 at 960 columns: a pair 10 m from the
  // track's predicted floor point).
  bool readopt_not_dropped = true;
  // Merged segments' noise floor (ours, docs/tracking.md "Merged segments"): step 6b
  // leaves a segment with its owner while the owner's predicted height misses it by
  // less than a pixel floor (kMergedMinMissPx at 1920 columns), so a far person's
  // track keeps a merged segment of a nearer person 17 px taller. With this option
  // the floor drops to the mask noise (12 image pixels) for an owner whose miss is
  // over 8 times its own height noise in that camera (CameraTrackState::iota_noise,
  // at least 10 sightings): a steady track, not one whose segments flicker.
  bool merged_noise_floor = true;
  // Duplicate merge (ours, docs/tracking.md "Duplicate merge"): two confirmed tracks
  // that have never been seen in one camera in the same frame since the younger was
  // born, whose floor points lie within 0.3 m of each other (kDuplicateFloorM), and
  // of which one is seen this frame and the other was seen within the last
  // kDuplicateRecentFrames: one person whose sightings alternate between two tracks
  // (a duplicate born from a missed pairing, kept alive by the floor prediction). The
  // track seen now carries on under the older track's identity (the one a user edit
  // named, where one did; never two such); the other is retired.
  bool merge_duplicates = true;
  // Consolidation keeps two people's identities (ours, docs/tracking.md
  // "Consolidation"): where step 5b hands a pair to one of two tracks, the identity
  // goes with the older track (the younger is a duplicate a missed pairing gave birth
  // to), but never between two tracks that were once both seen in both cameras in the
  // same frame (TrackState::paired_with): those are two people, and each keeps its
  // own identity. Without it, on synth random-walk seed 3 two people walking side by
  // side since frame 0 traded identities (and first appearances) six times when their
  // masks merged.
  bool consolidate_keeps_people = true;
  // Baseline (a): nearest centroid per camera, no appearance, no wraparound
  // (what a perspective tracker does at the seam).
  bool nearest_centroid_baseline = false;
};

// Re-identification calibration (ours, docs/tracking.md): how well eq. 3's colour
// cost col separates people in this sequence, measured before tracking from pairs
// that need no identities: "same" = the two ends of an unbroken 30-frame chain of
// unambiguous nearest segments in consecutive frames of one camera (a second apart,
// as re-identification compares with a first appearance); "different" = two
// segments of one frame that stand clearly apart. separation = share of "same" costs below the 5th percentile
// of the "different" ones. Re-identification runs only where colour is informative
// (separation >= min_separation, 0.8; at least 20 pairs of each kind): in crowds of
// similar clothes it would veto right matches.
struct ReidCalibration {
  int same_pairs = 0, different_pairs = 0;
  double separation = 0;
  // Also true with enough "same" but too few "different" pairs (never two people
  // apart at once); false with too few "same" pairs (no evidence colour is stable).
  bool informative = false;
};
ReidCalibration CalibrateReid(const SequenceFeatures& features, const AppearanceSettings& appearance,
                              double min_separation = 0.8);

// Names of the two input cameras, in the order the tracker indexes them.
// The cost terms behind one frame's association of a person (what the GUI's
// inspector plots). -1 where the term does not exist (camera did not see the
// person, a new track with no prediction, a pair that could not be triangulated).
struct AssociationTerms {
  std::array<double, 2> temporal{-1, -1};   // eq. 6 F per camera (before any widening cap)
  std::array<double, 2> app_prev{-1, -1};   // Phi_P col_reg(s_n, s_{n-1})
  std::array<double, 2> app_first{-1, -1};  // Phi_O col_reg(s_n, s_0)
  std::array<double, 2> height{-1, -1};     // D (unweighted)
  std::array<double, 2> azimuth{-1, -1};    // A (unweighted)
  double pair = -1;                         // eq. 3 C(i, j) of the person's two segments
  double pair_colour = -1, pair_scale = -1;  // its col and eq. 5 scale parts
  double pair_height = -1;  // its height-agreement part (MatchSettings::phi_height)
  double pair_extent = -1;  // its visible-extent part (MatchSettings::phi_extent)
};

struct TrackedPerson {
  int id = -1;
  std::array<int, 2> segment{-1, -1};  // per camera, -1 = not seen
  Eigen::Vector2d floor = Eigen::Vector2d::Zero();
  bool floor_valid = false;
  AssociationTerms terms;
};

// An identity change the tracker made on its own (the swap repair and its transfer in
// one camera, the duplicate merge in both): what a user checking the tracks should
// look at.
struct TrackRepair {
  enum class Kind { kSwap, kTransfer, kMerge };
  Kind kind = Kind::kSwap;
  int camera = 0;  // -1 for kMerge (both cameras)
  // kSwap: ids a and b exchanged their segments in `camera`; kTransfer: id a's
  // segment in `camera` went to id b; kMerge: id b (a duplicate) was merged into id a,
  // which carries on from this frame.
  int a = -1, b = -1;
};

struct TrackFrame {
  std::array<std::vector<int>, 2> segment_person;  // per camera, per segment: id or -1
  std::vector<TrackedPerson> people;
  std::vector<TrackRepair> repairs;  // made at this frame
};

struct TrackResult {
  std::vector<TrackFrame> frames;
};

struct CameraTrackState {
  int frame1 = -1, frame2 = -1;  // last and previous observation frames
  double theta1 = 0, theta2 = 0, iota1 = 0, iota2 = 0;
  double dist1 = 0;  // floor distance from this camera at frame1 (0 = unknown)
  // Occlusion-aware height: top rows and the unoccluded body height (pixels); the
  // full height is carried over frames where the bottom was cut short.
  double top1 = 0, top2 = 0, full1 = 0, full2 = 0;
  // The track's own height noise in this camera (TrackerOptions::merged_noise_floor):
  // an exponential mean of |observed / predicted height - 1| over the sightings that
  // continued a prediction, and how many there were.
  double iota_noise = 0;
  int iota_noise_n = 0;
  BandModel last, first;
  std::shared_ptr<const Appearance> first_app;  // full colour model of `first` (re-identification)
};

struct TrackState {
  int id = -1;
  int created = 0;
  bool confirmed = true;  // false: a one-camera birth not yet seen confirm_frames times
  int sightings = 0;
  int last_seen = -1;
  std::array<CameraTrackState, 2> cam;
  Eigen::Vector2d floor = Eigen::Vector2d::Zero(), velocity = Eigen::Vector2d::Zero();
  int floor_frame = -1;
  int tri_frame = -1;  // last frame the floor point came from both cameras
  FloorFilter filter;  // TrackerOptions::floor_filter
  // Ids of the tracks seen in one camera in the same frame as this one since it was
  // born (TrackerOptions::merge_duplicates): those are other people.
  std::vector<int> seen_with;
  // Ids of the tracks seen in both cameras in the same frame as this one, while it
  // was seen in both too (TrackerOptions::consolidate_keeps_people): two floor points
  // at once, so another person.
  std::vector<int> paired_with;
};

// TrackerOptions::swap_repair's evidence for one pair of tracks: an exchange of
// both tracks' segments in one camera (camera -1; ids a < b), or a transfer of
// track a's segment in `camera` to track b, which that camera does not see.
struct SwapEvidence {
  int a = -1, b = -1;
  int camera = -1;
  double score = 0;
  int last_frame = -1;
  // Radians, per camera: the least separation since the score was last 0
  // (TrackerOptions::swap_separation_since_doubt; else since the pair was first seen).
  std::array<double, 2> min_separation{0, 0};
};

struct TrackerState {
  int next_id = 0;
  std::vector<TrackState> tracks;
  std::vector<SwapEvidence> swaps;
  // Identities a user edit (seed, reassign, rename, occluded) has named up to this
  // frame: the duplicate merge keeps them (TrackerOptions::merge_duplicates).
  std::vector<int> user_named;
};

class Tracker {
 public:
  // `camera_a`, `camera_b` are the rig cameras of features.cam[0] and cam[1];
  // `camera_names` maps edit camera names to 0/1.
  Tracker(const RigCamera& camera_a, const RigCamera& camera_b, const SequenceFeatures* features,
          TrackerOptions options);

  // Tracks every frame under `edits`. Throws Error for an edit that names a
  // segment, camera or frame that does not exist.
  const TrackResult& Run(const std::vector<Edit>& edits);
  // Re-tracks from the earliest frame where `edits` differ from the last run's
  // list (nothing when equal); returns that frame (frame_count when nothing changed).
  int Update(const std::vector<Edit>& edits);

  const TrackResult& result() const { return result_; }
  // Segments the backward fill labelled in the last run (TrackerOptions::backward_fill).
  int backward_filled() const { return backward_filled_; }
  const ReidCalibration& reid_calibration() const { return reid_calibration_; }
  int frames_processed_last() const { return frames_processed_last_; }

  // Per-frame progress and cancel for Run/Update: called after each processed frame
  // with (frames done, frames to do in this call); returning false stops the run
  // there. A stopped run leaves result() incomplete from that frame on and
  // cancelled() true; the next Run/Update re-tracks from there at the latest.
  using ProgressFn = std::function<bool(int done, int total)>;
  void SetProgress(ProgressFn progress) { progress_ = std::move(progress); }
  bool cancelled() const { return stopped_at_ >= 0; }

 private:
  struct FrameConstraints;
  void RunFrom(int frame);
  void ApplyBackwardFill();
  void ProcessFrame(int n, TrackerState* state, TrackFrame* out);
  FrameConstraints ConstraintsAt(int n) const;
  void ValidateEdits(const std::vector<Edit>& edits) const;
  int CameraIndex(const std::string& name) const;

  RigCamera cams_[2];
  const SequenceFeatures* features_;
  TrackerOptions options_;
  std::vector<Edit> edits_;
  std::vector<TrackerState> before_;  // state before each frame
  TrackResult forward_;  // what RunFrom computes, frame by frame
  TrackResult result_;   // forward_, with the backward fill when on
  std::shared_ptr<const TrackResult> backward_;  // the reversed run (no edits), computed once
  int backward_filled_ = 0;
  int frames_processed_last_ = 0;
  ProgressFn progress_;
  ReidCalibration reid_calibration_;
  bool reid_on_ = false;
  int stopped_at_ = -1;  // first frame not re-tracked by a stopped run; -1: complete
};

// The earliest frame any edit present in only one of the lists affects; INT_MAX
// when both lists hold the same edits.
int EarliestEditDifference(const std::vector<Edit>& old_edits, const std::vector<Edit>& new_edits);

}  // namespace panopose
