#include "ui/gl_window.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "ui/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "engine/core/error.h"

namespace panopose::ui {
namespace {

std::string g_glfw_error;  // last GLFW error, for messages

void OnGlfwError(int code, const char* text) {
  g_glfw_error = std::string(text ? text : "unknown") + " (GLFW error " + std::to_string(code) + ")";
}

}  // namespace

void GlWindow::NoteInput(GLFWwindow* w) {
  if (auto* self = static_cast<GlWindow*>(glfwGetWindowUserPointer(w)))
    self->last_input_time_ = glfwGetTime();
}

GlWindow::GlWindow(const WindowOptions& o) : title_(o.title) {
  glfwSetErrorCallback(OnGlfwError);
  // An X server can refuse a connection for a moment (seen with Xvfb while parallel
  // headless tests open and close windows): try a few times before giving up.
  bool ok = false;
  for (int attempt = 0; attempt < 5 && !ok; ++attempt) {
    if (attempt > 0) {
      std::fprintf(stderr, "panopose: opening the display failed (%s); retrying\n", g_glfw_error.c_str());
      std::this_thread::sleep_for(std::chrono::milliseconds(300 * attempt));
    }
    ok = glfwInit() == GLFW_TRUE;
  }
  if (!ok)
    throw Error("cannot open a window: " + g_glfw_error +
                ". Is there a display? (set DISPLAY, or run under xvfb-run -a)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_FALSE);
  window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = g_glfw_error;
    glfwTerminate();
    throw Error("cannot create an OpenGL 3.3 core window: " + why);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(o.visible ? 1 : 0);

  // Our callbacks first: ImGui's backend chains to them (install_callbacks = true).
  glfwSetWindowUserPointer(window_, this);
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double, double) { NoteInput(w); });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int, int, int) { NoteInput(w); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double) { NoteInput(w); });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int, int, int, int) { NoteInput(w); });
  glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned int) { NoteInput(w); });
  glfwSetWindowSizeCallback(window_, [](GLFWwindow* w, int, int) { NoteInput(w); });
  glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int) { NoteInput(w); });

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  if (o.ini_file) {
    ini_file_ = o.ini_file;
    io.IniFilename = ini_file_.c_str();
  } else {
    io.IniFilename = nullptr;
  }
  io.LogFilename = nullptr;
  ApplyPanoposeStyle();
  ImGui_ImplGlfw_InitForOpenGL(window_, /*install_callbacks=*/true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

GlWindow::~GlWindow() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlWindow::SetTitle(const std::string& title) {
  if (title == title_) return;
  title_ = title;
  glfwSetWindowTitle(window_, title.c_str());
}

void ApplyPanoposeStyle() {
  ImGuiIO& io = ImGui::GetIO();
  const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  // Latin-1, general punctuation (— › …), arrows, geometric shapes (▶ ■).
  static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x2010, 0x205E, 0x2190, 0x21FF,
                                    0x25A0, 0x25FF, 0};
  std::error_code ec;
  if (std::filesystem::exists(kFont, ec)) io.Fonts->AddFontFromFileTTF(kFont, 16.f, nullptr, kRanges);
  else io.Fonts->AddFontDefault();

  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowPadding = ImVec2(12, 10);
  s.FramePadding = ImVec2(8, 4);
  s.ItemSpacing = ImVec2(8, 6);
  s.CellPadding = ImVec2(6, 3);
  s.WindowRounding = 6.f;
  s.FrameRounding = 4.f;
  s.PopupRounding = 4.f;
  s.GrabRounding = 4.f;
  s.TabRounding = 4.f;
  s.ScrollbarRounding = 6.f;
  s.WindowTitleAlign = ImVec2(0.02f, 0.5f);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.125f, 0.135f, 0.155f, 1.f);
  c[ImGuiCol_ChildBg] = ImVec4(0, 0, 0, 0);
  c[ImGuiCol_PopupBg] = ImVec4(0.15f, 0.16f, 0.18f, 0.98f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.165f, 0.175f, 0.20f, 1.f);
  c[ImGuiCol_TitleBg] = ImVec4(0.16f, 0.17f, 0.20f, 1.f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.20f, 0.26f, 0.36f, 1.f);
  c[ImGuiCol_FrameBg] = ImVec4(0.20f, 0.21f, 0.24f, 1.f);
  c[ImGuiCol_TableRowBgAlt] = ImVec4(1.f, 1.f, 1.f, 0.03f);
  c[ImGuiCol_Tab] = ImVec4(0.18f, 0.20f, 0.24f, 1.f);
  c[ImGuiCol_TabActive] = ImVec4(0.24f, 0.36f, 0.54f, 1.f);
  c[ImGuiCol_TabHovered] = ImVec4(0.30f, 0.45f, 0.66f, 1.f);
}

}  // namespace panopose::ui
