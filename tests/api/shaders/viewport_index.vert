#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// api_viewport_test: quad q = gl_VertexIndex / 6 (two triangles) over the
// NDC rectangle pc.rect (x0, y0, x1, y1) at depth pc.z, into viewport
// q + pc.first (shaderOutputViewportIndex).
layout(push_constant) uniform Push { vec4 rect; float z; int first; } pc;
layout(location = 0) flat out int v_index;
void main() {
  const vec2 corner[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
  int q = gl_VertexIndex / 6;
  gl_Position = vec4(mix(pc.rect.xy, pc.rect.zw, corner[gl_VertexIndex % 6]), pc.z, 1.0);
  gl_ViewportIndex = q + pc.first;
  v_index = q + pc.first;
}
