#version 450
// Four control points, levels from push constants. Each invocation copies
// its point, then (after the barrier) reads the next invocation's colour
// output: the evaluation stage draws with what invocation 1 wrote. The patch
// constant carries gl_PrimitiveID and gl_PatchVerticesIn.
layout(vertices = 4) out;
layout(push_constant) uniform Levels {
  vec4 outer;
  vec2 inner;
  int cull_odd;  // outer[0] = 0 for odd patches
} lv;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 tcolor[];
layout(location = 1) out vec4 next_color[];
layout(location = 2) patch out vec4 patch_info;
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  tcolor[gl_InvocationID] = vcolor[gl_InvocationID];
  barrier();
  next_color[gl_InvocationID] = tcolor[(gl_InvocationID + 1) % 4];
  if (gl_InvocationID == 0) {
    bool cull = lv.cull_odd != 0 && (gl_PrimitiveID & 1) == 1;
    gl_TessLevelOuter[0] = cull ? 0.0 : lv.outer[0];
    gl_TessLevelOuter[1] = lv.outer[1];
    gl_TessLevelOuter[2] = lv.outer[2];
    gl_TessLevelOuter[3] = lv.outer[3];
    gl_TessLevelInner[0] = lv.inner[0];
    gl_TessLevelInner[1] = lv.inner[1];
    patch_info = vec4(float(gl_PrimitiveID) / 255.0, float(gl_PatchVerticesIn) / 255.0, 0.0, 1.0);
  }
}
