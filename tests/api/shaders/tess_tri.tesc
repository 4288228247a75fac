#version 450
// Three control points, every level from the push constants.
layout(vertices = 3) out;
layout(push_constant) uniform Levels {
  vec4 outer;
  vec2 inner;
} lv;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 tcolor[];
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  tcolor[gl_InvocationID] = vcolor[gl_InvocationID];
  gl_TessLevelOuter[0] = lv.outer[0];
  gl_TessLevelOuter[1] = lv.outer[1];
  gl_TessLevelOuter[2] = lv.outer[2];
  gl_TessLevelOuter[3] = lv.outer[3];
  gl_TessLevelInner[0] = lv.inner[0];
  gl_TessLevelInner[1] = lv.inner[1];
}
