// Batched coloured 3D line segments (shaders/lines.*.glsl): the 3D view's floor grid,
// axes and camera glyphs. Collect with Add*, then Draw once per frame.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ui/shader_program.h"

namespace panopose::ui {

struct LineColor {
  float r, g, b, a;
};

class LineRenderer {
 public:
  LineRenderer();  // needs a current GL 3.3 context; throws Error on shader failure
  ~LineRenderer();
  LineRenderer(const LineRenderer&) = delete;
  LineRenderer& operator=(const LineRenderer&) = delete;

  void Clear() { vertices_.clear(); }
  void AddLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, LineColor color);
  // A square grid on z = 0 centred at the origin: `half_extent_m` metres each way,
  // a line every `step_m`; every `major_every`-th line uses `major`.
  void AddFloorGrid(double half_extent_m, double step_m, int major_every, LineColor minor,
                    LineColor major);
  // A horizontal circle of `radius_m` about `centre`, `segments` chords.
  void AddCircle(const Eigen::Vector3d& centre, double radius_m, int segments, LineColor color);
  size_t segment_count() const { return vertices_.size() / 2; }

  // Draws everything into the bound framebuffer with depth test and blending on.
  void Draw(const Eigen::Matrix4f& clip_from_world);

 private:
  struct Vertex {
    float x, y, z, r, g, b, a;
  };
  std::vector<Vertex> vertices_;
  ShaderProgram program_;
  GLuint vao_ = 0, vbo_ = 0;
};

}  // namespace panopose::ui
