#version 450
// api_layered_test: triangle patches passed through at level 1 (one triangle
// each), with the vertex stage's rectangle index.
layout(vertices = 3) out;
layout(location = 0) flat in int v_rect[];
layout(location = 0) flat out int t_rect[];
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  t_rect[gl_InvocationID] = v_rect[gl_InvocationID];
  gl_TessLevelOuter[0] = 1.0;
  gl_TessLevelOuter[1] = 1.0;
  gl_TessLevelOuter[2] = 1.0;
  gl_TessLevelInner[0] = 1.0;
}
