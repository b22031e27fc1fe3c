// An offscreen colour + depth framebuffer. The 3D view renders into one and shows its
// texture as an ImGui image; screenshot mode renders the whole UI into one so the
// capture does not depend on a window being mapped.
#pragma once

#include <opencv2/core.hpp>

#include "ui/gl.h"

namespace panopose::ui {

class RenderTarget {
 public:
  RenderTarget() = default;
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  // (Re)allocates when the size changes; sizes are in pixels, at least 1.
  void Resize(int width, int height);
  // Binds for drawing and sets the viewport; Unbind restores what was bound before.
  void Bind();
  void Unbind();
  // The colour attachment as an 8-bit BGR image, top row first (as cv::imwrite wants).
  cv::Mat ReadPixels() const;

  GLuint texture() const { return color_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void Release();
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  GLint saved_fbo_ = 0;
  GLint saved_viewport_[4] = {0, 0, 0, 0};
};

// Reads `width` x `height` pixels of the currently bound read framebuffer.
cv::Mat ReadFramebuffer(int width, int height);

}  // namespace panopose::ui
