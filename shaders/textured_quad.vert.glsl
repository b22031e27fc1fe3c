#version 330 core
// A full-target quad in normalised device coordinates; u_uv_offset.x rolls the image
// horizontally (in texture units), which wraps an equirect frame around its seam.
uniform vec2 u_uv_offset;
layout(location = 0) in vec2 a_position;  // [-1, 1]^2
out vec2 v_uv;
void main() {
  v_uv = vec2(a_position.x * 0.5 + 0.5, 0.5 - a_position.y * 0.5) + u_uv_offset;
  gl_Position = vec4(a_position, 0.0, 1.0);
}
