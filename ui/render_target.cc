#include "ui/render_target.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"

namespace panopose::ui {

RenderTarget::~RenderTarget() { Release(); }

void RenderTarget::Release() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteTextures(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  fbo_ = color_ = depth_ = 0;
  width_ = height_ = 0;
}

void RenderTarget::Resize(int width, int height) {
  width = std::max(1, width);
  height = std::max(1, height);
  if (fbo_ && width == width_ && height == height_) return;
  Release();
  width_ = width;
  height_ = height;
  GLint saved_tex = 0, saved_fbo = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &saved_tex);
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &saved_fbo);

  glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, saved_fbo);
  glBindTexture(GL_TEXTURE_2D, saved_tex);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error("offscreen framebuffer " + std::to_string(width) + "x" + std::to_string(height) +
                " is incomplete (status 0x" + std::to_string(status) + ")");
}

void RenderTarget::Bind() {
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &saved_fbo_);
  glGetIntegerv(GL_VIEWPORT, saved_viewport_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void RenderTarget::Unbind() {
  glBindFramebuffer(GL_FRAMEBUFFER, saved_fbo_);
  glViewport(saved_viewport_[0], saved_viewport_[1], saved_viewport_[2], saved_viewport_[3]);
}

cv::Mat RenderTarget::ReadPixels() const {
  GLint saved = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &saved);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  cv::Mat out = ReadFramebuffer(width_, height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, saved);
  return out;
}

cv::Mat ReadFramebuffer(int width, int height) {
  cv::Mat rgba(height, width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL's first row is the bottom one
  return bgr;
}

}  // namespace panopose::ui
