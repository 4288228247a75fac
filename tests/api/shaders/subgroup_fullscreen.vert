#version 450
// Two triangles covering the target, from gl_VertexIndex alone.
void main() {
  const vec2 c[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, -1), vec2(1, 1), vec2(-1, 1));
  gl_Position = vec4(c[gl_VertexIndex], 0.0, 1.0);
}
