#version 450
// api_multiview_test with a geometry or tessellation stage: the rectangle of
// multiview.vert for view 0 (x 2..10, y 3..13); the later stage moves it.
void main() {
  const vec2 corner[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
  vec2 px = vec2(2.0, 3.0) + corner[gl_VertexIndex] * vec2(8.0, 10.0);
  gl_Position = vec4(px / 16.0 - 1.0, 0.0, 1.0);
}
