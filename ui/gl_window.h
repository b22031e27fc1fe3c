// The GLFW window with an OpenGL 3.3 core context and the ImGui context + backends.
// One per process at a time (ImGui 1.86's GLFW backend keeps globals).
#pragma once

#include <string>

struct GLFWwindow;

namespace panopose::ui {

struct WindowOptions {
  std::string title = "panopose";
  int width = 1600, height = 900;
  bool visible = true;
  const char* ini_file = nullptr;  // ImGui layout file; null: none (deterministic)
};

class GlWindow {
 public:
  // Throws Error when there is no display or no GL 3.3 context.
  explicit GlWindow(const WindowOptions& options);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  void SetTitle(const std::string& title);
  // Seconds (glfwGetTime) of the last keyboard, mouse or window event.
  double last_input_time() const { return last_input_time_; }

 private:
  static void NoteInput(GLFWwindow* w);
  GLFWwindow* window_ = nullptr;
  std::string title_, ini_file_;
  double last_input_time_ = 0.0;
};

// ImGui style and fonts of the app (DejaVu Sans when installed, else ImGui's default).
void ApplyPanoposeStyle();

}  // namespace panopose::ui
