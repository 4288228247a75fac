#version 450
// The largest patch: 32 control points in, 32 invocations. Each writes its
// input's red and green; after the barrier each sums all 32 reds.
layout(vertices = 32) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out float red[];
layout(location = 1) out float green[];
layout(location = 2) out float total[];
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  red[gl_InvocationID] = vcolor[gl_InvocationID].r;
  green[gl_InvocationID] = vcolor[gl_InvocationID].g;
  barrier();
  float s = 0.0;
  for (int i = 0; i < 32; ++i) s += red[i];
  total[gl_InvocationID] = s;
  gl_TessLevelOuter[0] = 2.0;
  gl_TessLevelOuter[1] = 2.0;
  gl_TessLevelOuter[2] = 2.0;
  gl_TessLevelOuter[3] = 2.0;
  gl_TessLevelInner[0] = 2.0;
  gl_TessLevelInner[1] = 2.0;
}
