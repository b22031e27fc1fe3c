#include "ui/gui_app.h"

#include "ui/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "engine/core/error.h"
#include "engine/synth/demo.h"
#include "ui/actions.h"
#include "ui/app_commands.h"
#include "ui/recent_files.h"

namespace panopose::ui {
namespace {

constexpr double kIdleWaitS = 0.5;     // idle: ~2 frames per second
constexpr double kActiveAfterS = 0.75;  // full rate this long after the last input

}  // namespace

GuiApp::GuiApp(const GuiOptions& options) : options_(options) {
  if (!options_.deterministic) {
    state_.config_dir = options_.config_dir.empty() ? DefaultConfigDir() : options_.config_dir;
    state_.recent = LoadRecentFiles(state_.config_dir);
  }
  view_.deterministic = options_.deterministic;

  WindowOptions w;
  w.width = options_.width;
  w.height = options_.height;
  w.visible = !options_.deterministic;
  std::string ini;
  if (!state_.config_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(state_.config_dir, ec);
    if (!ec) ini = (state_.config_dir / "imgui.ini").string();
  }
  w.ini_file = ini.empty() ? nullptr : ini.c_str();
  window_ = std::make_unique<GlWindow>(w);
  if (options_.deterministic) offscreen_ = std::make_unique<RenderTarget>();

  tasks_.SetWakeCallback([] { glfwPostEmptyEvent(); });
  if (options_.autosave_s >= 0) autosave_ = std::make_unique<Autosaver>(options_.autosave_s);
  else if (!options_.deterministic) autosave_ = std::make_unique<Autosaver>(5.0);
  panels_.push_back(std::make_unique<MainMenuPanel>());
  auto central = std::make_unique<CentralPanel>();
  central_ = central.get();
  panels_.push_back(std::move(central));
  panels_.push_back(std::make_unique<StatusBarPanel>());
  panels_.push_back(std::make_unique<HistoryPanel>());
  panels_.push_back(std::make_unique<InspectorPanel>());
  panels_.push_back(std::make_unique<FileBrowserPanel>());
  auto files = std::make_unique<FilesDialogsPanel>();
  files_ = files.get();
  panels_.push_back(std::move(files));
  panels_.push_back(std::make_unique<HelpPanel>());
  panels_.push_back(std::make_unique<ConfirmPanel>());

  if (!options_.project.empty()) {
    OpenProjectCommand open(options_.project);
    if (options_.deterministic) {
      open.Do(state_);  // a bad project is an error for scripted use
    } else {
      queue_.Emplace<OpenProjectCommand>(options_.project);
      ApplyCommands(queue_, state_);
    }
  } else if (!options_.deterministic) {
    // No project given: open the built-in demo scene, generated into the cache
    // directory on first run (in the background, with progress in the status bar).
    tasks_.Submit("Preparing the demo scene", [](TaskContext& ctx) -> CommandPtr {
      const std::filesystem::path demo = synth::EnsureDemoProject(
          [&ctx](double fraction, const std::string& stage) {
            ctx.SetProgress(static_cast<float>(fraction), stage);
          });
      if (ctx.Cancelled()) return nullptr;
      return std::make_unique<OpenProjectCommand>(demo);
    });
  }
  if (options_.frame > 0) {
    queue_.Emplace<SetFrameCommand>(options_.frame);
    ApplyCommands(queue_, state_);
  }
  SyncDerived();
  if (options_.view == "3d" || options_.view == "project" || options_.view == "player") {
    view_.tab = options_.view == "3d" ? CentralTab::k3D
                : options_.view == "player" ? CentralTab::kPlayer : CentralTab::kProject;
    view_.tab_changed = true;
  }
  if (options_.deterministic) state_.status = {};
  window_->SetTitle(state_.Title());
}

GuiApp::~GuiApp() {
  tasks_.CancelAll();
  panels_.clear();  // GL resources go before the context
  offscreen_.reset();
}

Layout GuiApp::ComputeLayout() const {
  const ImGuiIO& io = ImGui::GetIO();
  Layout l;
  l.display_size = io.DisplaySize;
  const float menu_h = ImGui::GetFrameHeight();
  l.status_bar_height = view_.show_status_bar ? ImGui::GetFrameHeight() + 8.f : 0.f;
  l.central_pos = ImVec2(0, menu_h);
  l.central_size = ImVec2(io.DisplaySize.x, io.DisplaySize.y - menu_h - l.status_bar_height);
  return l;
}

void GuiApp::SyncDerived() {
  tracking_.Sync(state_, tasks_);
  fitting_.Sync(state_, view_.auto_refit, tasks_);
  if (options_.deterministic && (tracking_.Pending() || fitting_.Pending())) {
    // Tracking, then the fit that waits for it (each may start the next).
    for (int round = 0; round < 3; ++round) {
      tracking_.WaitForJobs(tasks_);
      fitting_.WaitForJobs(tasks_);
      tasks_.Drain(queue_);
      ApplyCommands(queue_, state_);
      tracking_.Sync(state_, tasks_);  // e.g. edits made meanwhile
      fitting_.Sync(state_, view_.auto_refit, tasks_);
      if (!tracking_.Pending() && !fitting_.Pending()) break;
    }
  }
  // A project with videos on disk opens on the Player tab.
  if (state_.project && state_.project_generation != tab_generation_) {
    tab_generation_ = state_.project_generation;
    bool videos = false;
    for (const auto& v : state_.project->videos) {
      std::error_code ec;
      videos |= std::filesystem::exists(state_.project->Resolve(v.path), ec);
    }
    view_.tab = videos ? CentralTab::kPlayer : CentralTab::kProject;
    view_.tab_changed = true;
    view_.player = {};
  }
}

void GuiApp::DrawPanels(const Layout& layout) {
  PanelContext ctx{state_, view_, queue_, tasks_, layout};
  if (auto action = PressedShortcut()) Trigger(*action, ctx);
  for (auto& p : panels_) p->Draw(ctx);
}

bool GuiApp::Frame() {
  // 1. Background results; start the jobs that keep tracking current.
  tasks_.Drain(queue_);
  ApplyCommands(queue_, state_);
  SyncDerived();

  // 2. The frame.
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  if (options_.deterministic) {
    io.DeltaTime = 1.f / 60.f;
    io.DisplaySize = ImVec2(float(options_.width), float(options_.height));
    io.DisplayFramebufferScale = ImVec2(1, 1);
  }
  if (input_hook_) input_hook_(io);
  ImGui::NewFrame();
  DrawPanels(ComputeLayout());
  ImGui::Render();

  // 3. Render.
  int fb_w = 0, fb_h = 0;
  if (offscreen_) {
    fb_w = options_.width;
    fb_h = options_.height;
    offscreen_->Resize(fb_w, fb_h);
    offscreen_->Bind();
  } else {
    glfwGetFramebufferSize(window_->handle(), &fb_w, &fb_h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  glViewport(0, 0, fb_w, fb_h);
  const ImVec4 bg = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
  glClearColor(bg.x, bg.y, bg.z, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (offscreen_) offscreen_->Unbind();

  // 4. The frame's commands.
  ApplyCommands(queue_, state_);
  if (autosave_) autosave_->Tick(state_, glfwGetTime());
  window_->SetTitle(state_.Title());
  return !state_.quit;
}

cv::Mat GuiApp::Capture(int frames) {
  if (!offscreen_) throw Error("Capture needs deterministic mode (an offscreen target)");
  for (int i = 0; i < std::max(1, frames); ++i) Frame();
  return offscreen_->ReadPixels();
}

int GuiApp::Run() {
  bool active = true;
  for (;;) {
    if (active) glfwPollEvents();
    else glfwWaitEventsTimeout(kIdleWaitS);
    if (glfwWindowShouldClose(window_->handle())) {
      glfwSetWindowShouldClose(window_->handle(), GLFW_FALSE);
      queue_.Emplace<QuitCommand>();  // asks first when there are unsaved changes
    }
    if (!Frame()) {
      RemoveAutosave(state_);  // a clean exit leaves nothing to recover
      break;
    }
    if (!offscreen_) glfwSwapBuffers(window_->handle());
    const ImGuiIO& io = ImGui::GetIO();
    bool mouse_down = false;
    for (bool d : io.MouseDown) mouse_down |= d;
    active = mouse_down || ImGui::IsAnyItemActive() || tasks_.Busy() || !queue_.empty() ||
             glfwGetTime() - window_->last_input_time() < kActiveAfterS;
  }
  return 0;
}

}  // namespace panopose::ui
