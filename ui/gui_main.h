// Entry point of the desktop GUI (implemented in ui/, called by app/main.cc).
#pragma once

#include <filesystem>
#include <string>

namespace panopose::ui {

struct GuiOptions {
  std::filesystem::path project;     // empty: open the built-in demo scene
  std::filesystem::path screenshot;  // non-empty: render one frame, write a PNG, exit 0
  int frame = 0;                     // frame shown first (and captured by --screenshot)
  // Tab shown first: "main" (Player when the project has videos, else Project),
  // "player", "project" or "3d".
  std::string view = "main";
  int width = 1600, height = 900;    // window size
  // Reproducible frames (implied by --screenshot, used by tests): hidden window drawn
  // offscreen at exactly width x height, fixed 1/60 s frame time, no imgui.ini, no
  // recent-files list, no fps counter.
  bool deterministic = false;
  // Where imgui.ini and recent.json live; empty: DefaultConfigDir() (ui/recent_files.h).
  // Ignored when deterministic.
  std::filesystem::path config_dir;
  // Autosave period in seconds (ui/autosave.h); < 0: on (5 s) unless deterministic,
  // 0: every change (tests).
  double autosave_s = -1;
};

// Runs the GUI until the window closes. Returns the process exit status.
int RunGui(const GuiOptions& options);

}  // namespace panopose::ui
