#version 450
#extension GL_EXT_multiview : require
// api_multiview_test: a rectangle of pixels (x 2..10, y 3..13 of a 32x32
// target) moved 4 pixels to the right per view; two triangles from the vertex index.
void main() {
  const vec2 corner[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
  vec2 px = vec2(2.0 + 4.0 * float(gl_ViewIndex), 3.0) + corner[gl_VertexIndex] * vec2(8.0, 10.0);
  gl_Position = vec4(px / 16.0 - 1.0, 0.0, 1.0);
}
