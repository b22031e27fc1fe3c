// A video frame as a GL texture, drawn as a quad (shaders/textured_quad.*.glsl) that
// fills the bound framebuffer's viewport. Horizontal wrap is GL_REPEAT, so a `roll`
// (fraction of the width) moves an equirect frame's seam without copying pixels.
#pragma once

#include <opencv2/core.hpp>

#include "ui/shader_program.h"

namespace panopose::ui {

class VideoTexture {
 public:
  VideoTexture();  // needs a current GL 3.3 context; throws Error on shader failure
  ~VideoTexture();
  VideoTexture(const VideoTexture&) = delete;
  VideoTexture& operator=(const VideoTexture&) = delete;

  // Uploads an 8-bit BGR (or grey) image; reallocates only when the size changes.
  void Upload(const cv::Mat& bgr);
  // Draws into the current viewport; `roll` in [0, 1) shifts the image left by that
  // fraction of its width, wrapping around.
  void Draw(float roll = 0.f) const;

  GLuint texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  ShaderProgram program_;
  GLuint texture_ = 0, vao_ = 0, vbo_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace panopose::ui
