#version 450
// Points of the raster extension tests: pos.w is gl_PointSize.
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) flat out vec4 v_color;
void main() {
  gl_Position = vec4(pos.xyz, 1.0);
  gl_PointSize = pos.w;
  v_color = color;
}
