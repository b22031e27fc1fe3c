#version 330 core
// Coloured line segments in world space (metres), projected by one matrix.
uniform mat4 u_clip_from_world;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
