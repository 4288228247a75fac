#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// api_layered_test: rectangle r = gl_VertexIndex / 6 (x 2+4r..10+4r, y 3..13
// of a 32x32 target) into layer r + offset (shaderOutputLayer).
layout(push_constant) uniform Push { int layer_offset; } pc;
layout(location = 0) flat out int v_rect;
void main() {
  const vec2 corner[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
  int r = gl_VertexIndex / 6;
  vec2 px = vec2(2.0 + 4.0 * float(r), 3.0) + corner[gl_VertexIndex % 6] * vec2(8.0, 10.0);
  gl_Position = vec4(px / 16.0 - 1.0, 0.0, 1.0);
  gl_Layer = r + pc.layer_offset;
  v_rect = r;
}
