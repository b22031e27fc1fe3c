#include "ui/line_renderer.h"

#include <cmath>
#include <cstddef>

namespace panopose::ui {

LineRenderer::LineRenderer() : program_("lines.vert", "lines.frag") {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, r)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

LineRenderer::~LineRenderer() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void LineRenderer::AddLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, LineColor c) {
  vertices_.push_back({float(a.x()), float(a.y()), float(a.z()), c.r, c.g, c.b, c.a});
  vertices_.push_back({float(b.x()), float(b.y()), float(b.z()), c.r, c.g, c.b, c.a});
}

void LineRenderer::AddFloorGrid(double half, double step, int major_every, LineColor minor,
                                LineColor major) {
  const int n = static_cast<int>(std::floor(half / step));
  for (int i = -n; i <= n; ++i) {
    const double t = i * step;
    const LineColor c = (major_every > 0 && i % major_every == 0) ? major : minor;
    AddLine({t, -half, 0}, {t, half, 0}, c);
    AddLine({-half, t, 0}, {half, t, 0}, c);
  }
}

void LineRenderer::AddCircle(const Eigen::Vector3d& centre, double radius, int segments,
                             LineColor color) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * M_PI * i / segments, a1 = 2 * M_PI * (i + 1) / segments;
    AddLine(centre + radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0),
            centre + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0), color);
  }
}

void LineRenderer::Draw(const Eigen::Matrix4f& clip_from_world) {
  if (vertices_.empty()) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  program_.Use();
  program_.SetMatrix("u_clip_from_world", clip_from_world);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(Vertex)),
               vertices_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(vertices_.size()));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace panopose::ui
