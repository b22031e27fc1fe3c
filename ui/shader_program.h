// A linked GLSL program built from the shaders embedded at build time (shaders/*.glsl).
#pragma once

#include <string>

#include <Eigen/Core>

#include "ui/gl.h"

namespace panopose::ui {

// The embedded source of shaders/<name>.glsl (e.g. "lines.vert"); throws Error when
// there is no such shader.
const char* EmbeddedShaderSource(const std::string& name);

class ShaderProgram {
 public:
  ShaderProgram() = default;
  // Compiles and links two embedded shaders; throws Error with the GL info log.
  ShaderProgram(const std::string& vertex_name, const std::string& fragment_name);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& o) noexcept;
  ShaderProgram& operator=(ShaderProgram&& o) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  GLuint id() const { return program_; }
  void Use() const;
  GLint Uniform(const char* name) const;  // -1 when absent
  void SetMatrix(const char* name, const Eigen::Matrix4f& m) const;
  void SetVec2(const char* name, float x, float y) const;
  void SetInt(const char* name, int v) const;

 private:
  GLuint program_ = 0;
};

}  // namespace panopose::ui
