#include "ui/shader_program.h"

#include <cstring>
#include <utility>

#include "engine/core/error.h"
#include "ui/shaders_embedded.h"

namespace panopose::ui {
namespace {

GLuint Compile(GLenum type, const std::string& name) {
  const char* src = EmbeddedShaderSource(name);
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log) - 1, nullptr, log);
    glDeleteShader(s);
    throw Error("shaders/" + name + ".glsl: compile error: " + log);
  }
  return s;
}

}  // namespace

const char* EmbeddedShaderSource(const std::string& name) {
  for (const auto& s : shaders::kEmbeddedShaders)
    if (name == s.name) return s.source;
  throw Error("no embedded shader named \"" + name + "\" (shaders/" + name + ".glsl)");
}

ShaderProgram::ShaderProgram(const std::string& vertex_name, const std::string& fragment_name) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_name);
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, fragment_name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(program_, sizeof(log) - 1, nullptr, log);
    glDeleteProgram(program_);
    program_ = 0;
    throw Error("linking " + vertex_name + " + " + fragment_name + ": " + log);
  }
}

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& o) noexcept : program_(std::exchange(o.program_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& o) noexcept {
  if (this != &o) {
    if (program_) glDeleteProgram(program_);
    program_ = std::exchange(o.program_, 0);
  }
  return *this;
}

void ShaderProgram::Use() const { glUseProgram(program_); }
GLint ShaderProgram::Uniform(const char* name) const { return glGetUniformLocation(program_, name); }

void ShaderProgram::SetMatrix(const char* name, const Eigen::Matrix4f& m) const {
  glUniformMatrix4fv(Uniform(name), 1, GL_FALSE, m.data());  // Eigen is column-major, as GL
}
void ShaderProgram::SetVec2(const char* name, float x, float y) const {
  glUniform2f(Uniform(name), x, y);
}
void ShaderProgram::SetInt(const char* name, int v) const { glUniform1i(Uniform(name), v); }

}  // namespace panopose::ui
