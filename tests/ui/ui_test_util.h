// Helpers shared by the GUI tests (tests/ui/*_test.cc): in-process app driving, a
// tiny project, and golden-image comparison.
#pragma once

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_util.h"
#include "ui/gui_app.h"

namespace panopose::test {

// The checked-in tiny project (three cameras, two videos that do not exist), as a
// path relative to the source root so that it renders the same on every machine.
inline const char* kTinyProjectRelative = "tests/ui/data/tiny_project.json";

// Runs the test from the source root (so relative paths are stable in screenshots).
inline void ChdirToSourceRoot() { std::filesystem::current_path(PANOPOSE_SOURCE_DIR); }

inline ui::GuiOptions DeterministicOptions(int width = 1280, int height = 720) {
  ui::GuiOptions o;
  o.deterministic = true;
  o.width = width;
  o.height = height;
  return o;
}

// Scripted input for a GuiApp: set what the mouse/keys do, then run frames.
class Driver {
 public:
  explicit Driver(ui::GuiApp* app) : app_(app) {
    app_->SetInputHook([this](ImGuiIO& io) {
      io.MousePos = mouse_;
      for (int i = 0; i < 3; ++i) io.MouseDown[i] = down_[i];
      io.MouseWheel = wheel_;
      wheel_ = 0.f;
      for (int k = 0; k < 512; ++k) io.KeysDown[k] = keys_[k];
      io.KeyCtrl = ctrl_;
      io.KeyShift = shift_;
      io.KeyAlt = false;
      io.KeySuper = false;
    });
  }
  void Frames(int n = 1) {
    for (int i = 0; i < n; ++i) app_->Frame();
  }
  void MoveTo(float x, float y) {
    mouse_ = ImVec2(x, y);
    Frames(1);
  }
  void Click(float x, float y, int button = 0) {
    MoveTo(x, y);
    down_[button] = true;
    Frames(1);
    down_[button] = false;
    Frames(2);
  }
  void Drag(float x0, float y0, float x1, float y1, int steps = 5, int button = 0) {
    MoveTo(x0, y0);
    down_[button] = true;
    Frames(1);
    for (int i = 1; i <= steps; ++i) MoveTo(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
    down_[button] = false;
    Frames(2);
  }
  void Wheel(float x, float y, float notches) {
    MoveTo(x, y);
    wheel_ = notches;
    Frames(1);
  }
  // Holds (or releases) modifiers for the following mouse actions.
  void Hold(bool ctrl, bool shift) {
    ctrl_ = ctrl;
    shift_ = shift;
  }
  // Presses and releases a key (GLFW code) with modifiers.
  void Key(int key, bool ctrl = false, bool shift = false) {
    ctrl_ = ctrl;
    shift_ = shift;
    Frames(1);  // modifiers down first, as a real keyboard does
    keys_[key] = true;
    Frames(1);
    keys_[key] = false;
    ctrl_ = shift_ = false;
    Frames(2);
  }

 private:
  ui::GuiApp* app_;
  ImVec2 mouse_{-1000.f, -1000.f};
  bool down_[3] = {false, false, false};
  float wheel_ = 0.f;
  bool keys_[512] = {};
  bool ctrl_ = false, shift_ = false;
};

// Mean absolute difference per channel value (0..255) of two same-size BGR images;
// +inf when the sizes differ.
inline double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return INFINITY;
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// Compares `actual` with tests/ui/golden/<name>.png within `tolerance` (mean absolute
// difference). With PANOPOSE_UPDATE_GOLDENS=1 the golden is (re)written instead.
// The actual image is always written next to the test binary's temp folder for review.
inline void ExpectMatchesGolden(const cv::Mat& actual, const std::string& name,
                                double tolerance = 1.5) {
  namespace fs = std::filesystem;
  const fs::path golden = fs::path(PANOPOSE_SOURCE_DIR) / "tests/ui/golden" / (name + ".png");
  const fs::path review = fs::temp_directory_path() / "panopose-golden";
  fs::create_directories(review);
  cv::imwrite((review / (name + ".actual.png")).string(), actual);
  const char* update = std::getenv("PANOPOSE_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    fs::create_directories(golden.parent_path());
    ASSERT_TRUE(cv::imwrite(golden.string(), actual)) << golden;
    std::cout << "updated golden " << golden << "\n";
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run with PANOPOSE_UPDATE_GOLDENS=1";
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_COLOR);
  const double diff = MeanAbsDiff(actual, expected);
  EXPECT_LE(diff, tolerance) << name << ": mean abs diff " << diff << " vs " << golden
                             << "; actual image: " << (review / (name + ".actual.png"));
}

}  // namespace panopose::test
