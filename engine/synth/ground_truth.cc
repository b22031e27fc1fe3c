#include "engine/synth/ground_truth.h"

#include <cmath>

namespace panopose::synth {

bool WrappedColumnsBox(const std::vector<uint8_t>& cols, int* x0, int* x1) {
  const int w = static_cast<int>(cols.size());
  int first_occ = -1;
  for (int x = 0; x < w; ++x)
    if (cols[x]) {
      first_occ = x;
      break;
    }
  if (first_occ < 0) return false;
  // Largest circular run of empty columns; the box is its complement. Walk once
  // round the circle starting after an occupied column.
  int best_len = 0, best_start = 0, run = 0, run_start = 0;
  for (int k = 1; k <= w; ++k) {
    const int x = (first_occ + k) % w;
    if (!cols[x]) {
      if (run == 0) run_start = x;
      ++run;
      if (run > best_len) {
        best_len = run;
        best_start = run_start;
      }
    } else {
      run = 0;
    }
  }
  if (best_len == 0) {
    *x0 = 0;
    *x1 = w - 1;
  } else {
    *x0 = (best_start + best_len) % w;
    *x1 = (best_start + w - 1) % w;
  }
  return true;
}

bool WrappedMaskBox(const cv::Mat& ids, int value, int* x0, int* y0, int* x1, int* y1,
                    int* pixels, int row0, int row1, int col0, int col1) {
  const int w = ids.cols;
  if (row1 < 0) row1 = ids.rows - 1;
  if (col1 < col0 || col1 - col0 + 1 >= w) {
    col0 = 0;
    col1 = w - 1;
  }
  std::vector<uint8_t> cols(w, 0);
  int count = 0, ymin = ids.rows, ymax = -1;
  for (int y = row0; y <= row1; ++y) {
    const uint8_t* r = ids.ptr<uint8_t>(y);
    bool any = false;
    for (int cu = col0; cu <= col1; ++cu) {
      const int x = ((cu % w) + w) % w;
      if (r[x] == value) {
        cols[x] = 1;
        ++count;
        any = true;
      }
    }
    if (any) {
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  *pixels = count;
  if (count == 0 || !WrappedColumnsBox(cols, x0, x1)) {
    *x0 = 0;
    *x1 = -1;
    *y0 = 0;
    *y1 = -1;
    return false;
  }
  *y0 = ymin;
  *y1 = ymax;
  return true;
}

std::vector<GtPersonView> ComputeGroundTruthViews(const RigCamera& camera, const CameraRays& rays,
                                                  const FrameBuffers& frame,
                                                  const std::vector<BodyPose>& poses,
                                                  const std::vector<PersonGeometry>& people,
                                                  const std::vector<double>& heights_m) {
  std::vector<GtPersonView> out(poses.size());
  const int w = rays.width, h = rays.height;
  for (size_t pi = 0; pi < poses.size(); ++pi) {
    GtPersonView& v = out[pi];
    v.id = static_cast<int>(pi);
    const uint8_t own = static_cast<uint8_t>(pi + 1);
    const double tol = VisibilityTolerance(heights_m[pi]);
    for (int j = 0; j < kNumJoints; ++j) {
      GtJoint2D& g = v.joints[j];
      const auto px = camera.ProjectWorld(poses[pi].joints[j]);
      if (!px) continue;
      g.x = px->x();
      g.y = px->y();
      g.in_image = camera.model->InImage(*px);
      if (!g.in_image) continue;
      int col, row;
      PixelIndex(g.x, g.y, w, h, &col, &row);
      const double dj = (poses[pi].joints[j] - camera.position).norm();
      const double front = frame.depth.at<float>(row, col);
      const uint8_t id = frame.ids.at<uint8_t>(row, col);
      if (id == own) g.v = front >= dj - tol ? 2 : 1;
      else g.v = 0;
    }
    const PixelWindow win = PersonWindow(people[pi], rays, false);
    if (!win.empty())
      WrappedMaskBox(frame.ids, own, &v.x0, &v.y0, &v.x1, &v.y1, &v.pixels, win.row0, win.row1,
                     win.col0, win.col1);
  }
  return out;
}

}  // namespace panopose::synth
