// Tracking metrics against ground truth (paper section 4.1 and the MOT field):
// per-person accuracy, "jumps", MOTA, IDF1 and ID switches, per camera and combined.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/data/detections.h"

namespace panopose {

// One camera frame: for each segment the ground-truth person (-1: none / false
// positive) and the tracked id (-1: untracked); and the people the ground truth
// says are visible (detected or not).
struct TrackEvalFrame {
  std::vector<int> segment_gt;
  std::vector<int> segment_track;
  std::vector<int> visible;
};

struct TrackEvalInput {
  std::vector<std::string> cameras;
  std::vector<std::vector<TrackEvalFrame>> frames;  // [camera][frame]; equal lengths
  int jump_min_frames = 15;  // a jump is on another person for MORE than this many frames
};

struct TrackMetrics {
  // Paper: frames where the person's track is on the person, or correctly absent
  // (the person has no segment and the track none either), over all frames;
  // pooled over people.
  double accuracy = 0;
  int positive_frames = 0, person_frames = 0;
  int jumps = 0;  // runs of > jump_min_frames frames on another person, occlusions excluded
  double mota = 0, idf1 = 0;
  int id_switches = 0, false_positives = 0, misses = 0, gt_objects = 0, hypotheses = 0;
};

struct PersonTrackMetrics {
  int person = -1;
  // The "seed": the track on the person at its first detected frame where that track
  // is on no other person (else at its first detected frame); -1: none.
  int track = -1;
  std::vector<double> accuracy;  // per camera, then combined
  std::vector<int> jumps;        // per camera, then combined
  // Frames that are not positive (the accuracy's complement), per camera then combined,
  // as inclusive [first, last] ranges: where a user should look.
  std::vector<std::vector<std::pair<int, int>>> negative_ranges;
};

struct TrackEvalReport {
  std::vector<std::string> cameras;
  std::vector<TrackMetrics> per_camera;
  TrackMetrics combined;  // accuracy/jumps: positive only when positive in every camera
  std::vector<PersonTrackMetrics> people;
};

// Throws Error when cameras have different frame counts or a frame's vectors differ in size.
TrackEvalReport EvaluateTracking(const TrackEvalInput& input);

Json TrackEvalReportToJson(const TrackEvalReport& report);
// A fixed-width table: one row per camera and "combined".
// Per person with negative frames: their count and the first `max_ranges` combined
// ranges ("where to look"); empty when every person is positive everywhere.
std::string FormatNegativeFrames(const TrackEvalReport& report, int max_ranges = 6);
std::string FormatTrackEvalTable(const TrackEvalReport& report);

// Intersection over union of two masks of the same image (wrap-aware).
double MaskIoU(const WrappedMask& a, const WrappedMask& b);
// For each segment the ground-truth person whose mask overlaps it best with
// IoU >= min_iou (each ground-truth person labels at most one segment), else -1.
std::vector<int> LabelSegmentsByIoU(const std::vector<Segment>& segments,
                                    const std::vector<std::pair<int, WrappedMask>>& truth,
                                    double min_iou = 0.5);

}  // namespace panopose
